"""The suite: summary keys, JUnit cases and failures, exit status, bad input."""

from __future__ import annotations

import functools
import json
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from testbench.cli import main
from testbench.cli.commands.suite import _row_text
from testbench.errors import BadInputError, ScenarioError
from testbench.runner.suite.engines import make_engine
from testbench.runner.suite.run import (
    expand_paths,
    plan_jobs,
    run_suite,
    summarise,
    verdict,
    write_junit,
)
from tests.runner.dying_job import dying_job

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def test_summary_means_and_junit_failure(tmp_path: Path) -> None:
    runs = [
        {
            "scenario": "a",
            "seed": 0,
            "success": True,
            "spl": 0.8,
            "ne": 0.5,
            "osr": True,
            "ndtw": 0.9,
            "sdtw": 0.9,
            "expect_met": True,
            "expect_failures": [],
        },
        {
            "scenario": "b",
            "seed": 0,
            "success": False,
            "spl": 0.0,
            "ne": None,
            "osr": True,
            "ndtw": 0.4,
            "sdtw": 0.0,
            "expect_met": False,
            "expect_failures": ["expected success=true, got false"],
        },
    ]
    summary = summarise(runs)
    assert summary.sr == 0.5 and summary.osr == 1.0
    assert summary.spl == pytest.approx(0.4) and summary.ne == pytest.approx(0.5)
    assert not summary.all_expectations_met
    path = tmp_path / "junit.xml"
    write_junit(summary, path)
    root = ET.parse(path).getroot()
    cases = root.findall("testcase")
    assert len(cases) == 2 and root.get("failures") == "1"
    failure = cases[1].find("failure")
    assert failure is not None and "expected success=true" in failure.get("message", "")
    assert cases[0].find("failure") is None


def _row(name: str, success: bool, expect: dict[str, object], met: bool) -> dict[str, object]:
    return {
        "scenario": name,
        "seed": 1,
        "success": success,
        "spl": 0.9 if success else 0.0,
        "ne": 0.3 if success else 2.0,
        "osr": success,
        "ndtw": 0.8,
        "sdtw": 0.8 if success else 0.0,
        "expect": expect,
        "expect_met": met,
        "expect_failures": [] if met else ["expected success=true, got false"],
    }


def test_a_failed_run_without_expect_is_reported_never_a_silent_pass(tmp_path: Path) -> None:
    runs = [
        _row("reached", True, {"success": True}, True),
        _row("missed", False, {"success": True}, False),
        _row("known_failure", False, {}, True),
        _row("fault_case", False, {"stop_reason": "fault"}, True),
    ]
    assert [verdict(r) for r in runs] == ["pass", "FAIL", "reported (no expect)", "pass"]
    assert _row_text(runs[2]) == (
        "known_failure seed 1: reported (no expect) (did not reach the goal)"
    )
    summary = summarise(runs)
    assert summary.sr == pytest.approx(0.25)
    sub = summary.expecting_success
    assert sub["runs"] == 2 and sub["sr"] == pytest.approx(0.5)
    assert sub["spl"] == pytest.approx(0.45)
    assert summary.headline() == (
        "SR 0.25, SPL 0.23 over all 4 runs; SR 0.50, SPL 0.45 over the 2 runs whose scenario"
        " expects success"
    )
    assert summary.to_json_dict()["expecting_success"]["sr"] == pytest.approx(0.5)
    path = tmp_path / "junit.xml"
    write_junit(summary, path)
    root = ET.parse(path).getroot()
    assert (root.get("failures"), root.get("skipped"), root.get("errors")) == ("1", "1", "0")
    cases = {c.get("name"): c for c in root.findall("testcase")}
    skipped = cases["known_failure[seed=1]"].find("skipped")
    assert skipped is not None and '"success": false' in skipped.get("message", "")
    assert cases["fault_case[seed=1]"].find("skipped") is None  # its own expectation held


def test_bad_files_stop_the_suite_before_anything_runs(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("format: testbench/v1\nname: bad\nnope: 1\n")
    with pytest.raises(ScenarioError, match=r"bad\.yaml:3"):
        plan_jobs([bad], tmp_path, 1, (), False)
    with pytest.raises(BadInputError):
        expand_paths([tmp_path / "missing"])
    jobs = plan_jobs(expand_paths([SCENARIOS]), tmp_path, 2, (), False)
    assert len(jobs) == 2 * len(list(SCENARIOS.glob("*.yaml")))
    assert len({j.out_dir for j in jobs}) == len(jobs)


def test_engine_ray_without_ray_names_the_extra(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)  # `import ray` fails as if not installed
    argv = ["suite", str(SCENARIOS / "hall.yaml"), "--engine", "ray", "--out", str(tmp_path)]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["testbench suite: --engine ray needs Ray: pip install 'gcvln-testbench[ray]'"]
    assert not (tmp_path / "summary.json").exists()


def test_an_unreachable_ray_address_is_exit_2_without_waiting(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("ray")
    import socket

    with socket.socket() as sock:  # a port nothing listens on
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    argv = ["suite", str(SCENARIOS / "hall.yaml"), "--engine", "ray", "--out", str(tmp_path / "o")]
    assert main([*argv, "--address", f"127.0.0.1:{port}"]) == 2
    assert f"cannot reach the Ray cluster at 127.0.0.1:{port}" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--address", "auto"], "--address needs --engine ray"),
        (["--shared-out"], "--shared-out needs --engine ray"),
        (["--engine", "local", "--workers", "0"], "--workers must be at least 1"),
    ],
)
def test_ray_options_without_ray_engine_are_bad_input(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], message: str
) -> None:
    argv = ["suite", str(SCENARIOS / "hall.yaml"), "--out", str(tmp_path / "o"), *extra]
    assert main(argv) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
def test_suite_cli_two_workers(tmp_path: Path) -> None:
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "testbench",
            "suite",
            str(SCENARIOS / "hall.yaml"),
            str(SCENARIOS / "corridor.yaml"),
            "--workers",
            "2",
            "--out",
            str(tmp_path),
            "--junit",
            str(tmp_path / "j.xml"),
            "--set",
            "agent.kind=reference",
            "--no-record",
        ],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr
    summary = json.loads((tmp_path / "summary.json").read_text())
    for key in ("scenarios", "sr", "spl", "ne", "osr", "ndtw", "sdtw", "runs"):
        assert key in summary
    assert summary["scenarios"] == 2 and summary["sr"] == 1.0
    assert len(ET.parse(tmp_path / "j.xml").getroot().findall("testcase")) == 2
    assert (tmp_path / "summary.md").read_text().count("| met |") == 2


def _suite_with_deaths(tmp_path: Path, names: list[str]) -> dict[str, dict[str, object]]:
    files = [SCENARIOS / f"{name}.yaml" for name in names]
    engine = make_engine("local", 2, job_fn=functools.partial(dying_job, tmp_path))
    summary = run_suite(files, tmp_path / "out", overrides=["limits.time_s=3"], engine=engine)
    return {str(r["scenario"]): r for r in summary.runs}


@pytest.mark.slow
@pytest.mark.timeout(300)
def test_local_worker_deaths_are_retried_once_each_in_its_own_process(tmp_path: Path) -> None:
    # a worker that dies once: its run is run again and gives its result; the other completes
    rows = _suite_with_deaths(tmp_path / "once", ["hall", "office"])
    assert rows["hall"]["retried"] and not rows["hall"].get("error") and "ne" in rows["hall"]
    assert not rows["office"].get("error") and "ne" in rows["office"]
    # a worker that dies every time: an error row after one retry; the others complete
    rows = _suite_with_deaths(tmp_path / "always", ["corridor", "office"])
    assert rows["corridor"]["error"] and rows["corridor"]["retried"]
    assert "after a retry" in str(rows["corridor"]["expect_failures"])
    assert not rows["office"].get("error") and "ne" in rows["office"]
    stored = json.loads((tmp_path / "always" / "out" / "summary.json").read_text())
    assert [r["scenario"] for r in stored["errors"]] == ["corridor"]
    assert "corridor" in {r["scenario"] for r in stored["retried"]}
