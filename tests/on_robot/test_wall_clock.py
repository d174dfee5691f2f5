"""The loop on the wall clock (MonotonicClock, WallClockWaiter) with the emulated chassis in a
thread, as on the robot: the control period it keeps and the stop it ends with."""

from __future__ import annotations

import threading
import time

import numpy as np

from gcvln.types import Twist
from testbench.chassis.plant import IdealPlant
from testbench.hal.clock import MonotonicClock
from testbench.hal.hil import build_hil_base
from testbench.runner.on_robot import Devices, WallClockWaiter, drive, wait_until_ready
from tests.on_robot.harness import DriveForward, FakeCamera, FakePose, task


def test_wall_clock_loop_keeps_20_hz_and_stops_with_zero() -> None:
    clock = MonotonicClock()
    plant = IdealPlant()
    rig = build_hil_base("can", plant.apply, plant.measured, clock)
    pose = FakePose(clock, plant)  # type: ignore[arg-type]
    camera = FakeCamera(clock)  # type: ignore[arg-type]
    running = True

    def chassis() -> None:
        last = clock.now_s()
        while running:
            now = clock.now_s()
            plant.step(now - last)
            pose.integrate(now - last)
            last = now
            rig.chassis.tick()
            time.sleep(0.002)

    thread = threading.Thread(target=chassis, daemon=True)
    thread.start()
    devices = Devices(rig.driver, camera, pose, clock)
    agent = DriveForward(target_x_m=0.3, speed_m_s=0.4)
    try:
        wait_until_ready(devices, 3.0)
        trace = drive(agent, devices, task(), waiter=WallClockWaiter(clock))
        time.sleep(0.05)  # the chassis thread takes the zero
        assert rig.chassis.commanded_twist == Twist()
    finally:
        running = False
        thread.join(timeout=1.0)
        devices.close()
        rig.chassis.close()
    assert trace.stop_reason == "stopped" and trace.final_command == Twist()
    periods = np.diff(agent.stamps_s)
    # Shared 2-core machine: generous bounds, the median is what the loop aims at.
    assert 0.045 <= float(np.median(periods)) <= 0.055
    assert float(np.percentile(periods, 95)) < 0.08
    assert trace.poses[-1].x - 1.0 >= 0.3
