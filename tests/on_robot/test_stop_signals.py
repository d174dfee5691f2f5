"""`testbench run SCENARIO --hardware CONFIG --yes` killed while it drives: the base on the pty
chassis (`testbench emulate-chassis --serial-pty --record`), stand-in camera and T265 SDKs. The
chassis' record must end with a zero speed command and a brake, for every stop signal."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.conftest import REPO_ROOT
from tests.hal.pty_chassis import (
    SPEED_SET,
    assert_stopped_with_zero_and_brake,
    default_stop_signals,
    received,
    run_chassis,
    wait_until_driving,
)
from tests.on_robot.fake_robot import SENSORS_ONLY

HARDWARE = """\
robot: hexmove_trigger_a
base: {{backend: serial, port: {port}}}
camera: {{backend: orbbec, width: 64, height: 40, fps: 30}}
pose: {{backend: realsense}}
control: {{rate_hz: 20, startup_timeout_s: 5}}
"""

# The stand-in T265 reports a robot that stands still, so the reference agent keeps driving.
SCENARIO = """\
format: testbench/v1
name: pty_lab
robot:
  model: hexmove_trigger_a
  start: {at: [0, 0], yaw: 0}
instruction: Go forward and stop.
goal: {at: [30, 0], radius: 0.3}
reference_path: [[0, 0], [30, 0]]
agent: {kind: reference}
"""


@pytest.fixture
def chassis(tmp_path: Path) -> Iterator[tuple[str, Path, int]]:
    yield from run_chassis(tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize(
    "signum", [signal.SIGTERM, signal.SIGINT, signal.SIGHUP], ids=lambda s: signal.Signals(s).name
)
def test_a_stop_signal_during_an_on_robot_run_ends_with_zero_and_brake(
    tmp_path: Path, chassis: tuple[str, Path, int], signum: int
) -> None:
    port, record, _ = chassis
    hw = tmp_path / "hw.yaml"
    hw.write_text(HARDWARE.format(port=port))
    scenario = tmp_path / "s.yaml"
    scenario.write_text(SCENARIO)
    out = tmp_path / "out"
    err_file = tmp_path / "stderr.txt"
    with err_file.open("w") as err_sink:
        proc = subprocess.Popen(
            [
                sys.executable, "-m", "tests.on_robot.fake_robot", SENSORS_ONLY, "run",
                str(scenario), "--hardware", str(hw), "--yes", "--out", str(out),
            ],
            cwd=REPO_ROOT, stdout=subprocess.PIPE, stderr=err_sink, stdin=subprocess.DEVNULL,
            text=True, preexec_fn=default_stop_signals,
        )  # fmt: skip
        try:
            wait_until_driving(record, 30.0, lambda: proc.poll() is None)
            proc.send_signal(signum)
            proc.communicate(timeout=20)
        finally:
            proc.kill()
    err = err_file.read_text()
    name = signal.Signals(signum).name
    assert proc.returncode == 128 + signum, err
    assert "Traceback" not in err
    data = json.loads((out / "result.json").read_text())
    assert data["stop_reason"] == "interrupted" and data["interrupted_by"] == name
    frames = received(record)
    fastest_mm_s = max(
        int.from_bytes(f.payload[:2], "little", signed=True) for f in frames if f.func == SPEED_SET
    )
    assert fastest_mm_s > 100  # it was driving when the signal came
    assert_stopped_with_zero_and_brake(frames)
