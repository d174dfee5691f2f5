"""The agent's own limits: a share of the scenario's time and distance, and the odometer.

Seconds are the agent's (simulated) clock, metres are driven in the odom frame.
"""

from __future__ import annotations

from dataclasses import dataclass

from gcvln.types import Pose2D


@dataclass(frozen=True)
class Budget:
    """The agent's own limits (simulated seconds, metres driven); None = unbounded."""

    time_s: float | None = None
    distance_m: float | None = None

    @classmethod
    def from_limits(
        cls, time_limit_s: float | None, distance_limit_m: float | None, fraction: float
    ) -> Budget:
        """config.budget.budget_fraction of the scenario's limits (method.md section 6)."""
        return cls(
            None if time_limit_s is None else fraction * time_limit_s,
            None if distance_limit_m is None else fraction * distance_limit_m,
        )

    def spent(self, now_s: float, driven_m: float, scale: float = 1.0) -> bool:
        """Whether `scale` times the budget is used up at now_s after driving driven_m."""
        return (self.time_s is not None and now_s >= self.time_s * scale) or (
            self.distance_m is not None and driven_m >= self.distance_m * scale
        )

    def past_hard_limit(self, now_s: float, driven_m: float, fraction: float) -> bool:
        """Half-way between the budget and the scenario's limit (the budget being `fraction`
        of it): a final drive begun when the budget ran out ends here."""
        extra = 0.5 * (1.0 - fraction) / fraction if fraction > 0 else 0.0
        return self.spent(now_s, driven_m, 1.0 + extra)


class Odometer:
    """Metres driven, summed over the poses it is given (odom frame)."""

    def __init__(self) -> None:
        self.driven_m = 0.0
        self.last: Pose2D | None = None

    def update(self, pose: Pose2D) -> float:
        if self.last is not None:
            self.driven_m += pose.distance_to(self.last)
        self.last = pose
        return self.driven_m
