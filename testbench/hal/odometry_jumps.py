"""Physically impossible wheel-odometry jumps: the per-reading travel limit and the burst rule.

A reading whose wheel travel since the last accepted one exceeds JumpLimit (twice the fastest
rim speed the base can command, over that interval but at least 0.1 s, plus 5 mm) is not
integrated. JUMP_BURST_COUNT such readings within JUMP_BURST_WINDOW_S is a driver fault: the
counters cannot be trusted (a corrupt stream, a failing encoder), so the base is stopped.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass

from gcvln.types import RobotSpec
from testbench.hal.constants import DEFAULT_GEOMETRY, TRIGGER_A_SPEC, DeltaOmniGeometry

JUMP_MARGIN = 2.0  # the limits in robot.yaml are assumptions: allow twice as fast
JUMP_MIN_INTERVAL_S = 0.1  # readings bunched by a busy bus or a USB buffer are not faster
JUMP_SLACK_M = 0.005  # mm counters, rounding
JUMP_BURST_COUNT = 5
JUMP_BURST_WINDOW_S = 1.0


@dataclass(frozen=True)
class JumpLimit:
    """The most a wheel rim (m) may travel between two odometry readings `interval_s` apart."""

    max_rim_speed_m_s: float
    margin: float = JUMP_MARGIN
    min_interval_s: float = JUMP_MIN_INTERVAL_S
    slack_m: float = JUMP_SLACK_M

    @classmethod
    def for_robot(
        cls, robot: RobotSpec = TRIGGER_A_SPEC, geometry: DeltaOmniGeometry = DEFAULT_GEOMETRY
    ) -> JumpLimit:
        """From the robot's limits: a delta-omni rim moves at most v_max + L * w_max."""
        return cls(
            robot.max_linear_speed_m_s + geometry.wheel_distance_m * robot.max_angular_speed_rad_s
        )

    def max_travel_m(self, interval_s: float) -> float:
        interval = max(interval_s, self.min_interval_s)
        return self.margin * self.max_rim_speed_m_s * interval + self.slack_m

    def allows(self, travel_m: Iterable[float], interval_s: float) -> bool:
        """Every wheel's travel (m, signed) within max_travel_m(interval_s)."""
        limit = self.max_travel_m(interval_s)
        return all(abs(d) <= limit for d in travel_m)


class JumpBurst:
    """Rejected readings in a sliding time window; a burst is count or more within window_s."""

    def __init__(
        self, count: int = JUMP_BURST_COUNT, window_s: float = JUMP_BURST_WINDOW_S
    ) -> None:
        self.count = count
        self.window_s = window_s
        self._stamps: deque[float] = deque()

    def note(self, stamp_s: float) -> bool:
        """Count a rejection at stamp_s (seconds, the driver's clock); True when it is a burst."""
        self._stamps.append(stamp_s)
        while self._stamps and stamp_s - self._stamps[0] > self.window_s:
            self._stamps.popleft()
        return len(self._stamps) >= self.count

    def recent(self, now_s: float) -> bool:
        """A rejection within the last window_s."""
        return bool(self._stamps) and now_s - self._stamps[-1] <= self.window_s


__all__ = [
    "JUMP_BURST_COUNT",
    "JUMP_BURST_WINDOW_S",
    "JUMP_MARGIN",
    "JUMP_MIN_INTERVAL_S",
    "JUMP_SLACK_M",
    "JumpBurst",
    "JumpLimit",
]
