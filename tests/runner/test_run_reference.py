"""End to end with the reference agent: every library scenario, determinism, the CLI contract."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from testbench.runner.api import run
from testbench.runner.evaluation.result import TIMING_FIELDS

HALL = Path(__file__).resolve().parents[2] / "scenarios" / "hall.yaml"


def cli_run(*args: str) -> subprocess.CompletedProcess[str]:
    """`testbench run HALL ARGS...` in a subprocess, as a user runs it."""
    return subprocess.run(
        [sys.executable, "-m", "testbench", "run", str(HALL), *args],
        capture_output=True,
        text=True,
    )


def comparable(result: dict) -> dict:
    """A result.json row without what differs between runs of one seed (timing, folders)."""
    return {k: v for k, v in result.items() if k not in (*TIMING_FIELDS, "out_dir", "expect")}


@pytest.mark.slow
def test_result_json_has_every_contract_key(tmp_path: Path) -> None:
    result = run(HALL, agent__kind="reference", out_dir=tmp_path, record=False)
    assert result.success and result.spl >= 0.9 and result.collisions == 0
    written = json.loads((tmp_path / "result.json").read_text())
    for key in (
        "scenario",
        "seed",
        "success",
        "ne",
        "osr",
        "spl",
        "ndtw",
        "sdtw",
        "path_length",
        "collisions",
        "stop_reason",
        "sim_time_s",
        "wall_time_s",
        "planning_ms_median",
        "planning_ms_p95",
    ):
        assert key in written


@pytest.mark.slow
def test_same_seed_same_result(tmp_path: Path) -> None:
    a = run(HALL, agent__kind="reference", out_dir=tmp_path / "a", record=False)
    b = run(HALL, agent__kind="reference", out_dir=tmp_path / "b", record=False)
    assert comparable(a.to_json_dict()) == comparable(b.to_json_dict())


def test_cli_rejects_hardware_with_base(tmp_path: Path) -> None:
    out = cli_run(
        "--base",
        "can",
        "--hardware",
        "robots/hexmove_urdf/hardware.yaml",
    )
    assert out.returncode == 2
    assert "--hardware" in out.stderr and "Traceback" not in out.stderr


@pytest.mark.slow
def test_cli_exit_1_when_expectation_fails(tmp_path: Path) -> None:
    # A goal radius of 0.01 m cannot be met by stopping 0.15 m from the path's end.
    out = cli_run(
        "--set",
        "agent.kind=reference",
        "--set",
        "goal.radius=0.01",
        "--no-record",
        "--out",
        str(tmp_path),
    )
    assert out.returncode == 1, out.stderr
    assert json.loads((tmp_path / "result.json").read_text())["success"] is False


@pytest.mark.slow
def test_python_api_gives_what_the_cli_writes(tmp_path: Path) -> None:
    import testbench

    api = testbench.run(HALL, agent__kind="reference", out_dir=tmp_path / "api", record=False)
    out = cli_run(
        "--set",
        "agent.kind=reference",
        "--no-record",
        "--out",
        str(tmp_path / "cli"),
    )
    assert out.returncode == 0, out.stderr
    cli = json.loads((tmp_path / "cli" / "result.json").read_text())
    mine = comparable(api.to_json_dict())
    assert mine == comparable(cli)
    summary = testbench.suite(
        [HALL], out_dir=tmp_path / "suite", overrides=["agent.kind=reference"], record=False
    )
    assert comparable(summary.runs[0]) == mine
