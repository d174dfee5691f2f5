"""The sweep: grid parsing, points, per-point suites, sweep.json/sweep.md, intervals."""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Generator, Sequence
from pathlib import Path
from typing import Any

import pytest

from testbench.cli import main
from testbench.errors import BadInputError, ScenarioError
from testbench.runner.suite.run import SuiteJob
from testbench.runner.suite.stats import bootstrap_interval, wilson_interval
from testbench.runner.suite.sweep import (
    failure_counts,
    grid_points,
    parse_grid,
    point_name,
    run_sweep,
)
from tests.conftest import SCENARIOS_DIR

HALL = SCENARIOS_DIR / "hall.yaml"
CORRIDOR = SCENARIOS_DIR / "corridor.yaml"


def test_wilson_interval_known_values() -> None:
    lo, hi = wilson_interval(5, 10)
    assert (lo, hi) == pytest.approx((0.2366, 0.7634), abs=1e-4)
    assert wilson_interval(0, 2) == pytest.approx((0.0, 0.6576), abs=1e-4)
    assert wilson_interval(3, 3)[1] == pytest.approx(1.0)


def test_bootstrap_interval_brackets_the_mean_and_skips_missing() -> None:
    import numpy as np

    lo, hi = bootstrap_interval([1.0, 2.0, None, float("nan"), 3.0], np.random.default_rng(0))
    assert 1.0 <= lo < 2.0 < hi <= 3.0


def test_grid_parsing_and_points() -> None:
    axes = parse_grid(["agent.params.near_distance_m=1.0,1.5", "goal.at=[1, 2],[3, 4]"])
    assert axes[1].values == ("[1, 2]", "[3, 4]")  # commas inside brackets stay in the value
    points = grid_points(axes)
    assert len(points) == 4
    assert points[1] == {"agent.params.near_distance_m": "1.0", "goal.at": "[3, 4]"}
    assert point_name(points[1]) == "agent.params.near_distance_m=1.0+goal.at=_3__4_"


@pytest.mark.parametrize(
    ("grid", "message"),
    [
        ([], "at least one --grid"),
        (["near_distance_m"], "expected KEY=V1,V2"),
        (["a=1,,2"], "non-empty"),
        (["a=1,1"], "given twice"),
        (["a=1", "a=2"], "'a' is given twice"),
    ],
)
def test_bad_grid_is_bad_input(grid: list[str], message: str) -> None:
    with pytest.raises(BadInputError, match=message):
        parse_grid(grid)


def test_failures_by_cause_then_error_then_stop_reason() -> None:
    runs = [
        {"success": True, "failure": None},
        {"success": False, "failure": {"cause": "stopped_short"}, "stop_reason": "agent_stop"},
        {"success": False, "failure": {"cause": "stopped_short"}},
        {"success": False, "error": "boom"},
        {"success": False, "stop_reason": "time_limit"},
    ]
    assert failure_counts(runs) == {"stopped_short": 2, "error": 1, "time_limit": 1}


class FakeEngine:
    """Answers every job at once, last job first: hall succeeds at near_distance_m=1.5 only."""

    name = "fake"

    def __init__(self) -> None:
        self.jobs: list[SuiteJob] = []

    def start(self) -> None:
        pass

    def run(self, jobs: Sequence[SuiteJob]) -> Generator[tuple[int, dict[str, Any]], None, None]:
        self.jobs = list(jobs)
        for i in reversed(range(len(jobs))):
            job = jobs[i]
            wide = "agent.params.near_distance_m=1.5" in job.overrides
            success = job.name == "hall" and wide
            yield (
                i,
                {
                    "scenario": job.name,
                    "seed": job.seed,
                    "success": success,
                    "spl": 0.8 if success else 0.0,
                    "ne": 0.5 if success else 4.0,
                    "osr": success,
                    "ndtw": 0.5,
                    "sdtw": 0.4 if success else 0.0,
                    "stop_reason": "agent_stop" if success else "time_limit",
                    "expect_met": success,
                    "expect": {"success": True},
                    "out_dir": job.out_dir,
                },
            )


def test_sweep_writes_a_suite_per_point_and_the_table(tmp_path: Path) -> None:
    engine = FakeEngine()
    result = run_sweep(
        [HALL, CORRIDOR],
        ["agent.params.near_distance_m=1.0,1.5"],
        tmp_path,
        seeds=2,
        overrides=["limits.time_s=60"],
        engine=engine,
    )
    assert len(engine.jobs) == 8  # 2 points x 2 scenarios x 2 seeds, all given to one engine
    assert all(j.overrides[0] == "limits.time_s=60" for j in engine.jobs)
    stored = json.loads((tmp_path / "sweep.json").read_text())
    assert stored == json.loads(json.dumps({"rows": result.rows}))
    narrow, wide = stored["rows"]
    assert narrow["overrides"] == {"agent.params.near_distance_m": "1.0"}
    assert (narrow["sr"], wide["sr"]) == (0.0, 0.5)
    assert wide["run_count"] == 4 and wide["scenarios"] == 2
    assert wide["sr_ci"] == pytest.approx(list(wilson_interval(2, 4)))
    assert wide["failures"] == {"time_limit": 2} and narrow["failures"] == {"time_limit": 4}
    assert wide["ne_ci"][0] == pytest.approx(0.5) and wide["ne_ci"][1] <= 4.0
    for row in stored["rows"]:
        folder = tmp_path / row["point"]
        summary = json.loads((folder / "summary.json").read_text())
        assert summary["sr"] == row["sr"] and len(summary["runs"]) == 4
        assert [(r["scenario"], r["seed"]) for r in summary["runs"]] == [
            ("hall", 7),
            ("hall", 8),
            ("corridor", 3),
            ("corridor", 4),
        ]  # the planned order, not the finishing order
        assert (folder / "summary.md").exists()
    table = (tmp_path / "sweep.md").read_text()
    lines = [line for line in table.splitlines() if line.startswith("| agent.")]
    assert lines == [
        "| agent.params.near_distance_m=1.0 | 4 | 0.00 [0.00, 0.49] | 0.00 [0.00, 0.00] | "
        "4.00 [4.00, 4.00] | time_limit 4 |",
        "| agent.params.near_distance_m=1.5 | 4 | 0.50 [0.15, 0.85] | "
        f"0.40 [{wide['spl_ci'][0]:.2f}, {wide['spl_ci'][1]:.2f}] | "
        f"2.25 [{wide['ne_ci'][0]:.2f}, {wide['ne_ci'][1]:.2f}] | time_limit 2 |",
    ]


def test_a_bad_grid_value_stops_the_sweep_before_anything_runs(tmp_path: Path) -> None:
    engine = FakeEngine()
    with pytest.raises(ScenarioError, match=r"grid point goal.radius=wide"):
        run_sweep([HALL], ["goal.radius=1,wide"], tmp_path / "out", engine=engine)
    assert engine.jobs == [] and not (tmp_path / "out").exists()


def test_sweep_cli_bad_input_is_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sweep", str(HALL), "--grid", "nope", "--out", str(tmp_path / "o")]) == 2
    assert "expected KEY=V1,V2" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:  # --grid is required
        main(["sweep", str(HALL)])
    assert exc.value.code == 2


@pytest.mark.slow
def test_sweep_cli_prints_a_row_per_point(tmp_path: Path) -> None:
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "testbench",
            "sweep",
            str(HALL),
            str(CORRIDOR),
            "--grid",
            "agent.params.near_distance_m=1.0,1.5",
            "--set",
            "limits.time_s=3",  # short runs: this checks the plumbing, not the agent
            "--workers",
            "2",
            "--no-record",
            "--out",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    rows = [line for line in out.stdout.splitlines() if line.startswith("| agent.params")]
    assert len(rows) == 2
    stored = json.loads((tmp_path / "sweep.json").read_text())["rows"]
    assert [r["overrides"]["agent.params.near_distance_m"] for r in stored] == ["1.0", "1.5"]
    assert all(r["run_count"] == 2 and r["errors"] == [] for r in stored)
    assert (tmp_path / "sweep.md").read_text().count("| agent.params") == 2
