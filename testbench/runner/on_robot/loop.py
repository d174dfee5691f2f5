"""The on-robot run of the shared control loop (`drive`): the robot's steps on the devices'
clock, the zero it always ends with, the settling after it."""

from __future__ import annotations

import contextlib
import logging
import math
from collections.abc import Callable

from gcvln.ports import Agent
from gcvln.types import FloatArray, PoseStamped, Twist
from testbench.errors import RuntimeFault
from testbench.runner.control_loop import LoopLimits, Progress, run_control_loop
from testbench.runner.episode.failure_inputs import agent_events, agent_state
from testbench.runner.on_robot.adapters import zero
from testbench.runner.on_robot.devices import Devices
from testbench.runner.on_robot.pacing import Waiter, WallClockWaiter
from testbench.runner.on_robot.signals import Interrupted, StopRequest
from testbench.runner.on_robot.steps import RobotSteps
from testbench.runner.on_robot.task import Task
from testbench.runner.on_robot.trace import DriveTrace, LoopConfig

log = logging.getLogger(__name__)


def drive(
    agent: Agent,
    devices: Devices,
    task: Task,
    config: LoopConfig | None = None,
    *,
    stop: StopRequest | None = None,
    waiter: Waiter | None = None,
    camera_mount: FloatArray | None = None,
    progress: Callable[[Progress], None] | None = None,
) -> DriveTrace:
    """Run the agent on opened devices until it stops, a limit is reached, a fault or a stop
    request; always ends by commanding zero (it does not close the devices).

    The agent sees Observation(clock time, pose (odom), the newest camera frame, base state)
    at control_rate_hz; the base is serviced (tick) between control steps by `waiter`.
    `camera_mount` (4x4 base_link -> optical) replaces each frame's camera_pose by the latest
    odom pose composed with it (the camera driver does not know the robot's pose)."""
    config = config or LoopConfig()
    stop = stop or StopRequest()
    clock = devices.clock
    waiter = waiter or WallClockWaiter(clock)
    trace = DriveTrace()
    trace.record(0.0, task.start)
    needs_camera = bool(getattr(agent, "needs_camera", True))
    steps = RobotSteps(devices, task, config, trace, stop, waiter, camera_mount, needs_camera)
    limits = LoopLimits(
        task.time_limit_s,
        task.distance_limit_m,
        config.sensor_timeout_s,
        config.progress_period_s,
    )
    try:
        run_control_loop(steps, agent, trace, limits, task.goal_distance_m, progress)
    except Interrupted as exc:  # a stop signal, seen between two control steps
        trace.stop_reason, trace.interrupted_by = "interrupted", exc.signal_name
    except KeyboardInterrupt as exc:  # Ctrl-C without a handler, or a second stop signal
        trace.stop_reason = "interrupted"
        trace.interrupted_by = stop.signal_name or getattr(exc, "signal_name", "SIGINT")
    except Exception as exc:  # an agent bug must not leave the robot driving
        log.exception("the agent failed")
        trace.stop_reason, trace.fault = "fault", f"agent error: {type(exc).__name__}: {exc}"
    finally:
        zero(devices.base)
        trace.final_command = getattr(devices.base, "commanded", Twist())
        trace.duration_s = clock.now_s() - steps.t0_s
        trace.events, trace.agent_state = agent_events(agent), agent_state(agent)
    _settle(devices, task, trace, config, waiter, steps.t0_s)
    return trace


def _settle(
    devices: Devices,
    task: Task,
    trace: DriveTrace,
    config: LoopConfig,
    waiter: Waiter,
    t0_s: float,
) -> None:
    """After the zero, follow the pose until the base is at rest (or settle_s passed) and end
    the trace there: a real base coasts, and the metrics are about where it came to rest."""
    clock = devices.clock
    start_s = clock.now_s()
    period_s = 1.0 / config.control_rate_hz
    last: PoseStamped | None = None

    def service() -> bool:
        with contextlib.suppress(RuntimeFault):  # a faulted base keeps itself stopped
            devices.base.tick()
        return True

    try:
        while clock.now_s() - start_s < config.settle_s:
            waiter.wait_until(clock.now_s() + period_s, service)
            pose = devices.pose.read()
            if pose is None:
                continue
            previous, last = last, pose
            if previous is not None:
                step_m = previous.pose.distance_to(pose.pose)
                turn_rad = abs(math.remainder(pose.pose.yaw - previous.pose.yaw, 2 * math.pi))
                if step_m < config.settle_step_m and turn_rad < 2 * config.settle_step_m:
                    break
    except (RuntimeFault, KeyboardInterrupt) as exc:
        log.warning("stopped following the pose after the stop: %s", exc or type(exc).__name__)
    trace.settle_s = clock.now_s() - start_s
    if last is not None:
        trace.stamps_s.append(clock.now_s() - t0_s)
        trace.poses.append(task.to_start_frame(last.pose))


__all__ = ["drive"]
