"""The `sim` HAL backend: commands reach the simulated drive, state comes from it."""

from __future__ import annotations

import pytest

from gcvln.types import Pose2D, Twist
from testbench.hal.registry import open_base
from testbench.hal.sim_base import SimBaseDriver

from .helpers import room_layout, sim


def test_open_base_sim_drives_and_reports() -> None:
    with sim(room_layout(20.0, 8.0), Pose2D(2, 4, 0)) as s:
        driver = open_base("sim", simulation=s)
        assert isinstance(driver, SimBaseDriver)
        with driver:
            for i in range(480):
                if i % 12 == 0:  # 20 Hz control
                    driver.send(Twist(5.0, 0.0, 0.0))  # clamped by the HAL to 0.8 m/s
                driver.tick()
                s.step()
            state = driver.state()
            assert state.twist.vx == pytest.approx(0.8, abs=0.01)
            assert state.mode == 2 and state.online and state.errors == ()
            assert state.stamp_s == pytest.approx(2.0)
            # Wheel odometry from the start pose: 0.32 m lost to the 0.8 s ramp.
            assert state.odom.x == pytest.approx(2.0 * 0.8 - 0.32, abs=0.01)
            assert state.odom.x == pytest.approx(s.true_pose().x - 2.0, abs=1e-6)
        # Leaving the with-block commands zero (acting from the next physics step).
        s.step()
        assert s.base.command == Twist()


def test_command_watchdog_stops_a_silent_controller() -> None:
    with sim(room_layout(20.0, 8.0), Pose2D(2, 4, 0)) as s, SimBaseDriver(s) as driver:
        driver.send(Twist(0.5, 0.0, 0.0))
        for _ in range(240):  # 1 s without a new command: the HAL's 0.5 s watchdog fires
            driver.tick()
            s.step()
        assert s.base.command == Twist()
        assert driver.state().twist.vx < 0.5
