"""`testbench run SCENARIO --hardware CONFIG` end to end: confirmation, agent kinds, result.json,
exit statuses (0, 2, 3, 143), with the emulated robot injected in place of the real devices;
the missing-SDK and --base cases through the real CLI in a subprocess."""

from __future__ import annotations

import argparse
import importlib.util
import io
import json
import os
import signal
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from gcvln.config import AgentConfig
from gcvln.types import Twist
from testbench.chassis.faults import ChassisFaults
from testbench.cli.on_robot import run_on_robot
from testbench.errors import BadInputError
from testbench.hal.constants import MODE_STANDBY
from testbench.robot_model import find_robot
from testbench.runner.on_robot import build_on_robot_agent
from testbench.scenario import parse_scenario
from tests.conftest import REPO_ROOT
from tests.on_robot.harness import EmulatedRobot, emulated_robot

HARDWARE = REPO_ROOT / "robots" / "hexmove_urdf" / "hardware.yaml"

SCENARIO = """\
format: testbench/v1
name: lab_walk
robot:
  model: hexmove_trigger_a
  start: {at: [1, 1], yaw: 90}
instruction: Go forward two metres and stop.
goal: {at: [1, 3], radius: 0.5}
reference_path: [[1, 1], [1, 3]]
agent: {kind: reference}
expect: {success: true}
"""


class Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


class Opener:
    """Stands in for open_devices: hands out the emulated robot (already brought up)."""

    def __init__(self, faults: ChassisFaults | None = None) -> None:
        self.faults = faults
        self.robot: EmulatedRobot | None = None

    def __call__(self, config: Any, robot: Any, clock: Any, stop: Any) -> Any:
        assert clock is self.clock
        assert self.robot is not None
        return self.robot.devices

    def prepare(self) -> EmulatedRobot:
        self.robot = emulated_robot(self.faults)
        self.clock = self.robot.clock
        return self.robot


def _args(tmp_path: Path, text: str = SCENARIO, **kw: Any) -> argparse.Namespace:
    path = tmp_path / "scenario.yaml"
    path.write_text(text)
    values = dict(
        scenario=str(path),
        hardware=str(HARDWARE),
        yes=True,
        out=str(tmp_path / "out"),
        overrides=[],
        seed=None,
    )
    values.update(kw)
    return argparse.Namespace(**values)


def _run(tmp_path: Path, opener: Opener, stdin: io.StringIO | None = None, **kw: Any) -> int:
    robot = opener.prepare()
    try:
        return run_on_robot(
            _args(tmp_path, **kw),
            stdin=stdin or io.StringIO(""),
            stdout=io.StringIO(),
            stderr=io.StringIO(),
            opener=opener,
            clock=robot.clock,
            waiter=robot.waiter,
        )
    finally:
        robot.rig.chassis.tick()
        robot.rig.chassis.close()


def test_reference_run_writes_result_json_and_exits_0(tmp_path: Path) -> None:
    opener = Opener()
    code = _run(tmp_path, opener)
    assert code == 0
    data = json.loads((tmp_path / "out" / "result.json").read_text())
    for key in (
        "scenario", "seed", "success", "ne", "osr", "spl", "ndtw", "sdtw", "path_length",
        "collisions", "stop_reason", "sim_time_s", "wall_time_s", "planning_ms_median",
        "planning_ms_p95",
    ):  # fmt: skip
        assert key in data
    assert data["mode"] == "hardware" and data["ne_kind"] == "euclidean"
    assert data["success"] is True and data["stop_reason"] == "stopped"
    # Facing +y from (1, 1): the odom x axis is the start frame's y axis.
    assert abs(data["final_xy"][0] - 1.0) < 0.05 and abs(data["final_xy"][1] - 3.0) < 0.2
    assert data["ne"] < 0.2 and 1.8 < data["path_length"] < 2.2
    assert data["base"] == "can" and data["control_steps"] > 40
    trace = json.loads((tmp_path / "out" / "trace.json").read_text())
    assert trace["poses"][0] == {"t_s": 0.0, "x": 1.0, "y": 1.0, "yaw": round(1.5707963, 5)}
    assert opener.robot is not None and opener.robot.rig.driver.commanded == Twist()
    assert not opener.robot.rig.driver.is_open and opener.robot.pose.closed


def test_chassis_silence_exits_3_with_stop_reason_fault(tmp_path: Path) -> None:
    opener = Opener(ChassisFaults(silent_after_s=0.5))
    assert _run(tmp_path, opener) == 3
    data = json.loads((tmp_path / "out" / "result.json").read_text())
    assert data["stop_reason"] == "fault" and "stopped answering" in data["fault"]
    assert opener.robot is not None and opener.robot.rig.driver.commanded == Twist()
    assert opener.robot.camera.closed and opener.robot.pose.closed


def test_odometry_jump_burst_exits_3_with_stop_reason_fault(tmp_path: Path) -> None:
    opener = Opener(ChassisFaults(odometry_jump_after_s=0.5))
    assert _run(tmp_path, opener) == 3
    data = json.loads((tmp_path / "out" / "result.json").read_text())
    assert data["stop_reason"] == "fault" and "odometry_jumps: 5 impossible" in data["fault"]
    assert opener.robot is not None and opener.robot.rig.driver.commanded == Twist()
    assert opener.robot.rig.chassis.brake and opener.robot.rig.chassis.mode == MODE_STANDBY


def test_sigterm_exits_143_after_zero_and_close(tmp_path: Path) -> None:
    opener = Opener()
    robot = opener.prepare()
    t_kill = robot.clock.now_s() + 0.5
    sent: list[float] = []

    def hook(now_s: float) -> None:
        if now_s >= t_kill and not sent:
            sent.append(now_s)
            os.kill(os.getpid(), signal.SIGTERM)

    robot.waiter.hook = hook
    code = run_on_robot(
        _args(tmp_path),
        stdin=io.StringIO(""),
        stdout=io.StringIO(),
        stderr=io.StringIO(),
        opener=opener,
        clock=robot.clock,
        waiter=robot.waiter,
    )
    robot.rig.chassis.tick()
    assert code == 143
    data = json.loads((tmp_path / "out" / "result.json").read_text())
    assert data["stop_reason"] == "interrupted" and data["interrupted_by"] == "SIGTERM"
    assert robot.rig.driver.commanded == Twist() and not robot.rig.driver.is_open
    assert robot.rig.chassis.commanded_twist == Twist()
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL


@pytest.mark.parametrize(
    ("stdin", "message"),
    [
        (io.StringIO("y\n"), "no terminal to confirm on: pass --yes"),  # not a tty
        (Tty("n\n"), "not confirmed: nothing was started"),
        (Tty(""), "not confirmed: nothing was started"),  # EOF
    ],
)
def test_refused_confirmation_opens_nothing(
    tmp_path: Path, stdin: io.StringIO, message: str
) -> None:
    calls: list[Any] = []

    def opener(*a: Any) -> Any:
        calls.append(a)
        raise AssertionError("must not open devices")

    with pytest.raises(BadInputError, match=message):
        run_on_robot(
            _args(tmp_path, yes=False), stdin=stdin, stdout=io.StringIO(),
            stderr=io.StringIO(), opener=opener,
        )  # fmt: skip
    assert calls == [] and not (tmp_path / "out").exists()


def test_confirmed_yes_runs_and_plan_names_the_devices(tmp_path: Path) -> None:
    opener = Opener()
    robot = opener.prepare()
    out = io.StringIO()
    code = run_on_robot(
        _args(tmp_path, yes=False), stdin=Tty("y\n"), stdout=out, stderr=io.StringIO(),
        opener=opener, clock=robot.clock, waiter=robot.waiter,
    )  # fmt: skip
    assert code == 0
    plan = out.getvalue()
    assert "base:        can on CAN socketcan:can0 at 500000 bit/s" in plan
    assert "camera:      orbbec 640x400 at 30 fps" in plan
    assert "pose:        realsense T265" in plan
    assert "instruction: Go forward two metres and stop." in plan
    assert "limits:      300 s, 100 m" in plan


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ("agent: {kind: landmark}", "lab_walk: on the robot: "),
        ("agent: {kind: gcvln}", "lab_walk: on the robot: "),
        ("agent: {kind: reference}\nreference_path: null", "needs the scenario's reference_path"),
    ],
)
def test_agent_kinds_not_available_on_the_robot_are_refused(change: str, message: str) -> None:
    text = SCENARIO.replace("agent: {kind: reference}", change)
    if "reference_path: null" in change:
        text = text.replace("reference_path: [[1, 1], [1, 3]]\n", "")
    scenario = parse_scenario(text)
    with pytest.raises(BadInputError, match=message):
        build_on_robot_agent(scenario, find_robot("hexmove_trigger_a"), AgentConfig())


def _never_opened(*args: Any) -> Any:
    raise AssertionError("must not open devices")


def test_robot_mismatch_is_bad_input(tmp_path: Path) -> None:
    hw = tmp_path / "hw.yaml"
    hw.write_text(HARDWARE.read_text().replace("robot: hexmove_trigger_a", "robot: other_bot"))
    with pytest.raises(BadInputError, match="robot 'other_bot' but the scenario is for"):
        run_on_robot(_args(tmp_path, hardware=str(hw)), opener=_never_opened)


def _cli(*argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "testbench", *argv],
        capture_output=True, text=True, cwd=REPO_ROOT, timeout=60, stdin=subprocess.DEVNULL,
    )  # fmt: skip


@pytest.mark.skipif(
    importlib.util.find_spec("pyorbbecsdk") is not None
    and importlib.util.find_spec("pyrealsense2") is not None,
    reason="both SDKs are installed here",
)
def test_cli_missing_sdks_is_one_line_exit_2(tmp_path: Path) -> None:
    scenario = tmp_path / "s.yaml"
    scenario.write_text(SCENARIO)
    out = _cli("run", str(scenario), "--hardware", str(HARDWARE), "--yes", "--out", str(tmp_path))
    assert out.returncode == 2
    lines = [ln for ln in out.stderr.splitlines() if ln.startswith("testbench run:")]
    assert len(lines) == 1 and "Traceback" not in out.stderr
    if importlib.util.find_spec("pyorbbecsdk") is None:
        assert "pip install 'gcvln-testbench[orbbec]'" in lines[0]
    if importlib.util.find_spec("pyrealsense2") is None:
        assert "pyrealsense2" in lines[0] and "[realsense]" in lines[0]
    assert not (tmp_path / "result.json").exists()


def test_cli_hardware_with_base_is_exit_2(tmp_path: Path) -> None:
    scenario = tmp_path / "s.yaml"
    scenario.write_text(SCENARIO)
    out = _cli("run", str(scenario), "--hardware", str(HARDWARE), "--base", "can", "--yes")
    assert out.returncode == 2
    assert "--hardware and --base exclude each other" in out.stderr
