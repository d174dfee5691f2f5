"""The control loop every run shares, simulated or on the robot: sense, decide, act, check.

A run's steps come from a `ControlSteps` (the simulation's physics steps, or the robot's
devices on the wall clock); the loop itself keeps the trace, the driven distance, the limits,
the agent's timing and the progress snapshots, the same way for both. Times are seconds since
the run's start on the run's clock (simulated or wall), distances metres in the run's frame
(the world, or the start frame on the robot).
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

from gcvln.errors import PerceptionError
from gcvln.ports import Agent
from gcvln.types import Observation, Stop, Twist
from testbench.errors import RuntimeFault

log = logging.getLogger(__name__)

PROGRESS_PERIOD_S = 0.5

XY = tuple[float, float]
Action = Twist | Stop  # what an agent's step returns


@dataclass(frozen=True)
class Progress:
    """A snapshot for the live progress line."""

    sim_time_s: float  # the run's clock: simulated seconds, or wall seconds on the robot
    driven_m: float
    goal_distance_m: float
    status: str


@dataclass(frozen=True)
class LoopLimits:
    """What ends a run the agent has not ended: its time (s), the distance driven (m), a
    sensor silent longer than sensor_timeout_s; and how often progress is reported (s)."""

    time_s: float
    distance_m: float
    sensor_timeout_s: float
    progress_period_s: float = PROGRESS_PERIOD_S

    def reached(self, t_s: float, driven_m: float) -> str | None:
        """The stop reason once a limit is reached, else None."""
        if t_s >= self.time_s:
            return "time_limit"
        if driven_m >= self.distance_m:
            return "distance_limit"
        return None


@dataclass
class LoopTrace:
    """What the loop keeps for every run; the runners' traces add where the robot was."""

    stamps_s: list[float] = field(default_factory=list)
    planning_ms: list[float] = field(default_factory=list)
    stop_reason: str = "stopped"
    fault: str | None = None
    agent_stopped: bool = False
    control_steps: int = 0  # steps the agent was asked for an action
    # the agent's events and its search state at the end (testbench.runner.episode.failure_inputs)
    events: list[dict[str, Any]] = field(default_factory=list)
    agent_state: dict[str, Any] | None = None

    def record(self, t_s: float, place: Any) -> None:
        """Keep where the robot was at t_s (the runner's own type of place)."""
        raise NotImplementedError

    def last_xy(self) -> XY:
        """Where the robot was at the last recorded step (m)."""
        raise NotImplementedError

    def end_by_fault(self, reason: str) -> None:
        self.stop_reason, self.fault = "fault", reason
        log.error("runtime fault: %s", reason)


@dataclass(frozen=True)
class Sensed:
    """One control step's inputs: the agent's observation, where the robot is (`place` for
    the trace, `xy` in metres), and when the pose and the camera last delivered (s)."""

    observation: Observation
    place: Any
    xy: XY
    pose_s: float
    frame_s: float


class ControlSteps(Protocol):
    """Where a loop's steps come from and its commands go; `needs_camera`: whether a silent
    camera ends the run."""

    needs_camera: bool

    def next_step(self) -> float:
        """Advance to the next control step; its time, s since the run's start."""
        ...

    def sense(self) -> Sensed:
        """Read the sensors for the step just reached."""
        ...

    def decided(self, t_s: float, sensed: Sensed, action: Action) -> None:
        """Hear the agent's action before it is acted on (a recording's hook)."""
        ...

    def act(self, action: Action) -> None:
        """Command the base for the action (zero for anything that is not a Twist)."""
        ...


def run_control_loop(
    steps: ControlSteps,
    agent: Agent,
    trace: LoopTrace,
    limits: LoopLimits,
    goal_distance_m: Callable[[XY], float],
    progress: Callable[[Progress], None] | None = None,
) -> None:
    """Step the agent until it stops (stop_reason its Stop's reason), a limit ends the run
    ("time_limit", "distance_limit") or a fault does ("fault": a RuntimeFault, a sensor
    silent too long, a PerceptionError: the detector stopped answering). `trace` holds the
    start already; every step's place is recorded before the agent is asked. Anything else
    raised (by the steps or the agent) is the caller's to handle."""
    driven_m = 0.0
    next_progress_s = 0.0
    try:
        while True:
            t_s = steps.next_step()
            sensed = steps.sense()
            last_x, last_y = trace.last_xy()
            driven_m += math.hypot(sensed.xy[0] - last_x, sensed.xy[1] - last_y)
            trace.record(t_s, sensed.place)
            silent = silent_sensor(
                t_s, sensed.pose_s, sensed.frame_s, steps.needs_camera, limits.sensor_timeout_s
            )
            if silent:
                trace.end_by_fault(silent)
                return
            trace.control_steps += 1
            tic = time.perf_counter()
            action = agent.step(sensed.observation)
            trace.planning_ms.append((time.perf_counter() - tic) * 1000.0)
            steps.decided(t_s, sensed, action)
            if isinstance(action, Stop):
                trace.stop_reason, trace.agent_stopped = action.reason, True
                return
            steps.act(action)
            limit = limits.reached(t_s, driven_m)
            if limit is not None:
                trace.stop_reason = limit
                return
            if progress is not None and t_s >= next_progress_s:
                next_progress_s = t_s + limits.progress_period_s
                status = str(getattr(agent, "status", lambda: "")() or "")
                progress(Progress(t_s, driven_m, goal_distance_m(sensed.xy), status))
    except RuntimeFault as exc:
        trace.end_by_fault(str(exc))
    except PerceptionError as exc:  # a detector that stopped answering: a safe stop
        trace.end_by_fault(f"PerceptionError: {exc}")


def silent_sensor(
    now_s: float, last_pose_s: float, last_frame_s: float, needs_camera: bool, timeout_s: float
) -> str | None:
    """Why the run must end when a sensor has been silent longer than `timeout_s`, else None.

    Times are on the loop's clock; the pose sensor is checked first, the camera only when the
    agent needs it."""
    if now_s - last_pose_s > timeout_s:
        return f"pose sensor silent for {now_s - last_pose_s:.1f} s (limit {timeout_s:g} s)"
    if needs_camera and now_s - last_frame_s > timeout_s:
        return f"camera silent for {now_s - last_frame_s:.1f} s (limit {timeout_s:g} s)"
    return None


__all__ = [
    "PROGRESS_PERIOD_S",
    "Action",
    "ControlSteps",
    "LoopLimits",
    "LoopTrace",
    "Progress",
    "Sensed",
    "run_control_loop",
    "silent_sensor",
]
