"""The real on-robot code path (registry, CAN driver, Orbbec and T265 drivers, open_devices,
the wall-clock loop, signal handlers) against a fake robot: stand-in SDK modules and the
emulated chassis on a virtual CAN channel."""

from __future__ import annotations

import itertools
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from gcvln.types import Twist
from testbench.cli import main
from testbench.hal.constants import MODE_STANDBY
from tests.conftest import REPO_ROOT
from tests.on_robot import fake_robot

_channels = itertools.count()

HARDWARE = """\
robot: hexmove_trigger_a
base: {{backend: can, interface: virtual, channel: {channel}}}
camera: {{backend: orbbec, width: 64, height: 40, fps: 30}}
pose: {{backend: realsense}}
control: {{rate_hz: 20, startup_timeout_s: 3}}
"""

SCENARIO = """\
format: testbench/v1
name: fake_lab
robot:
  model: hexmove_trigger_a
  start: {{at: [0, 0], yaw: 0}}
instruction: Go forward and stop.
goal: {{at: [{goal}, 0], radius: 0.3}}
reference_path: [[0, 0], [{goal}, 0]]
agent: {{kind: reference}}
"""


def _files(tmp_path: Path, goal_m: float) -> tuple[Path, Path, str]:
    channel = f"fake-robot-{os.getpid()}-{next(_channels)}"
    hw = tmp_path / "hw.yaml"
    hw.write_text(HARDWARE.format(channel=channel))
    scenario = tmp_path / "s.yaml"
    scenario.write_text(SCENARIO.format(goal=goal_m))
    return hw, scenario, channel


@pytest.mark.slow
def test_cli_on_fake_robot_drives_and_leaves_it_stopped(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    hw, scenario, channel = _files(tmp_path, 0.8)
    robot = fake_robot.start_robot(channel)
    for name, module in fake_robot.fake_sdks(robot).items():
        monkeypatch.setitem(sys.modules, name, module)
    try:
        code = main(["run", str(scenario), "--hardware", str(hw), "--yes", "--out", str(tmp_path)])
        time.sleep(0.05)
    finally:
        robot.stop()
    assert code == 0
    data = json.loads((tmp_path / "result.json").read_text())
    assert data["success"] is True and data["stop_reason"] == "stopped"
    # The T265 sits 0.15 m ahead of the base centre; the path is the base centre's.
    assert abs(robot.base_pose.x - data["final_xy"][0]) < 0.05
    assert abs(data["final_xy"][0] - 0.8) < 0.2 and data["ne"] < 0.3
    assert data["camera_frames"] == 0  # the reference agent does not use the camera
    assert robot.chassis.commanded_twist == Twist() and robot.chassis.mode == MODE_STANDBY


def _start(tmp_path: Path) -> tuple[subprocess.Popen[str], Path]:
    hw, scenario, channel = _files(tmp_path, 30.0)
    err = tmp_path / "stderr.txt"
    proc = subprocess.Popen(
        [
            sys.executable, "-m", "tests.on_robot.fake_robot", channel, "run", str(scenario),
            "--hardware", str(hw), "--yes", "--out", str(tmp_path / "out"),
        ],
        cwd=REPO_ROOT, stdout=subprocess.PIPE, stderr=err.open("w"), text=True,
        stdin=subprocess.DEVNULL,
    )  # fmt: skip
    deadline = time.monotonic() + 30.0
    while "devices up: driving" not in err.read_text():
        assert proc.poll() is None, err.read_text()
        assert time.monotonic() < deadline, "the run did not start"
        time.sleep(0.05)
    time.sleep(0.7)  # moving by now
    return proc, err


@pytest.mark.slow
@pytest.mark.parametrize(("signum", "code"), [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_signal_stops_the_real_loop(tmp_path: Path, signum: int, code: int) -> None:
    proc, err = _start(tmp_path)
    sent = time.monotonic()
    proc.send_signal(signum)
    stdout, _ = proc.communicate(timeout=30)
    assert proc.returncode == code, err.read_text()
    data = json.loads((tmp_path / "out" / "result.json").read_text())
    assert data["stop_reason"] == "interrupted"
    assert data["interrupted_by"] == signal.Signals(signum).name
    assert 0.1 < data["path_length"] < 5.0  # it was moving, and it stopped well short of 30 m
    assert "fake robot: chassis commanded 0.000 0.000 0.000" in stdout
    assert time.monotonic() - sent < 10.0
    assert "Traceback" not in err.read_text()
