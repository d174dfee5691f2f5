"""benchmarks/ablation_report.py: aggregation, the table's layout and the per-scenario losses."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from tests.benchmark_scripts import load_benchmark
from tests.conftest import SCENARIOS_DIR


def _report() -> Any:
    return load_benchmark("ablation_report")


def _row(scenario: str, seed: int, success: bool, ne: float | None = 1.0) -> dict[str, Any]:
    return {
        "scenario": scenario,
        "seed": seed,
        "success": success,
        "ne": ne,
        "osr": success,
        "spl": 0.8 if success else 0.0,
    }


def test_aggregate_means_and_intervals() -> None:
    ar = _report()
    rows = [_row("a", 1, True, 0.5), _row("a", 2, False, 3.5), _row("b", 1, True, None)]
    stats = ar.aggregate(rows)
    assert stats["runs"] == 3
    assert stats["success"] == pytest.approx(2 / 3)
    assert stats["ne"] == pytest.approx(2.0)  # the run without a distance is left out
    assert stats["spl"] == pytest.approx(1.6 / 3)
    lo, hi = stats["success_ci"]
    assert 0.0 <= lo <= stats["success"] <= hi <= 1.0


def test_table_layout_and_losses() -> None:
    ar = _report()
    rows = {
        "none": [_row("decoy", 1, True), _row("decoy", 2, True), _row("hall", 1, True)],
        "no_backtracking": [
            _row("decoy", 1, False),
            _row("decoy", 2, False),
            _row("hall", 1, True),
        ],
        "simplify_tree": [_row("decoy", 1, True), _row("decoy", 2, True), _row("hall", 1, True)],
    }
    results = {name: ar.aggregate(r) for name, r in rows.items()}
    table = ar.format_table(results, "drive")
    tree = table.split("Constraint solver and navigation tree")[1]
    methods = [line.split("  ")[0] for line in tree.splitlines()[3:6]]
    assert methods == ["Simplify T", "Remove backtracking", "Full approach"]  # full one last
    assert "9/23.2/21.3/13.6" in tree  # the paper's row beside ours
    assert "rows above the full approach in SR: none" in table
    losses = ar.lost_by_ablation(rows)
    assert "no_backtracking: decoy (2)" in losses
    assert "simplify_tree: none" in losses


def test_a_row_above_the_full_approach_is_named() -> None:
    ar = _report()
    results = {
        "none": ar.aggregate([_row("a", 1, False)]),
        "simplify_tree": ar.aggregate([_row("a", 1, True)]),
    }
    assert "rows above the full approach in SR: simplify_tree" in ar.format_table(results, "plan")


def test_reuse_takes_stored_rows(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    ar = _report()
    stored = [_row("hall", 7, True, 0.4)]
    (tmp_path / "plan-none.json").write_text(json.dumps(stored))
    argv = ["--mode", "plan", "--out", str(tmp_path), "--ablations", "none", "--reuse"]
    assert ar.main(argv) == 0
    out = capsys.readouterr().out
    assert "Full approach" in out and "100.0" in out  # the stored run, not a new plan
    assert json.loads((tmp_path / "plan-none.json").read_text()) == stored


def test_library_files_are_those_meant_to_reach_their_goal() -> None:
    files = {p.stem for p in _report().scenario_files(SCENARIOS_DIR)}
    assert "hall" in files and "bathroom_go_to" in files  # expect success; a known failure
    assert "living_room_no_piano" not in files  # expects search_bound
