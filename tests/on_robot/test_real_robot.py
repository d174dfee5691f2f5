"""On the real robot only (TESTBENCH_HARDWARE=1; config from TESTBENCH_HARDWARE_CONFIG or the
example hardware.yaml): every device answers and nothing moves. Never drives."""

from __future__ import annotations

import os
import time

import pytest

from gcvln.types import Twist
from testbench.hal.clock import MonotonicClock
from testbench.robot_model import find_robot
from testbench.runner.on_robot import open_devices
from testbench.runner.on_robot.hardware_config import load_hardware_config
from tests.conftest import REPO_ROOT

EXAMPLE = REPO_ROOT / "robots" / "hexmove_urdf" / "hardware.yaml"


@pytest.mark.hardware
def test_real_devices_answer_and_the_robot_stands_still() -> None:
    config = load_hardware_config(os.environ.get("TESTBENCH_HARDWARE_CONFIG", str(EXAMPLE)))
    devices = open_devices(config, find_robot(config.robot), MonotonicClock())
    frames, poses = [], []
    try:
        end = time.monotonic() + 2.0
        while time.monotonic() < end:
            devices.base.tick()
            devices.base.send(Twist())
            if (frame := devices.camera.read()) is not None:
                frames.append(frame)
            if (pose := devices.pose.read()) is not None:
                poses.append(pose)
            time.sleep(0.005)
        assert devices.base.ready and devices.base.fault is None
    finally:
        devices.close()
    assert len(frames) >= 2 * config.camera.fps // 2  # at least half the nominal rate
    assert frames[-1].rgb.shape == (config.camera.height, config.camera.width, 3)
    assert len(poses) >= 100  # the T265 gives 200 Hz
    assert poses[-1].pose.distance_to(poses[0].pose) < 0.05  # standing still
