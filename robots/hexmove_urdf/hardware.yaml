# Example on-robot configuration for `testbench run SCENARIO --hardware robots/hexmove_urdf/hardware.yaml`.
# Each device names its backend (see `testbench hal list`) and that backend's options; robot facts
# (geometry, limits, CAN ids, sensor mounts) come from robot.yaml, not from here.
robot: hexmove_trigger_a

base:
  backend: can                 # HEX-STD over SocketCAN (CAN 2.0B, extended ids)
  interface: socketcan
  channel: can0
  bitrate: 500000
  # The CAN2COM serial hub instead (USB CP210x, 8N1):
  # backend: serial
  # port: /dev/ttyUSB0
  # baud: 460800

camera:
  backend: orbbec              # Gemini 336L through pyorbbecsdk2: pip install 'gcvln-testbench[orbbec]'
  width: 640
  height: 400
  fps: 30
  align: true                  # depth aligned to colour

pose:
  backend: realsense           # T265 through pyrealsense2 2.53.1 (Python <= 3.10 only)
  # serial_number: "905312110XXX"   # pick one T265 when several are connected
