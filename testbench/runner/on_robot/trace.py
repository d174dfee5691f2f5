"""What the on-robot loop is given (its configuration) and what it keeps (the drive trace)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from gcvln.types import FloatArray, Pose2D, Twist
from testbench.runner.control_loop import PROGRESS_PERIOD_S, LoopTrace, Progress

POSE_HOLD_S = 0.25  # no fresh pose for this long: command zero, whatever the agent says

# The live progress snapshot is the simulated runner's (its sim_time_s is wall time here).
LoopProgress = Progress


@dataclass(frozen=True)
class LoopConfig:
    """Rates and timeouts of the on-robot loop (seconds, hertz)."""

    control_rate_hz: float = 20.0
    sensor_timeout_s: float = 10.0  # a sensor silent this long ends the run (fault)
    pose_hold_s: float = POSE_HOLD_S
    progress_period_s: float = PROGRESS_PERIOD_S
    settle_s: float = 1.0  # after the zero: follow the pose until the base is at rest
    settle_step_m: float = 0.001  # at rest: moved less than this between two control steps


@dataclass
class DriveTrace(LoopTrace):
    """What happened: poses (start frame) at every control step, and how it ended."""

    poses: list[Pose2D] = field(default_factory=list)
    interrupted_by: str | None = None
    duration_s: float = 0.0
    overruns: int = 0
    pose_readings: int = 0
    camera_frames: int = 0
    held_still_steps: int = 0
    final_command: Twist = field(default_factory=Twist)
    settle_s: float = 0.0  # how long the base took to come to rest after the zero

    @property
    def path_xy(self) -> FloatArray:
        return np.asarray([(p.x, p.y) for p in self.poses], dtype=float).reshape(-1, 2)

    def record(self, t_s: float, place: Any) -> None:
        self.stamps_s.append(t_s)
        self.poses.append(place)

    def last_xy(self) -> tuple[float, float]:
        return (self.poses[-1].x, self.poses[-1].y)


__all__ = ["POSE_HOLD_S", "DriveTrace", "LoopConfig", "LoopProgress"]
