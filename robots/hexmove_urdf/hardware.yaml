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

# What the gcvln and landmark agents detect objects with (the reference agent does not look).
# A Grounded-SAM-2-style server, open vocabulary (prompted with the instruction's object names;
# protocol: POST {url}/detect, see gcvln/perception/http_detector.py). Before anything moves it
# must answer one request with a tiny image, or the run stops there (exit 3).
detector:
  backend: http                    # http | torchscript
  url: http://127.0.0.1:8000       # the server's base URL
  timeout_s: 5                     # wait per request
  retries: 2                       # requests repeated after a failure (then the run ends: fault)
# Or a TorchScript model in this process (pip install 'gcvln-testbench[embed]'); its class names
# are a closed vocabulary. The file must load before anything moves (exit 2 if not).
# detector:
#   backend: torchscript
#   path: models/detector.pt       # relative to this file's folder
#   class_names: [sofa, chair, table, door]   # default: the model's class_names attribute
#   device: cpu                    # torch device: cpu | cuda | cuda:0
#   score_threshold: 0.3           # detections below this score are dropped
