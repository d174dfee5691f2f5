"""benchmarks/generalization.py: intervals, failure causes, the tables, and --reuse."""

from __future__ import annotations

import json
import math
from collections import Counter
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import pytest

from tests.benchmark_scripts import load_benchmark

bench = load_benchmark("generalization")


def test_wilson_interval_matches_known_values() -> None:
    lo, hi = bench.wilson_interval(5, 10)
    assert lo == pytest.approx(0.2366, abs=1e-4) and hi == pytest.approx(0.7634, abs=1e-4)
    assert bench.wilson_interval(0, 10) == pytest.approx((0.0, 0.2775), abs=1e-4)
    assert bench.wilson_interval(200, 200) == pytest.approx((0.9812, 1.0), abs=1e-4)
    assert all(math.isnan(v) for v in bench.wilson_interval(0, 0))


def _row(name: str, success: bool, **extra: Any) -> dict[str, Any]:
    return {"scenario": name, "seed": 0, "success": success, "osr": success or extra.pop(
        "osr", False), "spl": 0.8 if success else 0.0, "ne": 0.4 if success else 3.0,
        "stop_reason": extra.pop("stop_reason", "stopped"), **extra}


def test_metrics_are_means_with_intervals_around_them() -> None:
    rows = [_row(f"s{i}", i < 6) for i in range(10)]
    m = bench.metrics(rows)
    assert m["runs"] == 10 and m["success"] == pytest.approx(0.6)
    assert m["spl"] == pytest.approx(0.48) and m["ne"] == pytest.approx(0.6 * 0.4 + 0.4 * 3.0)
    for key in ("success", "osr", "spl", "ne"):
        lo, hi = m[f"{key}_ci"]
        assert lo <= m[key] <= hi


def test_failures_are_grouped_by_cause_else_stop_reason() -> None:
    rows = [
        _row("a", True),
        _row("b", False, failure={"cause": "wrong_instance", "stage": 2, "node": "sofa"}),
        _row("c", False, stop_reason="time_limit"),
        _row("d", False, failure=None, stop_reason="search_bound"),
        {"scenario": "e", "success": False, "error": "Traceback ..."},
    ]
    assert [bench.failure_cause(r) for r in rows] == [
        None, "wrong_instance", "time_limit", "search_bound", "error"]
    counts = bench.failure_counts({"gcvln": rows})
    assert counts["gcvln"] == Counter(
        {"wrong_instance": 1, "time_limit": 1, "search_bound": 1, "error": 1})


def test_markdown_tables_have_a_row_per_agent_and_per_cause() -> None:
    rows = {"reference": [_row("a", True), _row("b", True)],
            "landmark": [_row("a", True), _row("b", False, stop_reason="search_bound")]}
    info = {"a": {"style": "goal", "legs": 2}, "b": {"style": "stepwise", "legs": 3}}
    results = {k: bench.metrics(v) for k, v in rows.items()}
    md = bench.markdown_tables("Split dev", results, bench.failure_counts(rows),
                               bench.breakdown(rows, info, "style"),
                               bench.breakdown(rows, info, "legs"))
    lines = md.splitlines()
    assert lines[0] == "### Split dev"
    assert lines[2].startswith("| agent | runs | SR [95 % CI] |")
    assert lines[4].startswith("| reference | 2 | 1.00 [")
    assert lines[5].startswith("| landmark | 2 | 0.50 [")
    assert "| search_bound | 0 | 1 |" in lines
    assert "| stepwise | 1/1 (1.00) | 0/1 (0.00) |" in lines
    assert "| 2 | 1/1 (1.00) | 1/1 (1.00) |" in lines


def test_reuse_takes_stored_runs_of_the_same_set(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import testbench.runner.suite.run as suite

    stored = [_row("gen_s1_0000", True), _row("gen_s1_0001", False)]
    (tmp_path / "summary.json").write_text(json.dumps({"runs": stored}))

    def no_run(*args: Any, **kwargs: Any) -> Any:
        raise AssertionError("ran the suite although the runs were stored")

    monkeypatch.setattr(suite, "run_suite", no_run)
    names = {"gen_s1_0000", "gen_s1_0001"}
    rows = bench.run_agent("landmark", tmp_path, tmp_path, 2, 1, True, names)
    assert rows == stored
    with pytest.raises(AssertionError, match="ran the suite"):  # another set: run again
        bench.run_agent("landmark", tmp_path, tmp_path, 2, 1, True, names | {"gen_s1_0002"})
    # Runs stored without --set are not those of a rule switched off: run again.
    with pytest.raises(AssertionError, match="ran the suite"):
        bench.run_agent("landmark", tmp_path, tmp_path, 2, 1, True, names,
                        ["agent.params.rooms.recheck_entered=false"])


def test_set_reaches_every_run_and_is_stored_for_reuse(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import testbench.runner.suite.run as suite

    seen: list[list[str]] = []
    runs = [_row("gen_s1_0000", True)]

    def fake_suite(*args: Any, overrides: list[str], **kwargs: Any) -> Any:
        seen.append(list(overrides))
        (tmp_path / "summary.json").write_text(json.dumps({"runs": runs}))
        return SimpleNamespace(runs=runs)

    monkeypatch.setattr(suite, "run_suite", fake_suite)
    switch = ["agent.params.rooms.recheck_entered=false"]
    bench.run_agent("gcvln", tmp_path, tmp_path, 2, 1, False, {"gen_s1_0000"}, switch)
    assert seen == [["agent.kind=gcvln", *switch]]
    # The same switch again: the stored runs are taken.
    assert bench.run_agent("gcvln", tmp_path, tmp_path, 2, 1, True, {"gen_s1_0000"}, switch)
    assert len(seen) == 1


def test_the_set_is_the_split_and_is_reused(tmp_path: Path, monkeypatch: pytest.MonkeyPatch
                                            ) -> None:
    folder = tmp_path / "scenarios"
    folder.mkdir()
    (folder / "gen_s1_0009.yaml").write_text("left over from a larger set")
    info = bench.generate("dev", 2, folder, reuse=False)
    assert sorted(p.name for p in folder.glob("*.yaml")) == ["gen_s1_0000.yaml",
                                                            "gen_s1_0001.yaml"]
    assert set(info) == {"gen_s1_0000", "gen_s1_0001"}
    assert {"style", "legs", "stages", "shape", "rooms", "length_m"} <= set(info["gen_s1_0000"])
    import testbench.generate as generate

    monkeypatch.setattr(generate, "generate_scenario", lambda *a, **k: 1 / 0)
    assert bench.generate("dev", 2, folder, reuse=True) == info
