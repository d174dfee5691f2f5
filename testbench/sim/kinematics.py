"""Delta-omni (three omni wheels) kinematics of docs/hardware.md, as pure functions.

Body frame REP-103 (x forward, y left); wheel rim speeds in m/s, positive along the
counter-clockwise tangent of the wheel's position; wheel distance L in metres.
"""

from __future__ import annotations

import math

SQRT3 = math.sqrt(3.0)


def wheel_speeds(
    vx: float, vy: float, wz: float, wheel_distance_m: float
) -> tuple[float, float, float]:
    """Rim speeds (v0, v1, v2) of the wheels at 60, 180 and -60 degrees for a body twist."""
    L = wheel_distance_m
    return (
        -(SQRT3 / 2.0) * vx + vy / 2.0 + L * wz,
        -vy + L * wz,
        (SQRT3 / 2.0) * vx + vy / 2.0 + L * wz,
    )


def body_twist(
    v0: float, v1: float, v2: float, wheel_distance_m: float
) -> tuple[float, float, float]:
    """Body twist (vx, vy, wz) from the three rim speeds (the inverse of wheel_speeds)."""
    return (
        (v2 - v0) / SQRT3,
        (v0 - 2.0 * v1 + v2) / 3.0,
        (v0 + v1 + v2) / (3.0 * wheel_distance_m),
    )
