"""An on-robot run in two steps: prepare (load, check, build; nothing moves), then drive."""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from gcvln.ports import Agent, Clock
from testbench.errors import BadInputError
from testbench.robot_model import RobotModel
from testbench.runner.control_loop import Progress
from testbench.runner.evaluation.result import Result
from testbench.runner.on_robot.agent_setup import (
    build_on_robot_agent,
    label_matcher,
    needs_detector,
)
from testbench.runner.on_robot.camera_mount import camera_mount_matrix
from testbench.runner.on_robot.detector import ServicedDetector, open_detector
from testbench.runner.on_robot.devices import Devices, check_backends, open_devices
from testbench.runner.on_robot.hardware_config import HardwareConfig
from testbench.runner.on_robot.loop import drive
from testbench.runner.on_robot.pacing import Waiter
from testbench.runner.on_robot.results import exit_code, on_robot_result, write_outputs
from testbench.runner.on_robot.signals import StopRequest, stop_on_signals
from testbench.runner.on_robot.task import Task
from testbench.runner.on_robot.trace import DriveTrace, LoopConfig
from testbench.scenario import Scenario

log = logging.getLogger(__name__)

DeviceOpener = Callable[[HardwareConfig, RobotModel, Clock, StopRequest], Devices]


@dataclass(frozen=True)
class OnRobotConfig:
    """What an on-robot run is asked to do: `testbench run SCENARIO --hardware CONFIG`."""

    scenario_file: Path
    hardware_file: Path
    out_dir: Path | None = None  # None: runs/robot-<name>-<time>/
    overrides: tuple[str, ...] = ()  # `--set KEY=VALUE` texts, applied to the scenario
    seed: int | None = None  # None: the scenario's (on the robot it only seeds the agent)
    check_sdks: bool = True  # False when devices are injected (tests): no SDK is needed


@dataclass(frozen=True)
class OnRobotOutcome:
    """How an on-robot run ended: its result (start frame), the pose trace, the exit status."""

    result: Result
    trace: DriveTrace
    exit_status: int


@dataclass
class PreparedRun:
    """An on-robot run checked and built, no device opened: show `plan()`, then `drive()`."""

    config: OnRobotConfig
    scenario: Scenario
    hardware: HardwareConfig
    robot: RobotModel
    agent: Agent
    detector: ServicedDetector | None
    seed: int
    sensor_timeout_s: float
    out_dir: Path

    def plan(self) -> str:
        """What the run will do, for the person next to the robot."""
        return describe_plan(
            self.scenario, self.hardware, self.robot, str(self.config.hardware_file)
        )

    def drive(
        self,
        *,
        opener: DeviceOpener | None = None,
        clock: Clock | None = None,
        waiter: Waiter | None = None,
        progress: Callable[[Progress], None] | None = None,
        announce: Callable[[str], None] | None = None,
    ) -> OnRobotOutcome:
        """Open the devices, drive, close them, write result.json and trace.json.

        opener/clock/waiter default to the real devices (open_devices), the wall clock
        (MonotonicClock) and wall-clock sleeping; tests inject emulated ones. `announce` hears
        "devices up: driving". Raises Interrupted when a stop signal comes while the devices
        come up (nothing was driven)."""
        from testbench.hal.clock import MonotonicClock

        clock = clock or MonotonicClock()
        stop = StopRequest()
        task = Task.from_scenario(self.scenario)
        loop_config = LoopConfig(
            control_rate_hz=self.hardware.control.rate_hz, sensor_timeout_s=self.sensor_timeout_s
        )
        wall_start = time.perf_counter()
        with stop_on_signals(stop):
            devices = (opener or open_devices)(self.hardware, self.robot, clock, stop)
            if self.detector is not None:
                self.detector.service = _servicing(devices, stop)
            try:
                if announce is not None:
                    announce("devices up: driving")
                trace = drive(
                    self.agent,
                    devices,
                    task,
                    loop_config,
                    stop=stop,
                    waiter=waiter,
                    camera_mount=camera_mount_matrix(self.robot),
                    progress=progress,
                )
            finally:
                if self.detector is not None:
                    self.detector.service = None
                devices.close()
        result = on_robot_result(
            self.scenario,
            task,
            trace,
            self.hardware.base.backend,
            time.perf_counter() - wall_start,
            self.seed,
        )
        result.scenario_file = str(self.config.scenario_file)
        result.out_dir = str(self.out_dir)
        write_outputs(self.out_dir, result, trace, str(self.config.hardware_file))
        return OnRobotOutcome(result, trace, exit_code(self.scenario, result, trace))


def prepare_on_robot(config: OnRobotConfig) -> PreparedRun:
    """Everything before anything moves: load the scenario and the hardware config, check every
    backend's SDK (exit 2), open and check the detector when the agent perceives (exit 3 when
    the server does not answer, 2 when the model does not load), build the agent (exit 2)."""
    from gcvln.config import AgentConfig
    from testbench.robot_model import find_robot
    from testbench.runner.on_robot.hardware_config import load_hardware_config
    from testbench.runner.one_run import default_out_dir
    from testbench.scenario import load_scenario

    if config.seed is not None:
        log.info("--seed only changes the agent's random choices on the robot")
    scenario = load_scenario(config.scenario_file, list(config.overrides))
    hardware = load_hardware_config(config.hardware_file)
    if hardware.robot != scenario.robot.model:
        raise BadInputError(
            f"{config.hardware_file}: robot '{hardware.robot}' but the scenario is for"
            f" '{scenario.robot.model}'"
        )
    robot = find_robot(hardware.robot)
    seed = scenario.seed if config.seed is None else int(config.seed)
    agent_config = AgentConfig(seed=seed).with_params(scenario.agent.params)
    if config.check_sdks:
        check_backends(hardware)
    detector: ServicedDetector | None = None
    matcher = None
    if needs_detector(scenario) and hardware.detector is not None:
        matcher = label_matcher(scenario, agent_config)
        detector = open_detector(
            hardware.detector, hardware.config_dir, matcher.matches, str(config.hardware_file)
        )
    agent = build_on_robot_agent(scenario, robot, agent_config, detector, matcher)
    out = config.out_dir or default_out_dir(scenario.name, "robot-")
    return PreparedRun(
        config, scenario, hardware, robot, agent, detector, seed, agent_config.sensor_timeout_s, out
    )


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


def _servicing(devices: Devices, stop: StopRequest) -> Callable[[], bool]:
    """What a detection in progress calls meanwhile: tick the base; False once asked to stop."""

    def service() -> bool:
        devices.base.tick()
        return not stop.requested

    return service


__all__ = [
    "DeviceOpener",
    "OnRobotConfig",
    "OnRobotOutcome",
    "PreparedRun",
    "describe_plan",
    "prepare_on_robot",
]
