"""The sweep: a suite per point of a grid of overrides, and one table comparing the points.

`--grid KEY=V1,V2` axes multiply (cartesian product, in the order given); each point is a suite
of every scenario x seed with the point's overrides (after the common `--set` ones), written
under OUT/<point-name>/ as a suite writes its folder. Every point's runs go to one engine
together, so no point waits for another to finish. OUT/sweep.json holds one row per point (its
overrides, the summary keys, 95 % intervals, failure counts), OUT/sweep.md the table.
"""

from __future__ import annotations

import contextlib
import itertools
import json
import math
import re
import time
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from testbench.errors import BadInputError, ScenarioError
from testbench.runner.suite.run import SuiteJob, Summary, expand_paths, plan_jobs, write_suite
from testbench.runner.suite.stats import bootstrap_interval, wilson_interval

if TYPE_CHECKING:
    from testbench.runner.suite.engines import Engine

SweepProgress = Callable[[str, int, int, dict[str, Any]], None]  # point, done, total, row
_UNSAFE = re.compile(r"[^A-Za-z0-9._=+-]")


@dataclass(frozen=True)
class GridAxis:
    """One `--grid KEY=V1,V2,...`: a dotted scenario key and the values it takes."""

    key: str
    values: tuple[str, ...]


@dataclass
class SweepResult:
    """The table's rows (what sweep.json holds) and each point's suite summary."""

    rows: list[dict[str, Any]]
    out_dir: str
    summaries: dict[str, Summary] = field(default_factory=dict)
    wall_time_s: float = 0.0

    @property
    def all_runs_have_results(self) -> bool:
        return all(not r.get("error") for s in self.summaries.values() for r in s.runs)


def parse_grid(texts: Sequence[str]) -> list[GridAxis]:
    """`KEY=V1,V2,...` per axis (commas inside [...] or {...} belong to the value);
    BadInputError (exit 2) for a missing `=`, an empty value, or a key given twice."""
    if not texts:
        raise BadInputError("a sweep needs at least one --grid KEY=V1,V2,...")
    axes: list[GridAxis] = []
    for text in texts:
        key, sep, rest = text.partition("=")
        key = key.strip()
        if not sep or not key:
            raise BadInputError(f"--grid {text!r}: expected KEY=V1,V2,...")
        values = tuple(v.strip() for v in _split_values(rest))
        if not values or any(not v for v in values):
            raise BadInputError(f"--grid {text!r}: every value must be non-empty")
        if len(set(values)) != len(values):
            raise BadInputError(f"--grid {text!r}: a value is given twice")
        if any(a.key == key for a in axes):
            raise BadInputError(f"--grid: the key {key!r} is given twice")
        axes.append(GridAxis(key, values))
    return axes


def _split_values(text: str) -> list[str]:
    values: list[str] = []
    current: list[str] = []
    depth = 0
    for char in text:
        if char in "[{":
            depth += 1
        elif char in "]}":
            depth -= 1
        if char == "," and depth == 0:
            values.append("".join(current))
            current = []
        else:
            current.append(char)
    values.append("".join(current))
    return values


def grid_points(axes: Sequence[GridAxis]) -> list[dict[str, str]]:
    """Every combination of the axes' values (the first axis varies slowest)."""
    keys = [a.key for a in axes]
    return [
        dict(zip(keys, combo, strict=True))
        for combo in itertools.product(*(a.values for a in axes))
    ]


def point_name(point: dict[str, str]) -> str:
    """A folder name for a point: `key=value` pairs joined by `+`, other characters as `_`."""
    return _UNSAFE.sub("_", "+".join(f"{k}={v}" for k, v in point.items()))


def run_sweep(
    paths: Sequence[Path],
    grid: Sequence[str],
    out_dir: Path | None = None,
    seeds: int = 1,
    workers: int = 1,
    overrides: Sequence[str] = (),
    record: bool = True,
    engine: str | Engine = "local",
    address: str | None = None,
    shared_out: bool = False,
    progress: SweepProgress | None = None,
) -> SweepResult:
    """Run every grid point's suite on one engine; write each point's folder, sweep.json and
    sweep.md. Every point is checked before anything runs (a bad value is exit 2)."""
    from testbench.runner.one_run import default_out_dir
    from testbench.runner.suite.engines import make_engine

    axes = parse_grid(grid)
    files = expand_paths(list(paths))
    runner = (
        make_engine(engine, workers, address=address, shared_out=shared_out)
        if isinstance(engine, str)
        else engine
    )
    out = out_dir or default_out_dir("sweep")
    if shared_out:
        out = out.resolve()
    points = grid_points(axes)
    names = _unique([point_name(p) for p in points])
    jobs: list[SuiteJob] = []
    owner: list[int] = []
    problems: list[str] = []
    for k, point in enumerate(points):
        sets = [*overrides, *(f"{key}={value}" for key, value in point.items())]
        try:
            point_jobs = plan_jobs(files, out / names[k], seeds, sets, record)
        except ScenarioError as exc:
            problems.append(f"grid point {names[k]}:\n{exc}")
            continue
        jobs += point_jobs
        owner += [k] * len(point_jobs)
    if problems:
        raise ScenarioError("\n".join(problems))
    runner.start()
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    runs: list[dict[int, dict[str, Any]]] = [{} for _ in points]
    finished_s = [0.0] * len(points)
    with contextlib.closing(runner.run(jobs)) as stream:  # Ctrl-C: the engine cancels the rest
        for done, (i, row) in enumerate(stream, start=1):
            runs[owner[i]][i] = row
            finished_s[owner[i]] = time.perf_counter() - t0
            if progress:
                progress(names[owner[i]], done, len(jobs), row)
    result = SweepResult([], str(out), wall_time_s=time.perf_counter() - t0)
    for k, point in enumerate(points):
        ordered = [runs[k][i] for i in sorted(runs[k])]
        summary = write_suite(ordered, out / names[k], finished_s[k], runner.name)
        result.summaries[names[k]] = summary
        result.rows.append(sweep_row(names[k], point, summary))
    (out / "sweep.json").write_text(json.dumps({"rows": result.rows}, indent=2) + "\n")
    (out / "sweep.md").write_text(sweep_markdown(result))
    return result


def _unique(names: list[str]) -> list[str]:
    seen: Counter[str] = Counter()
    out = []
    for name in names:
        seen[name] += 1
        out.append(name if seen[name] == 1 else f"{name}-{seen[name]}")
    return out


def sweep_row(name: str, point: dict[str, str], summary: Summary) -> dict[str, Any]:
    """One point: its overrides, the suite's summary keys (without the runs), 95 % intervals
    (`sr_ci` Wilson; `spl_ci`, `ne_ci` bootstrap over runs) and failure counts."""
    runs = summary.runs
    keys = {k: v for k, v in summary.to_json_dict().items() if k != "runs"}
    rng = np.random.default_rng(0)  # the same rows give the same intervals
    ok = [r for r in runs if not r.get("error")]
    return {
        "point": name,
        "overrides": dict(point),
        "out_dir": summary.out_dir,
        **keys,
        "sr_ci": _interval(wilson_interval(sum(1 for r in runs if r.get("success")), len(runs))),
        "spl_ci": _interval(bootstrap_interval([float(r.get("spl") or 0.0) for r in runs], rng)),
        "ne_ci": _interval(bootstrap_interval([_float(r.get("ne")) for r in ok], rng)),
        "failures": failure_counts(runs),
    }


def failure_counts(runs: Sequence[dict[str, Any]]) -> dict[str, int]:
    """Runs that did not reach the goal, by `failure.cause` when the row has one, else
    `error` for a run without a result, else its stop_reason; most frequent first."""
    counts: Counter[str] = Counter()
    for row in runs:
        if row.get("success") and not row.get("error"):
            continue
        failure = row.get("failure")
        if isinstance(failure, dict) and failure.get("cause"):
            counts[str(failure["cause"])] += 1
        elif row.get("error"):
            counts["error"] += 1
        else:
            counts[str(row.get("stop_reason") or "unknown")] += 1
    return dict(sorted(counts.items(), key=lambda kv: (-kv[1], kv[0])))


def sweep_markdown(result: SweepResult) -> str:
    """The comparison table, one line per point."""
    runs = sum(int(r.get("run_count") or 0) for r in result.rows)
    lines = [
        "# Sweep",
        "",
        f"{len(result.rows)} grid points, {runs} runs in {result.wall_time_s:.0f} s; "
        "95 % intervals: Wilson for SR, bootstrap for SPL and NE.",
        "",
        "| point | runs | SR [95 %] | SPL [95 %] | NE (m) [95 %] | failures |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for r in result.rows:
        failures = ", ".join(f"{k} {n}" for k, n in r["failures"].items()) or "none"
        lines.append(
            f"| {r['point']} | {r.get('run_count')} | {_cell(r.get('sr'), r['sr_ci'])} | "
            f"{_cell(r.get('spl'), r['spl_ci'])} | {_cell(r.get('ne'), r['ne_ci'])} | "
            f"{failures} |"
        )
    return "\n".join(lines) + "\n"


def _cell(value: float | None, interval: list[float | None]) -> str:
    if value is None or not math.isfinite(value):
        return "-"
    lo, hi = interval
    if lo is None or hi is None:
        return f"{value:.2f}"
    return f"{value:.2f} [{lo:.2f}, {hi:.2f}]"


def _interval(pair: tuple[float, float]) -> list[float | None]:
    return [v if math.isfinite(v) else None for v in pair]


def _float(value: Any) -> float | None:
    return None if value is None else float(value)
