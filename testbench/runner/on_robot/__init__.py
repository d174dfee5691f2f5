"""On-robot runs (`testbench run SCENARIO --hardware CONFIG`): real base, camera and pose sensor.

The scenario's `robot.start` is where the robot stands: the odom frame's origin (REP-105), so
goal, reference path and metrics are in the scenario's own frame ("the start frame") and the
pose source's odom poses are mapped into it by the start pose. No world is needed, and none is
used: the navigation error is the Euclidean distance from the final pose to the goal (no
geodesic without a map), the path is the pose trace, collisions are not measured (a bump stops
the base as a fault).

Order of a run, nothing moving before the last step: load the scenario and the config, check
every backend's SDK (missing: one line naming the extra, exit 2), open and check the detector
when the agent perceives (a server that does not answer: exit 3; a model that does not load:
exit 2), build the agent (a kind that needs ground truth, or a perceiving one without a
detector, is refused, exit 2), print the plan and ask for confirmation (y/N; without a terminal
and without --yes: refuse, exit 2), open every device (one that does not answer: zero whatever
was opened, close it, exit 3), wait until the base is enabled and the pose and camera deliver,
then run the loop on the wall clock.

Exit status: 0 / 1 as in simulation (the scenario's `expect`), 3 after a fault (DriverError,
SensorFault, an agent or detector error): stop_reason "fault"; 128 + signum after a stop
signal (130 Ctrl-C / SIGINT, 143 SIGTERM, 129 SIGHUP, 131 SIGQUIT): stop_reason "interrupted"
with `interrupted_by`. Whatever ends the loop, the base is commanded zero and every device is
closed (the base's close() sends zero, standby and brake); the process's stop path
(testbench.hal.stop_path) also closes the base on an escaped exception or at exit. A second
signal while stopping raises SignalStop, a KeyboardInterrupt (the devices are still closed).

Modules: hardware_config (hardware.yaml, FILE:LINE errors), signals (stop requests), pacing
(wall-clock waiting), adapters (pose mount, camera reader), devices (opening, readiness),
detector (the configured detector and its check), task (the start frame), camera_mount,
agent_setup, trace (the loop's configuration and trace), steps (the devices as the shared
control loop's steps), loop (`drive`), results (result.json, exit codes), session
(`prepare_on_robot`: an OnRobotConfig to a PreparedRun, whose `drive()` runs it). The command
itself (the plan printed, the confirmation, the progress line) is testbench.cli.on_robot.
"""

from testbench.runner.on_robot.adapters import LatestFrameReader, MountedPoseSource
from testbench.runner.on_robot.agent_setup import (
    PERCEIVING_KINDS,
    build_on_robot_agent,
    label_matcher,
    needs_detector,
)
from testbench.runner.on_robot.camera_mount import camera_mount_matrix, camera_pose
from testbench.runner.on_robot.detector import ServicedDetector, open_detector, probe_frame
from testbench.runner.on_robot.devices import (
    Devices,
    check_backends,
    open_devices,
    wait_until_ready,
)
from testbench.runner.on_robot.loop import drive
from testbench.runner.on_robot.pacing import SERVICE_PERIOD_S, Waiter, WallClockWaiter
from testbench.runner.on_robot.results import (
    EXIT_BAD_INPUT,
    EXIT_FAULT,
    EXIT_SIGINT,
    EXIT_SIGTERM,
    METRICS_NOTE,
    SIGNAL_EXIT,
    exit_code,
    on_robot_result,
    result_json,
    write_outputs,
)
from testbench.runner.on_robot.session import (
    DeviceOpener,
    OnRobotConfig,
    OnRobotOutcome,
    PreparedRun,
    describe_plan,
    prepare_on_robot,
)
from testbench.runner.on_robot.signals import Interrupted, StopRequest, stop_on_signals
from testbench.runner.on_robot.steps import RobotSteps
from testbench.runner.on_robot.task import OdomContext, Task, reference_path_odom
from testbench.runner.on_robot.trace import POSE_HOLD_S, DriveTrace, LoopConfig, LoopProgress

__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_FAULT",
    "EXIT_SIGINT",
    "EXIT_SIGTERM",
    "METRICS_NOTE",
    "PERCEIVING_KINDS",
    "POSE_HOLD_S",
    "SERVICE_PERIOD_S",
    "SIGNAL_EXIT",
    "DeviceOpener",
    "Devices",
    "DriveTrace",
    "Interrupted",
    "LatestFrameReader",
    "LoopConfig",
    "LoopProgress",
    "MountedPoseSource",
    "OdomContext",
    "OnRobotConfig",
    "OnRobotOutcome",
    "PreparedRun",
    "RobotSteps",
    "ServicedDetector",
    "StopRequest",
    "Task",
    "Waiter",
    "WallClockWaiter",
    "build_on_robot_agent",
    "camera_mount_matrix",
    "camera_pose",
    "check_backends",
    "describe_plan",
    "drive",
    "exit_code",
    "label_matcher",
    "needs_detector",
    "on_robot_result",
    "open_detector",
    "open_devices",
    "prepare_on_robot",
    "probe_frame",
    "reference_path_odom",
    "result_json",
    "stop_on_signals",
    "wait_until_ready",
    "write_outputs",
]
