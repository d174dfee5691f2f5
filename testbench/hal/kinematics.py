"""TRIGGER-A "delta omni" kinematics and the vendor's odometry from cumulative wheel distances.

Wheels at 60, 180 and -60 degrees around the centre (hardware.md). Rim speeds v0, v1, v2 in m/s,
body twist in the body frame (x forward, y left, yaw counter-clockwise). The odometry frames
carry dl = -s0, dr = +s2, dl2 = -s1 (s_i: rim distance of wheel i, mm, cumulative).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from gcvln.types import Pose2D, Twist, wrap_angle
from testbench.hal.constants import DEFAULT_GEOMETRY, DeltaOmniGeometry
from testbench.hal.odometry_jumps import JumpLimit

SQRT3 = math.sqrt(3.0)


def inverse(
    twist: Twist, geometry: DeltaOmniGeometry = DEFAULT_GEOMETRY
) -> tuple[float, float, float]:
    """Wheel rim speeds (v0, v1, v2) in m/s for a body twist."""
    lw = geometry.wheel_distance_m * twist.wz
    v0 = -(SQRT3 / 2.0) * twist.vx + twist.vy / 2.0 + lw
    v1 = -twist.vy + lw
    v2 = (SQRT3 / 2.0) * twist.vx + twist.vy / 2.0 + lw
    return v0, v1, v2


def forward(
    v0: float, v1: float, v2: float, geometry: DeltaOmniGeometry = DEFAULT_GEOMETRY
) -> Twist:
    """Body twist from wheel rim speeds (m/s)."""
    return Twist(
        (v2 - v0) / SQRT3,
        (v0 - 2.0 * v1 + v2) / 3.0,
        (v0 + v1 + v2) / (3.0 * geometry.wheel_distance_m),
    )


def odometry_increment(
    d_dl_m: float, d_dr_m: float, d_dl2_m: float, geometry: DeltaOmniGeometry = DEFAULT_GEOMETRY
) -> Pose2D:
    """Body-frame displacement (dx, dy, dtheta) from increments of dl, dr, dl2 (metres)."""
    w = geometry.odom_width_m
    return Pose2D(
        (d_dl_m + d_dr_m) * SQRT3 / 3.0,
        (2.0 / 3.0) * d_dl2_m + (d_dr_m - d_dl_m) / 3.0,
        (d_dr_m - d_dl_m - d_dl2_m) / (w * SQRT3),
    )


def integrate(pose: Pose2D, increment: Pose2D) -> Pose2D:
    """Apply a body-frame increment, rotating the translation by the mid-step heading."""
    mid = pose.yaw + increment.yaw / 2.0
    c, s = math.cos(mid), math.sin(mid)
    return Pose2D(
        pose.x + c * increment.x - s * increment.y,
        pose.y + s * increment.x + c * increment.y,
        wrap_angle(pose.yaw + increment.yaw),
    )


Counters = tuple[int, int, int]  # dl, dr, dl2 in mm, as read


@dataclass
class WheelOdometry:
    """Integrates the cumulative i32 wheel counters (mm) into a pose in the odom frame.

    The first reading sets the reference; counters wrap modulo 2**32 (a wrap is ordinary
    travel). An update needs both a fresh 0xB3 (dl, dr) and a fresh 0xB4 (dl2), so a dropped
    frame only delays the update. A reading that travelled further than `limit` allows since
    the last accepted one (stamps in seconds on the driver's clock) is not integrated and is
    counted in `rejected`. The reference stays, so a lone corrupt reading costs nothing; when
    the next reading continues plausibly from the rejected one, the counters were re-based
    (reset, cleared by another host) and are followed from there."""

    geometry: DeltaOmniGeometry = DEFAULT_GEOMETRY
    limit: JumpLimit = field(default_factory=JumpLimit.for_robot)
    pose: Pose2D = field(default_factory=Pose2D)
    rejected: int = 0
    _ref: Counters | None = None
    _ref_s: float | None = None
    _rejected_reading: tuple[Counters, float | None] | None = None
    _dl_dr: tuple[int, int] | None = None
    _dl2: int | None = None

    def on_odometry(self, dl_mm: int, dr_mm: int, stamp_s: float | None = None) -> None:
        self._dl_dr = (dl_mm, dr_mm)
        self._maybe_update(stamp_s)

    def on_odometry2(self, dl2_mm: int, stamp_s: float | None = None) -> None:
        self._dl2 = dl2_mm
        self._maybe_update(stamp_s)

    def reset(self) -> None:
        self.pose = Pose2D()
        self._ref = None
        self._ref_s = None
        self._rejected_reading = None
        self._dl_dr = None
        self._dl2 = None

    def _maybe_update(self, stamp_s: float | None) -> None:
        if self._dl_dr is None or self._dl2 is None:
            return
        now = (self._dl_dr[0], self._dl_dr[1], self._dl2)
        self._dl_dr = None
        self._dl2 = None
        if self._ref is None:
            self._ref, self._ref_s = now, stamp_s
            return
        deltas = _travel_m(now, self._ref)
        if not self.limit.allows(deltas, _interval_s(self._ref_s, stamp_s)):
            previous = self._rejected_reading
            self._rejected_reading = (now, stamp_s)
            if previous is None:
                self.rejected += 1
                return
            deltas = _travel_m(now, previous[0])
            if not self.limit.allows(deltas, _interval_s(previous[1], stamp_s)):
                self.rejected += 1
                return
            # Two consistent readings after the jump: the counters carry on from the new base.
        self._ref, self._ref_s = now, stamp_s
        self._rejected_reading = None
        self.pose = integrate(
            self.pose, odometry_increment(deltas[0], deltas[1], deltas[2], self.geometry)
        )


def _travel_m(now: Counters, ref: Counters) -> list[float]:
    return [_wrap_i32(n - r) / 1000.0 for n, r in zip(now, ref, strict=True)]


def _interval_s(since_s: float | None, stamp_s: float | None) -> float:
    """Seconds between two readings; 0 when a stamp is missing (JumpLimit's minimum applies)."""
    if since_s is None or stamp_s is None:
        return 0.0
    return stamp_s - since_s


def _wrap_i32(value: int) -> int:
    return (value + 2**31) % 2**32 - 2**31
