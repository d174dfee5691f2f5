# The example --hardware config: `testbench run SCENARIO.yaml --hardware robots/hexmove_urdf/hardware.yaml`.
# Which driver talks to each device of the Hexmove TRIGGER-A as deployed (hardware.md).
# Robot facts (limits, mounts, CAN ids) stay in robot.yaml; this file only says where the
# devices are. Unknown keys are rejected (with a did-you-mean).
format: testbench-hardware/v1
robot: hexmove_trigger_a           # the `name` of a robots/*/robot.yaml; must match the scenario

base:
  backend: can                     # can | serial
  interface: socketcan             # python-can interface (socketcan, pcan, kvaser, ...)
  channel: can0
  bitrate: 500000                  # HEX-STD: 500 kbit/s
# The same base through the CAN2COM USB hub instead:
# base:
#   backend: serial
#   port: /dev/ttyUSB0
#   baud: 460800

camera:
  backend: orbbec                  # Gemini 336L through pyorbbecsdk2 (pip install 'gcvln-testbench[orbbec]')
  width: 640
  height: 400
  fps: 30
  timeout_ms: 100                  # wait per frame set (read in a background thread)
  align: true                      # depth aligned to colour

pose:
  backend: realsense               # T265 through pyrealsense2 2.53.1 (Python <= 3.10)
  serial_number: null              # set when several RealSense devices are attached

control:
  rate_hz: 20                      # agent control rate on the wall clock
  startup_timeout_s: 5             # base ready, first pose and first frame within this
