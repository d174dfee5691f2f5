"""Impossible wheel-odometry jumps: not integrated, counted, and a burst stops the base."""

from __future__ import annotations

import math

import can
import pytest

from gcvln.types import Twist
from testbench.chassis.faults import ChassisFaults
from testbench.chassis.plant import IdealPlant
from testbench.errors import DriverError
from testbench.hal import hexstd, kinematics
from testbench.hal.clock import ManualClock
from testbench.hal.constants import MODE_STANDBY, TRIGGER_A_SPEC
from testbench.hal.hil import build_hil_base
from testbench.hal.kinematics import WheelOdometry
from testbench.hal.odometry_jumps import JumpBurst, JumpLimit
from tests.hal.harness import drive_hil

PERIOD_S = 0.02  # the chassis' feedback period


def _wrap(n: int) -> int:
    return (n + 2**31) % 2**32 - 2**31


class Wheels:
    """Cumulative counters (mm) of a base driving `twist`, read every PERIOD_S."""

    def __init__(self, start_mm: int = 0) -> None:
        self.s_mm = [0.0, 0.0, 0.0]
        self.start_mm = start_mm
        self.t_s = 0.0

    def advance(self, twist: Twist) -> None:
        self.t_s += PERIOD_S
        for i, v in enumerate(kinematics.inverse(twist)):
            self.s_mm[i] += v * PERIOD_S * 1000.0

    def reading(self, shift_mm: int = 0) -> tuple[int, int, int]:
        s0, s1, s2 = self.s_mm
        return tuple(  # type: ignore[return-value]
            _wrap(self.start_mm + shift_mm + round(v)) for v in (-s0, s2, -s1)
        )

    def feed(self, odo: WheelOdometry, shift_mm: int = 0) -> None:
        dl, dr, dl2 = self.reading(shift_mm)
        odo.on_odometry(dl, dr, self.t_s)
        odo.on_odometry2(dl2, self.t_s)


def test_the_limit_comes_from_the_robots_top_speeds() -> None:
    limit = JumpLimit.for_robot(TRIGGER_A_SPEC)
    assert limit.max_rim_speed_m_s == pytest.approx(0.8 + 0.327 * 1.5)
    assert limit.max_travel_m(0.02) == pytest.approx(2 * 1.2905 * 0.1 + 0.005)  # at least 0.1 s
    assert limit.max_travel_m(1.0) == pytest.approx(2 * 1.2905 + 0.005)
    assert limit.allows([0.25, -0.25, 0.0], 0.02) and not limit.allows([0.0, 0.27, 0.0], 0.02)


def test_a_jump_of_2_31_mm_is_not_integrated_and_is_counted() -> None:
    odo, wheels = WheelOdometry(), Wheels()
    forward = Twist(0.5, 0.0, 0.0)
    wheels.feed(odo)
    for step in range(100):  # 2 s at 0.5 m/s, one reading jumping by 2**31 mm halfway
        wheels.advance(forward)
        wheels.feed(odo, shift_mm=2**31 if step == 50 else 0)
    assert odo.rejected == 1
    assert odo.pose.x == pytest.approx(1.0, abs=0.005)  # the reading after it covers the gap
    assert abs(odo.pose.y) < 0.005 and abs(odo.pose.yaw) < math.radians(0.5)


def test_wrap_around_of_the_counters_is_ordinary_travel() -> None:
    odo, wheels = WheelOdometry(), Wheels(start_mm=2**31 - 300)  # wraps after 300 mm
    wheels.feed(odo)
    for _ in range(50):
        wheels.advance(Twist(0.0, 0.6, 0.0))
        wheels.feed(odo)
    assert odo.rejected == 0
    assert odo.pose.y == pytest.approx(0.6, abs=0.005)


def test_counters_that_restart_elsewhere_are_followed_after_one_rejection() -> None:
    odo, wheels = WheelOdometry(), Wheels()
    wheels.feed(odo)
    for step in range(100):
        wheels.advance(Twist(0.5, 0.0, 0.0))
        # From step 50 on the counters read 5 km less (reset, cleared by another host).
        wheels.feed(odo, shift_mm=-5_000_000 if step >= 50 else 0)
    assert odo.rejected == 1
    assert odo.pose.x == pytest.approx(1.0 - 0.5 * PERIOD_S, abs=0.005)  # one reading lost


def test_readings_bunched_in_one_receive_are_not_rejected() -> None:
    odo, wheels = WheelOdometry(), Wheels()
    wheels.feed(odo)
    for step in range(60):  # top speed; every third batch delivers three readings at once
        wheels.advance(Twist(0.8, 0.0, 1.5))
        dl, dr, dl2 = wheels.reading()
        stamp_s = (step // 3) * 3 * PERIOD_S
        odo.on_odometry(dl, dr, stamp_s)
        odo.on_odometry2(dl2, stamp_s)
    assert odo.rejected == 0


def test_a_burst_is_count_rejections_within_the_window() -> None:
    burst = JumpBurst(count=5, window_s=1.0)
    assert not any(burst.note(t) for t in (0.0, 0.3, 0.6, 0.9))
    assert burst.recent(1.5) and not burst.recent(2.0)
    assert not burst.note(2.0)  # the first four are more than 1 s old
    assert [burst.note(t) for t in (2.1, 2.2, 2.3, 2.4)] == [False, False, False, True]


def _inject_odometry_pair(channel: str, counters_mm: int, device_id: int) -> None:
    """One 0xB3 + 0xB4 pair with the chassis' ID and every counter at counters_mm."""
    bus = can.Bus(interface="virtual", channel=channel)
    try:
        for message in (hexstd.Odometry(counters_mm, counters_mm), hexstd.Odometry2(counters_mm)):
            arbitration_id, payload = hexstd.encode(message, device_id)
            bus.send(can.Message(arbitration_id=arbitration_id, data=payload, is_extended_id=True))
    finally:
        bus.shutdown()


def test_the_driver_counts_one_jump_and_keeps_driving() -> None:
    clock, plant = ManualClock(), IdealPlant()
    rig = build_hil_base("can", plant.apply, plant.measured, clock, channel="odometry-jump-one")
    try:
        drive_hil(rig, clock, plant, Twist(0.4, 0.0, 0.0), 240)  # 1 s
        assert rig.driver.device_id is not None
        _inject_odometry_pair("odometry-jump-one", -(2**31), rig.driver.device_id)
        drive_hil(rig, clock, plant, Twist(0.4, 0.0, 0.0), 6)
        assert rig.driver.odometry_jumps == 1
        assert "odometry_jump" in rig.driver.state().errors
        drive_hil(rig, clock, plant, Twist(0.4, 0.0, 0.0), 240 * 2)  # 2 s more
        assert rig.driver.odometry_jumps == 1 and rig.driver.fault is None
        assert "odometry_jump" not in rig.driver.state().errors  # older than the window
        expected_x = rig.chassis.wheel_distances_m[2] / (3**0.5 / 2)
        assert rig.driver.odom.x == pytest.approx(expected_x, abs=0.01)
        assert 0.9 < rig.driver.odom.x < 1.3
    finally:
        rig.close()


def test_a_burst_of_jumps_is_a_fault_after_zero_and_brake() -> None:
    clock, plant = ManualClock(), IdealPlant()
    faults = ChassisFaults(odometry_jump_after_s=1.0)  # every other reading from 1 s on
    rig = build_hil_base("can", plant.apply, plant.measured, clock, faults=faults)
    try:
        with pytest.raises(DriverError, match=r"reports a fault: odometry_jumps: 5 impossible"):
            drive_hil(rig, clock, plant, Twist(0.4, 0.0, 0.0), 240 * 3)
        assert 1.15 < clock.now_s() < 1.3  # five jumps, one every 40 ms
        assert rig.driver.commanded == Twist()
        assert rig.driver.odom.x < 0.5  # nothing of the jumps was integrated
        rig.chassis.tick()
        assert rig.chassis.brake and rig.chassis.commanded_twist == Twist()
    finally:
        rig.close()
    assert rig.chassis.mode == MODE_STANDBY
