"""The on-robot control loop on the wall clock (`drive`): its settings and the trace it keeps."""

from __future__ import annotations

import contextlib
import dataclasses
import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from gcvln.ports import Agent
from gcvln.types import FloatArray, Observation, Pose2D, PoseStamped, Stop, Twist
from testbench.errors import RuntimeFault, SensorFault
from testbench.runner.episode import Progress
from testbench.runner.failure_inputs import agent_events, agent_state
from testbench.runner.on_robot.adapters import zero
from testbench.runner.on_robot.camera_mount import camera_pose
from testbench.runner.on_robot.devices import Devices
from testbench.runner.on_robot.pacing import Waiter, WallClockWaiter
from testbench.runner.on_robot.signals import StopRequest
from testbench.runner.on_robot.task import Task
from testbench.runner.sensor_silence import silent_sensor

log = logging.getLogger(__name__)

POSE_HOLD_S = 0.25  # no fresh pose for this long: command zero, whatever the agent says

# The live progress snapshot is the simulated runner's (its sim_time_s is wall time here).
LoopProgress = Progress


@dataclass(frozen=True)
class LoopSettings:
    """Rates and timeouts of the on-robot loop (seconds, hertz)."""

    control_rate_hz: float = 20.0
    sensor_timeout_s: float = 10.0  # a sensor silent this long ends the run (fault)
    pose_hold_s: float = POSE_HOLD_S
    progress_period_s: float = 0.5
    settle_s: float = 1.0  # after the zero: follow the pose until the base is at rest
    settle_step_m: float = 0.001  # at rest: moved less than this between two control steps


@dataclass
class DriveTrace:
    """What happened: poses (start frame) at every control step, and how it ended."""

    stamps_s: list[float] = field(default_factory=list)
    poses: list[Pose2D] = field(default_factory=list)
    planning_ms: list[float] = field(default_factory=list)
    stop_reason: str = "stopped"
    fault: str | None = None
    agent_stopped: bool = False
    interrupted_by: str | None = None
    duration_s: float = 0.0
    control_steps: int = 0
    overruns: int = 0
    pose_readings: int = 0
    camera_frames: int = 0
    held_still_steps: int = 0
    final_command: Twist = field(default_factory=Twist)
    settle_s: float = 0.0  # how long the base took to come to rest after the zero
    # the agent's events and search state at the end (testbench.runner.failure_inputs)
    events: list[dict[str, Any]] = field(default_factory=list)
    agent_state: dict[str, Any] | None = None

    @property
    def path_xy(self) -> FloatArray:
        return np.asarray([(p.x, p.y) for p in self.poses], dtype=float).reshape(-1, 2)


def drive(
    agent: Agent,
    devices: Devices,
    task: Task,
    settings: LoopSettings = LoopSettings(),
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
    stop = stop or StopRequest()
    clock = devices.clock
    waiter = waiter or WallClockWaiter(clock)
    trace = DriveTrace()
    base = devices.base
    needs_camera = bool(getattr(agent, "needs_camera", True))
    period_s = 1.0 / settings.control_rate_hz

    def service() -> bool:
        base.tick()
        return not stop.requested

    t0 = clock.now_s()
    next_s = t0
    latest: PoseStamped | None = None
    last_pose_s = last_frame_s = t0
    driven_m = 0.0
    next_progress_s = 0.0
    trace.stamps_s.append(0.0)
    trace.poses.append(task.start)
    try:
        while True:
            waiter.wait_until(next_s, service)
            if stop.requested:
                trace.stop_reason, trace.interrupted_by = "interrupted", stop.signal_name
                break
            now = clock.now_s()
            elapsed = now - t0
            next_s += period_s
            if next_s <= now:  # a step ran late: skip ahead, do not burst
                trace.overruns += 1
                next_s = now + period_s
            pose = devices.pose.read()
            if pose is not None:
                latest, last_pose_s = pose, now
                trace.pose_readings += 1
            frame = devices.camera.read() if needs_camera else None
            if frame is not None:
                last_frame_s = now
                trace.camera_frames += 1
                if camera_mount is not None and latest is not None:
                    frame = dataclasses.replace(
                        frame, camera_pose=camera_pose(latest.pose, camera_mount)
                    )
            silent = silent_sensor(
                now, last_pose_s, last_frame_s, needs_camera, settings.sensor_timeout_s
            )
            if silent:
                raise SensorFault(silent)
            trace.control_steps += 1
            here = task.to_start_frame(latest.pose) if latest is not None else task.start
            driven_m += math.hypot(here.x - trace.poses[-1].x, here.y - trace.poses[-1].y)
            trace.stamps_s.append(elapsed)
            trace.poses.append(here)
            observation = Observation(now, pose, frame, base.state())
            tic = time.perf_counter()
            action = agent.step(observation)
            trace.planning_ms.append((time.perf_counter() - tic) * 1000.0)
            if isinstance(action, Stop):
                trace.stop_reason, trace.agent_stopped = action.reason, True
                break
            command = action if isinstance(action, Twist) else Twist()
            if now - last_pose_s > settings.pose_hold_s or (
                latest is not None and latest.confidence == 0
            ):
                # Driving on a stale or lost pose is driving blind.
                command = Twist()
                trace.held_still_steps += 1
            base.send(command)
            if elapsed >= task.time_limit_s:
                trace.stop_reason = "time_limit"
                break
            if driven_m >= task.distance_limit_m:
                trace.stop_reason = "distance_limit"
                break
            if progress is not None and elapsed >= next_progress_s:
                next_progress_s = elapsed + settings.progress_period_s
                status = str(getattr(agent, "status", lambda: "")() or "")
                progress(
                    Progress(elapsed, driven_m, task.goal_distance_m((here.x, here.y)), status)
                )
    except RuntimeFault as exc:
        trace.stop_reason, trace.fault = "fault", str(exc)
        log.error("runtime fault: %s", exc)
    except KeyboardInterrupt as exc:  # Ctrl-C without a handler, or a second stop signal
        trace.stop_reason = "interrupted"
        trace.interrupted_by = stop.signal_name or getattr(exc, "signal_name", "SIGINT")
    except Exception as exc:  # an agent bug must not leave the robot driving
        log.exception("the agent failed")
        trace.stop_reason, trace.fault = "fault", f"agent error: {type(exc).__name__}: {exc}"
    finally:
        zero(base)
        trace.final_command = getattr(base, "commanded", Twist())
        trace.duration_s = clock.now_s() - t0
        trace.events, trace.agent_state = agent_events(agent), agent_state(agent)
    _settle(devices, task, trace, settings, waiter, t0)
    return trace


def _settle(
    devices: Devices,
    task: Task,
    trace: DriveTrace,
    settings: LoopSettings,
    waiter: Waiter,
    t0_s: float,
) -> None:
    """After the zero, follow the pose until the base is at rest (or settle_s passed) and end
    the trace there: a real base coasts, and the metrics are about where it came to rest."""
    clock = devices.clock
    start_s = clock.now_s()
    period_s = 1.0 / settings.control_rate_hz
    last: PoseStamped | None = None

    def service() -> bool:
        with contextlib.suppress(RuntimeFault):  # a faulted base keeps itself stopped
            devices.base.tick()
        return True

    try:
        while clock.now_s() - start_s < settings.settle_s:
            waiter.wait_until(clock.now_s() + period_s, service)
            pose = devices.pose.read()
            if pose is None:
                continue
            previous, last = last, pose
            if previous is not None:
                step_m = previous.pose.distance_to(pose.pose)
                turn_rad = abs(math.remainder(pose.pose.yaw - previous.pose.yaw, 2 * math.pi))
                if step_m < settings.settle_step_m and turn_rad < 2 * settings.settle_step_m:
                    break
    except (RuntimeFault, KeyboardInterrupt) as exc:
        log.warning("stopped following the pose after the stop: %s", exc or type(exc).__name__)
    trace.settle_s = clock.now_s() - start_s
    if last is not None:
        trace.stamps_s.append(clock.now_s() - t0_s)
        trace.poses.append(task.to_start_frame(last.pose))


__all__ = ["POSE_HOLD_S", "DriveTrace", "LoopProgress", "LoopSettings", "drive"]
