"""The paper's table 3 on our scenario library: every ablation switch against the full approach.

Two modes:
  plan   the method on each scenario's fully known map (`testbench plan`): seconds per run;
  drive  full episodes through the simulator, one `testbench sweep` over agent.ablation
         (--engine ray spreads it over a Ray cluster): perception, driving, physics.
Each row is the mean over scenarios x seeds with a 95 % bootstrap interval; the paper's R2R-CE
val-unseen numbers stand beside ours (they are not comparable in absolute terms: another
benchmark, success radius 3 m; the ordering of the rows is what should agree).

  .venv/bin/python benchmarks/ablation_report.py --mode plan --seeds 3
  .venv/bin/python benchmarks/ablation_report.py --mode drive --seeds 3 --workers 2
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import sys
import time
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from gcvln.config import Ablation  # noqa: E402
from testbench.runner.suite.stats import bootstrap_interval  # noqa: E402

# Paper, table 3 (R2R-CE val-unseen): NE, OSR, SR, SPL.
PAPER = {
    "relax_constraints": (8.7, 25.7, 21.5, 10.8),
    "no_waypoint_constraints": (8.7, 30.7, 23.8, 10.9),
    "no_object_constraints": (8.6, 35.7, 30.3, 15.9),
    "no_unary": (8.7, 37.9, 32.6, 16.3),
    "no_multi": (8.7, 36.9, 30.9, 15.2),
    "rearrange_topological_sort": (9.0, 36.4, 26.2, 12.1),
    "random_solution_order": (8.8, 41.8, 33.6, 14.9),
    "random_solver": (9.1, 9.1, 7.0, 2.6),
    "simplify_tree": (8.9, 38.2, 29.6, 11.4),
    "no_backtracking": (9.0, 23.2, 21.3, 13.6),
    "none": (7.3, 41.8, 33.6, 16.3),
}
LABELS = {
    "relax_constraints": "Relax constraints in K",
    "no_waypoint_constraints": "Remove waypoint constraints",
    "no_object_constraints": "Remove object constraints",
    "no_unary": "Remove unary-constraint",
    "no_multi": "Remove multi-constraint",
    "rearrange_topological_sort": "Rearrange topological sort",
    "random_solution_order": "Remove solution order",
    "random_solver": "Random constraint solver",
    "simplify_tree": "Simplify T",
    "no_backtracking": "Remove backtracking",
    "none": "Full approach",
}
GROUP_GRAPH = (
    "relax_constraints",
    "no_waypoint_constraints",
    "no_object_constraints",
    "no_unary",
    "no_multi",
    "none",
)
GROUP_TREE = (
    "rearrange_topological_sort",
    "random_solution_order",
    "random_solver",
    "simplify_tree",
    "no_backtracking",
    "none",
)


def scenario_files(folder: Path) -> list[Path]:
    """The library's scenarios whose goal is meant to be reached (the ones an ablation can
    lose): those that expect success and the known failures, which carry no expect."""
    from testbench.scenario import load_scenario

    out = []
    for path in sorted(folder.glob("*.yaml")):
        expect = load_scenario(path).expect
        if expect is None or expect.success:
            out.append(path)
    return out


def plan_rows(files: Sequence[Path], ablation: str, seeds: int) -> list[dict[str, Any]]:
    """One row per scenario x seed: the method on the known map."""
    from gcvln.instruction import make_decomposer
    from testbench.plan.planner import plan_scenario
    from testbench.scenario import load_scenario

    decomposer = make_decomposer("rules")
    rows = []
    for path in files:
        scenario = load_scenario(path, [f"agent.ablation={ablation}"])
        graph = decomposer.decompose(scenario.instruction)
        truth = scenario.ground_truth()
        start = (float(scenario.robot.start.at[0]), float(scenario.robot.start.at[1]))
        goal = (float(scenario.goal.at[0]), float(scenario.goal.at[1]))
        shortest = truth.geodesic_distance(start, goal)
        for k in range(seeds):
            config = scenario.agent_config().with_params({"seed": scenario.seed + k})
            result = plan_scenario(scenario, graph, config)
            points = [start, *result.waypoints[1:]]
            legs = [truth.geodesic_distance(a, b) for a, b in itertools.pairwise(points)]
            driven = float(sum(d for d in legs if math.isfinite(d)))
            ne = result.goal_distance_m
            near = [truth.geodesic_distance(p, goal) for p in points]
            success = bool(result.success)
            rows.append(
                {
                    "scenario": scenario.name,
                    "seed": scenario.seed + k,
                    "success": success,
                    "ne": ne if math.isfinite(ne) else None,
                    "osr": any(d <= scenario.goal.radius for d in near),
                    "spl": float(success) * shortest / max(shortest, driven, 1e-9),
                }
            )
    return rows


def drive_rows(
    files: Sequence[Path],
    ablations: Sequence[str],
    seeds: int,
    workers: int,
    out: Path,
    engine: str = "local",
    address: str | None = None,
) -> dict[str, list[dict[str, Any]]]:
    """Full episodes: one sweep over `agent.ablation` (a suite per ablation under
    OUT/agent.ablation=<name>/, OUT/sweep.json and sweep.md); each ablation's result rows."""
    from testbench.runner.suite.sweep import point_name, run_sweep

    def progress(point: str, done: int, total: int, row: dict[str, Any]) -> None:
        outcome = "ok" if row.get("success") else f"fail ({row.get('stop_reason')})"
        print(
            f"  [{point} {done}/{total}] {row.get('scenario')} seed {row.get('seed')}: {outcome}",
            file=sys.stderr,
            flush=True,
        )

    result = run_sweep(
        list(files),
        [f"agent.ablation={','.join(ablations)}"],
        out,
        seeds=seeds,
        workers=workers,
        record=False,
        engine=engine,
        address=address,
        progress=progress,
    )
    return {name: result.summaries[point_name({"agent.ablation": name})].runs for name in ablations}


def aggregate(rows: Sequence[dict[str, Any]], seed: int = 0) -> dict[str, Any]:
    rng = np.random.default_rng(seed)
    out: dict[str, Any] = {"runs": len(rows)}
    for key in ("ne", "osr", "success", "spl"):
        values = [float(r[key]) if r.get(key) is not None else math.nan for r in rows]
        finite = [v for v in values if math.isfinite(v)]
        out[key] = float(np.mean(finite)) if finite else math.nan
        out[f"{key}_ci"] = bootstrap_interval(values, rng)
    return out


def format_table(results: dict[str, dict[str, Any]], mode: str) -> str:
    def cell(stats: dict[str, Any], key: str, scale: float) -> str:
        lo, hi = stats[f"{key}_ci"]
        return f"{stats[key] * scale:5.1f} [{lo * scale:5.1f},{hi * scale:5.1f}]"

    lines = [
        f"Ablations ({mode} mode; ours: mean [95 % interval] over scenarios x seeds; "
        "paper: R2R-CE val-unseen, table 3)",
        "",
    ]
    header = (
        f"{'method':<30} {'NE (m)':>19} {'OSR %':>19} {'SR %':>19} {'SPL %':>19}   "
        f"{'paper NE/OSR/SR/SPL':>22}"
    )
    for title, group in (
        ("Graph constraint", GROUP_GRAPH),
        ("Constraint solver and navigation tree", GROUP_TREE),
    ):
        lines += [title, header, "-" * len(header)]
        for name in group:
            if name not in results:
                continue
            s = results[name]
            paper = "/".join(f"{x:g}" for x in PAPER[name])
            lines.append(
                f"{LABELS[name]:<30} {cell(s, 'ne', 1):>19} {cell(s, 'osr', 100):>19} "
                f"{cell(s, 'success', 100):>19} {cell(s, 'spl', 100):>19}   {paper:>22}"
            )
        lines.append("")
    full = results.get("none")
    if full:
        worse = [n for n in results if n != "none" and results[n]["success"] > full["success"]]
        lines.append(
            "rows above the full approach in SR: " + (", ".join(worse) if worse else "none")
        )
    return "\n".join(lines)


def lost_by_ablation(rows_by_name: dict[str, list[dict[str, Any]]]) -> str:
    """Per ablation, the scenarios it fails on more seeds than the full approach does."""
    full = rows_by_name.get("none")
    if not full or len(rows_by_name) < 2:
        return ""

    def failures(rows: Sequence[dict[str, Any]]) -> Counter[str]:
        return Counter(r["scenario"] for r in rows if not r["success"])

    base = failures(full)
    lines = ["", "scenarios an ablation fails on more seeds than the full approach (seeds failed):"]
    for name, rows in rows_by_name.items():
        if name == "none":
            continue
        worse = sorted((s, n) for s, n in failures(rows).items() if n > base[s])
        listed = ", ".join(f"{s} ({n})" for s, n in worse) or "none"
        lines.append(f"  {name}: {listed}")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mode", choices=("plan", "drive"), default="plan")
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--engine", choices=("local", "ray"), default="local")
    parser.add_argument("--address", help="with --engine ray: the cluster to join")
    parser.add_argument("--scenarios", type=Path, default=REPO / "scenarios")
    parser.add_argument("--out", type=Path, default=REPO / "runs" / "ablations")
    parser.add_argument("--ablations", nargs="*", default=[a.value for a in Ablation])
    parser.add_argument(
        "--reuse",
        action="store_true",
        help="take a row's runs from --out when an earlier call stored them (runs a long table "
        "in parts)",
    )
    args = parser.parse_args(argv)
    files = scenario_files(args.scenarios)
    print(
        f"{len(files)} scenarios meant to reach their goal, {args.seeds} seeds, mode {args.mode}",
        file=sys.stderr,
    )
    results: dict[str, dict[str, Any]] = {}
    rows_by_name: dict[str, list[dict[str, Any]]] = {}
    args.out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    to_drive = []
    for name in args.ablations:
        t = time.perf_counter()
        stored = args.out / f"{args.mode}-{name}.json"
        if args.reuse and stored.exists():
            rows_by_name[name] = json.loads(stored.read_text())
        elif args.mode == "plan":
            rows_by_name[name] = plan_rows(files, name, args.seeds)
            stored.write_text(json.dumps(rows_by_name[name], indent=1, default=str))
            print(f"  {name}: planned ({time.perf_counter() - t:.0f} s)", file=sys.stderr)
        else:
            to_drive.append(name)
    if to_drive:
        driven = drive_rows(
            files, to_drive, args.seeds, args.workers, args.out, args.engine, args.address
        )
        for name, rows in driven.items():
            (args.out / f"drive-{name}.json").write_text(json.dumps(rows, indent=1, default=str))
            rows_by_name[name] = rows
    for name in args.ablations:
        results[name] = aggregate(rows_by_name[name])
        print(f"  {name}: SR {results[name]['success']:.2f}", file=sys.stderr)
    table = format_table(results, args.mode) + lost_by_ablation(rows_by_name)
    (args.out / f"table-{args.mode}.txt").write_text(table + "\n")
    print(table)
    print(f"\n{time.perf_counter() - t0:.0f} s; rows in {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
