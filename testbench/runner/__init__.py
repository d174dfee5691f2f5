"""Running scenarios: episodes in simulation, on the robot, many at once; their outcome and files.

Subpackages by job: episode (one simulated episode), on_robot (one run on the real robot),
suite (suites, sweeps and their engines), evaluation (metrics, result.json, failure causes,
expectations), recording (run.mcap, live view, replay), ros2 (the ROS 2 bag export). Beside
them: control_loop (the loop every run shares), artefacts (the files a run leaves behind) and
api (`run`, `suite`, `run_scenario`: the Python API).
"""

from testbench.runner.moved_modules import install as _install_moved_modules

_install_moved_modules()
