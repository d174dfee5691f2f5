"""`testbench run SCENARIO --hardware CONFIG`: pre-flight, the plan, confirmation, the run."""

from __future__ import annotations

import argparse
import logging
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import TextIO

from gcvln.ports import Clock
from testbench.errors import BadInputError
from testbench.robot_model import RobotModel
from testbench.runner.episode import Progress
from testbench.runner.hardware_config import HardwareConfig
from testbench.runner.on_robot.agent_setup import (
    build_on_robot_agent,
    label_matcher,
    needs_detector,
)
from testbench.runner.on_robot.camera_mount import camera_mount_matrix
from testbench.runner.on_robot.detector import ServicedDetector, open_detector
from testbench.runner.on_robot.devices import Devices, check_backends, open_devices
from testbench.runner.on_robot.loop import DriveTrace, LoopSettings, drive
from testbench.runner.on_robot.pacing import Waiter
from testbench.runner.on_robot.results import (
    EXIT_SIGINT,
    METRICS_NOTE,
    SIGNAL_EXIT,
    exit_code,
    on_robot_result,
    write_outputs,
)
from testbench.runner.on_robot.signals import Interrupted, StopRequest, stop_on_signals
from testbench.runner.on_robot.task import Task
from testbench.runner.result import Result
from testbench.scenario import Scenario

log = logging.getLogger(__name__)

DeviceOpener = Callable[[HardwareConfig, RobotModel, Clock, StopRequest], Devices]


def describe_plan(
    scenario: Scenario, config: HardwareConfig, robot: RobotModel, config_file: str
) -> str:
    """What the run will do, for the person next to the robot."""
    start = scenario.robot.start
    limits = robot.limits
    lines = [
        f"on-robot run of {scenario.name} ({config_file})",
        f"  robot:       {robot.name}",
        f"  base:        {config.base.backend} on {config.base.where()}",
        f"  camera:      {config.camera.where()}",
        f"  pose:        {config.pose.where()}",
        f"  detector:    {_detector_line(scenario, config)}",
        f"  agent:       {scenario.agent.kind} (ablation {scenario.agent.ablation.value})",
        f"  instruction: {scenario.instruction.strip()}",
        f"  start:       the robot's current pose = ({start.at[0]:g}, {start.at[1]:g}) m,"
        f" yaw {start.yaw:g} deg (odom origin)",
        f"  goal:        ({scenario.goal.at[0]:g}, {scenario.goal.at[1]:g}) m,"
        f" radius {scenario.goal.radius:g} m",
        f"  limits:      {scenario.limits.time_s:g} s, {scenario.limits.distance_m:g} m;"
        f" speed <= {limits.max_linear_speed_m_s:g} m/s, {limits.max_angular_speed_rad_s:g}"
        f" rad/s; control {config.control.rate_hz:g} Hz",
        "  stop:        Ctrl-C (or SIGTERM, SIGHUP, SIGQUIT) commands zero and closes every device",
        "  writes:      result.json and trace.json (no run.mcap on the robot yet)",
    ]
    return "\n".join(lines)


def _detector_line(scenario: Scenario, config: HardwareConfig) -> str:
    if config.detector is None:
        return "none"
    if not needs_detector(scenario):
        return f"{config.detector.where()}; not used (agent {scenario.agent.kind} does not look)"
    return config.detector.where()


def confirm(stdin: TextIO, stderr: TextIO) -> None:
    """Ask y/N on stdin; BadInputError (exit 2, nothing started) unless the answer is yes."""
    isatty = getattr(stdin, "isatty", None)
    if stdin is None or isatty is None or not isatty():
        raise BadInputError(
            "no terminal to confirm on: pass --yes to drive the robot without asking;"
            " nothing was started"
        )
    stderr.write("The robot will move. Area clear and e-stop in reach? [y/N] ")
    stderr.flush()
    answer = stdin.readline()
    if answer.strip().lower() not in ("y", "yes"):
        raise BadInputError("not confirmed: nothing was started")


def run_on_robot(
    args: argparse.Namespace,
    *,
    stdin: TextIO | None = None,
    stdout: TextIO | None = None,
    stderr: TextIO | None = None,
    opener: DeviceOpener | None = None,
    clock: Clock | None = None,
    waiter: Waiter | None = None,
) -> int:
    """`testbench run SCENARIO --hardware CONFIG [--yes] [--out DIR] [--set ...]`.

    Nothing moves before the last step: load the scenario and the config, check every
    backend's SDK (exit 2), open and check the detector when the agent perceives (exit 3 when
    the server does not answer, 2 when the model does not load), build the agent (exit 2),
    print the plan, confirm (exit 2), open the devices (exit 3), drive.
    opener/clock/waiter default to the real devices (open_devices), the wall clock
    (MonotonicClock) and wall-clock sleeping; tests inject emulated ones."""
    from gcvln.config import AgentConfig
    from testbench.hal.clock import MonotonicClock
    from testbench.robot_model import find_robot
    from testbench.runner.api import default_out_dir
    from testbench.runner.hardware_config import load_hardware_config
    from testbench.scenario import load_scenario

    stdin = stdin if stdin is not None else sys.stdin
    stdout = stdout if stdout is not None else sys.stdout
    stderr = stderr if stderr is not None else sys.stderr
    if getattr(args, "seed", None) is not None:
        log.info("--seed only changes the agent's random choices on the robot")
    scenario = load_scenario(Path(args.scenario), getattr(args, "overrides", []) or [])
    config = load_hardware_config(args.hardware)
    if config.robot != scenario.robot.model:
        raise BadInputError(
            f"{args.hardware}: robot '{config.robot}' but the scenario is for"
            f" '{scenario.robot.model}'"
        )
    robot = find_robot(config.robot)
    seed = scenario.seed if getattr(args, "seed", None) is None else int(args.seed)
    agent_config = AgentConfig(seed=seed).with_params(scenario.agent.params)
    if opener is None:
        check_backends(config)
    detector: ServicedDetector | None = None
    matcher = None
    if needs_detector(scenario) and config.detector is not None:
        matcher = label_matcher(scenario, agent_config)
        detector = open_detector(
            config.detector, config.config_dir, matcher.matches, str(args.hardware)
        )
    agent = build_on_robot_agent(scenario, robot, agent_config, detector, matcher)
    stdout.write(describe_plan(scenario, config, robot, str(args.hardware)) + "\n")
    stdout.flush()
    if not getattr(args, "yes", False):
        confirm(stdin, stderr)
    out = Path(args.out) if getattr(args, "out", None) else default_out_dir(scenario.name, "robot-")
    clock = clock or MonotonicClock()
    stop = StopRequest()
    task = Task.from_scenario(scenario)
    settings = LoopSettings(
        control_rate_hz=config.control.rate_hz, sensor_timeout_s=agent_config.sensor_timeout_s
    )
    wall_start = time.perf_counter()
    with stop_on_signals(stop):
        try:
            devices = (opener or open_devices)(config, robot, clock, stop)
        except Interrupted as exc:
            stderr.write(f"testbench run: {exc.signal_name} while starting: nothing was driven\n")
            return SIGNAL_EXIT.get(exc.signal_name, EXIT_SIGINT)
        if detector is not None:
            detector.service = _servicing(devices, stop)
        try:
            stderr.write("devices up: driving\n")
            trace = drive(
                agent,
                devices,
                task,
                settings,
                stop=stop,
                waiter=waiter,
                camera_mount=camera_mount_matrix(robot),
                progress=_progress_writer(scenario.name, stderr),
            )
        finally:
            if detector is not None:
                detector.service = None
            devices.close()
    result = on_robot_result(
        scenario, task, trace, config.base.backend, time.perf_counter() - wall_start, seed
    )
    result.scenario_file = str(args.scenario)
    result.out_dir = str(out)
    write_outputs(out, result, trace, str(args.hardware))
    _print_summary(result, trace, stdout)
    return exit_code(scenario, result, trace)


def _servicing(devices: Devices, stop: StopRequest) -> Callable[[], bool]:
    """What a detection in progress calls meanwhile: tick the base; False once asked to stop."""

    def service() -> bool:
        devices.base.tick()
        return not stop.requested

    return service


def _progress_writer(name: str, stream: TextIO) -> Callable[[Progress], None]:
    from testbench.cli.progress import ProgressLine

    return ProgressLine(name, stream).update


def _print_summary(result: Result, trace: DriveTrace, stream: TextIO) -> None:
    from testbench.cli.progress import print_result_table

    print_result_table(result, stream)
    if trace.interrupted_by:
        stream.write(f"stopped by {trace.interrupted_by}: zero commanded, devices closed\n")
    stream.write(METRICS_NOTE + "\n")


__all__ = ["DeviceOpener", "confirm", "describe_plan", "run_on_robot"]
