"""Fault options of the emulated chassis (times in seconds on its Clock)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ChassisFaults:
    """What goes wrong, and when.

    can_frame_drop: probability that a frame the chassis sends is lost; rx_frame_drop: the same
    for frames it receives; delay_s: every sent frame arrives this late; silent_after_s /
    silent_for_s (base_silence): from that time the chassis sends nothing (for that long, or for
    good when None); error_after_s with error_motor / error_flags (ErrorReport fields and flag
    bits): the chassis reports that error from then on, until cleared; odometry_jump_after_s:
    from then on every other odometry frame pair carries counters shifted by 2**31 mm (a
    corrupt reading; the pairs between are true), odometry_jump_count times (None: for good);
    seed: the numpy Generator's seed for the drops."""

    can_frame_drop: float = 0.0
    rx_frame_drop: float = 0.0
    delay_s: float = 0.0
    silent_after_s: float | None = None
    silent_for_s: float | None = None
    error_after_s: float | None = None
    error_motor: int = 0
    error_flags: int = 0
    odometry_jump_after_s: float | None = None
    odometry_jump_count: int | None = None
    seed: int = 0

    def __post_init__(self) -> None:
        for name in ("can_frame_drop", "rx_frame_drop"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"{name} must be a probability in [0, 1], got {value}")
        if self.delay_s < 0:
            raise ValueError(f"delay_s must be >= 0, got {self.delay_s}")
        if self.odometry_jump_count is not None and self.odometry_jump_count < 0:
            raise ValueError(f"odometry_jump_count must be >= 0, got {self.odometry_jump_count}")

    def silent_at(self, t_s: float) -> bool:
        if self.silent_after_s is None or t_s < self.silent_after_s:
            return False
        return self.silent_for_s is None or t_s < self.silent_after_s + self.silent_for_s
