"""Delta-omni kinematics and wheel odometry (metres, radians)."""

from __future__ import annotations

import math

import pytest

from gcvln.types import Twist
from testbench.hal import kinematics
from testbench.hal.kinematics import WheelOdometry


@pytest.mark.parametrize("twist", [Twist(0.3, 0, 0), Twist(0, -0.2, 0), Twist(0.1, 0.2, 0.7)])
def test_forward_inverts_inverse(twist: Twist) -> None:
    back = kinematics.forward(*kinematics.inverse(twist))
    assert (back.vx, back.vy, back.wz) == pytest.approx((twist.vx, twist.vy, twist.wz))


@pytest.mark.parametrize("twist", [Twist(0.3, 0, 0), Twist(0, 0.25, 0), Twist(0.0, 0.0, 0.9)])
def test_vendor_odometry_agrees_with_the_kinematics(twist: Twist) -> None:
    dt = 0.02
    s0, s1, s2 = (v * dt for v in kinematics.inverse(twist))
    inc = kinematics.odometry_increment(-s0, s2, -s1)
    assert inc.x == pytest.approx(twist.vx * dt, abs=1e-6)
    assert inc.y == pytest.approx(twist.vy * dt, abs=1e-6)
    assert inc.yaw == pytest.approx(twist.wz * dt, rel=2e-3)


def test_wheel_odometry_integrates_counters_in_mm_and_handles_wraparound() -> None:
    odo = WheelOdometry()
    start = 2**31 - 500  # near the i32 limit, so the counters wrap on the way
    s = [0.0, 0.0, 0.0]
    for step in range(101):
        if step:
            for i, v in enumerate(kinematics.inverse(Twist(0.5, 0.0, 0.0))):
                s[i] += v * 0.02 * 1000.0
        dl, dr, dl2 = (start + round(-s[0]), start + round(s[2]), start + round(-s[1]))
        wrap = lambda n: (n + 2**31) % 2**32 - 2**31  # noqa: E731
        odo.on_odometry(wrap(dl), wrap(dr))
        odo.on_odometry2(wrap(dl2))
    assert odo.pose.x == pytest.approx(1.0, abs=0.003)
    assert abs(odo.pose.y) < 0.003
    assert abs(odo.pose.yaw) < math.radians(0.5)
