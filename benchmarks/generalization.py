"""Generalization: the agents on a generated split no default was tuned on (docs/generalization.md).

Generates the split's scenarios (testbench generate --split dev|test), runs them through the
suite for each agent (workers, no recording), and prints SR, SPL, NE and OSR with 95 %
intervals (Wilson for the rates SR and OSR, bootstrap for SPL and NE), a table of failures by
cause (the run's failure.cause when result.json has it, else its stop_reason), and SR by
instruction style and by rooms on the route. --md writes the tables as markdown.

  .venv/bin/python benchmarks/generalization.py --split dev --workers 2
  .venv/bin/python benchmarks/generalization.py --split dev --n 40 --agents reference landmark

The protocol: tune on dev freely; run test only to measure a change, never to choose a
parameter or a rule.
"""

from __future__ import annotations

import argparse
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
sys.path.insert(0, str(Path(__file__).resolve().parent))

from ablation_report import bootstrap_interval  # noqa: E402

from testbench.runner.suite.stats import wilson_interval  # noqa: E402

AGENTS = ("gcvln", "reference", "landmark")


def metrics(rows: Sequence[dict[str, Any]], seed: int = 0) -> dict[str, Any]:
    """SR, OSR (Wilson) and SPL, NE (bootstrap over runs) with their 95 % intervals."""
    rng = np.random.default_rng(seed)
    n = len(rows)
    out: dict[str, Any] = {"runs": n}
    for key in ("success", "osr"):
        k = sum(1 for r in rows if r.get(key))
        out[key] = k / n if n else math.nan
        out[f"{key}_ci"] = wilson_interval(k, n)
    spl = [float(r.get("spl") or 0.0) for r in rows]
    out["spl"] = float(np.mean(spl)) if spl else math.nan
    out["spl_ci"] = bootstrap_interval(spl, rng)
    ne = [float(r["ne"]) for r in rows if r.get("ne") is not None and math.isfinite(r["ne"])]
    out["ne"] = float(np.mean(ne)) if ne else math.nan
    out["ne_ci"] = bootstrap_interval(ne, rng)
    out["errors"] = sum(1 for r in rows if r.get("error"))
    return out


def failure_cause(row: dict[str, Any]) -> str | None:
    """Why a run failed: failure.cause when the row has it, else its stop_reason; None when it
    succeeded."""
    if row.get("success"):
        return None
    if row.get("error"):
        return "error"
    failure = row.get("failure")
    if isinstance(failure, dict) and failure.get("cause"):
        return str(failure["cause"])
    return str(row.get("stop_reason") or "unknown")


def failure_counts(rows_by_agent: dict[str, list[dict[str, Any]]]) -> dict[str, Counter[str]]:
    return {
        agent: Counter(c for c in (failure_cause(r) for r in rows) if c is not None)
        for agent, rows in rows_by_agent.items()
    }


def _describe(row: dict[str, Any], info: dict[str, dict[str, Any]]) -> dict[str, Any]:
    return info.get(str(row.get("scenario")), {})


def breakdown(
    rows_by_agent: dict[str, list[dict[str, Any]]],
    info: dict[str, dict[str, Any]],
    key: str,
) -> dict[str, dict[str, tuple[int, int]]]:
    """Per value of a scenario property (style, legs): per agent, (successes, runs)."""
    out: dict[str, dict[str, tuple[int, int]]] = {}
    for agent, rows in rows_by_agent.items():
        for r in rows:
            value = str(_describe(r, info).get(key, "?"))
            ok, n = out.setdefault(value, {}).get(agent, (0, 0))
            out[value][agent] = (ok + bool(r.get("success")), n + 1)
    return dict(sorted(out.items()))


def _cell(stats: dict[str, Any], key: str, digits: int = 2) -> str:
    lo, hi = stats[f"{key}_ci"]
    return f"{stats[key]:.{digits}f} [{lo:.{digits}f}, {hi:.{digits}f}]"


def markdown_tables(
    title: str,
    results: dict[str, dict[str, Any]],
    failures: dict[str, Counter[str]],
    by_style: dict[str, dict[str, tuple[int, int]]],
    by_legs: dict[str, dict[str, tuple[int, int]]],
) -> str:
    agents = list(results)
    lines = [
        f"### {title}",
        "",
        "| agent | runs | SR [95 % CI] | SPL [95 % CI] | NE m [95 % CI] | OSR [95 % CI] |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for agent, s in results.items():
        lines.append(
            f"| {agent} | {s['runs']} | {_cell(s, 'success')} | {_cell(s, 'spl')} | "
            f"{_cell(s, 'ne')} | {_cell(s, 'osr')} |"
        )
    causes = sorted({c for counts in failures.values() for c in counts},
                    key=lambda c: (-sum(f[c] for f in failures.values()), c))
    lines += ["", "Failures by cause (failure.cause when the run reports it, else stop_reason):",
              "", "| cause | " + " | ".join(agents) + " |",
              "| --- |" + " --- |" * len(agents)]
    if not causes:
        lines.append("| (none) |" + " 0 |" * len(agents))
    for cause in causes:
        lines.append(f"| {cause} | " + " | ".join(str(failures[a][cause]) for a in agents) + " |")
    for name, table in (("instruction style", by_style), ("rooms on the route", by_legs)):
        lines += ["", f"SR by {name} (successes / runs):", "",
                  f"| {name} | " + " | ".join(agents) + " |", "| --- |" + " --- |" * len(agents)]
        for value, per_agent in table.items():
            cells = []
            for a in agents:
                ok, n = per_agent.get(a, (0, 0))
                cells.append(f"{ok}/{n} ({ok / n:.2f})" if n else "-")
            lines.append(f"| {value} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def text_table(results: dict[str, dict[str, Any]], failures: dict[str, Counter[str]]) -> str:
    head = (f"{'agent':<10} {'runs':>5}  {'SR [95 % CI]':<19} {'SPL [95 % CI]':<19} "
            f"{'NE m [95 % CI]':<19} {'OSR [95 % CI]':<19}")
    lines = [head, "-" * len(head)]
    for agent, s in results.items():
        lines.append(
            f"{agent:<10} {s['runs']:>5}  {_cell(s, 'success'):<19} {_cell(s, 'spl'):<19} "
            f"{_cell(s, 'ne'):<19} {_cell(s, 'osr'):<19}"
        )
    lines += ["", "failures by cause:"]
    for agent, counts in failures.items():
        listed = ", ".join(f"{c} {n}" for c, n in counts.most_common()) or "none"
        lines.append(f"  {agent}: {listed}")
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------------


def generate(split: str, n: int, folder: Path, reuse: bool) -> dict[str, dict[str, Any]]:
    """The split's first n scenarios in folder; per scenario name, what it is made of."""
    from testbench.generate import SPLITS, GenerateOptions, generate_scenario, scenario_name

    seed = SPLITS[split].seed
    folder.mkdir(parents=True, exist_ok=True)
    wanted = {f"{scenario_name(seed, i)}.yaml" for i in range(n)}
    for stale in folder.glob("*.yaml"):
        if stale.name not in wanted:
            stale.unlink()  # a folder for a larger n: only this set is run
    index_file = folder / "index.json"
    if reuse and index_file.exists():
        info = json.loads(index_file.read_text())
        if set(info) == {w[: -len(".yaml")] for w in wanted} and all(
            (folder / w).exists() for w in wanted
        ):
            return dict(info)
    info = {}
    t0 = time.perf_counter()
    for i in range(n):
        g = generate_scenario(seed, i, GenerateOptions())
        (folder / f"{g.name}.yaml").write_text(g.text, encoding="utf-8")
        info[g.name] = {
            "style": g.instruction.style,
            "legs": len(g.route.legs),
            "stages": g.instruction.stages,
            "shape": g.building.shape,
            "rooms": len(g.building.spaces),
            "length_m": round(g.route.length_m, 2),
        }
        if (i + 1) % 20 == 0 or i + 1 == n:
            print(f"  generated {i + 1}/{n} ({time.perf_counter() - t0:.0f} s)", file=sys.stderr,
                  flush=True)
    index_file.write_text(json.dumps(info, indent=1, sort_keys=True) + "\n")
    return info


def run_agent(
    agent: str, folder: Path, out: Path, workers: int, seeds: int, reuse: bool,
    names: set[str], overrides: Sequence[str] = (),
) -> list[dict[str, Any]]:
    from testbench.runner.suite.run import run_suite

    stored = out / "summary.json"
    stored_overrides = out / "overrides.json"  # the --set keys the stored runs were made with
    if reuse and stored.exists():
        rows = json.loads(stored.read_text())["runs"]
        made_with = (json.loads(stored_overrides.read_text())
                     if stored_overrides.exists() else [])  # fmt: skip
        if ({r.get("scenario") for r in rows} == names and len(rows) == len(names) * seeds
                and sorted(made_with) == sorted(overrides)):
            print(f"  {agent}: {len(rows)} runs taken from {stored}", file=sys.stderr)
            return list(rows)

    def progress(done: int, total: int, row: dict[str, Any]) -> None:
        if done % 10 == 0 or done == total or not row.get("success"):
            outcome = "ok" if row.get("success") else f"fail ({failure_cause(row)})"
            print(f"  [{agent} {done}/{total}] {row.get('scenario')}: {outcome}",
                  file=sys.stderr, flush=True)

    stored_overrides.unlink(missing_ok=True)  # an interrupted run leaves no stale keys
    summary = run_suite([folder], out, workers=workers, seeds=seeds,
                        overrides=[f"agent.kind={agent}", *overrides], record=False,
                        progress=progress)
    stored_overrides.write_text(json.dumps(list(overrides)) + "\n")
    return list(summary.runs)


def main(argv: Sequence[str] | None = None) -> int:
    from testbench.generate import SPLITS

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--split", choices=sorted(SPLITS), default="dev")
    parser.add_argument("--n", type=int, default=None, help="scenarios (default: the split's)")
    parser.add_argument("--seeds", type=int, default=1, help="runs per scenario (default 1)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--agents", nargs="+", choices=AGENTS, default=list(AGENTS))
    parser.add_argument("--out", type=Path, default=None,
                        help="folder for the set and the runs (default runs/generalization-SPLIT)")
    parser.add_argument("--reuse", action="store_true",
                        help="take the set and an agent's runs from --out when an earlier call "
                        "stored them for the same scenarios and seeds")
    parser.add_argument("--md", type=Path, default=None, help="write the tables as markdown")
    parser.add_argument("--set", dest="overrides", action="append", default=[],
                        metavar="KEY=VALUE",
                        help="override a scenario key in every run, as `testbench suite --set` "
                        "(e.g. agent.params.rooms.recheck_entered=false); repeatable")
    args = parser.parse_args(argv)
    split = SPLITS[args.split]
    n = args.n if args.n is not None else split.n
    if n < 1 or args.seeds < 1 or args.workers < 1:
        parser.error("--n, --seeds and --workers must be at least 1")
    out = args.out or REPO / "runs" / f"generalization-{args.split}"
    folder = out / "scenarios"
    with_keys = f", with {' '.join(args.overrides)}" if args.overrides else ""
    print(f"split {args.split} (seed {split.seed}, {split.purpose}): {n} scenarios x "
          f"{args.seeds} seed{'s' if args.seeds > 1 else ''}, agents {', '.join(args.agents)}"
          f"{with_keys}", file=sys.stderr)
    t0 = time.perf_counter()
    info = generate(args.split, n, folder, args.reuse)
    rows_by_agent: dict[str, list[dict[str, Any]]] = {}
    for agent in args.agents:
        t = time.perf_counter()
        rows_by_agent[agent] = run_agent(agent, folder, out / agent, args.workers, args.seeds,
                                         args.reuse, set(info), args.overrides)
        print(f"  {agent}: {time.perf_counter() - t:.0f} s", file=sys.stderr)
    results = {agent: metrics(rows) for agent, rows in rows_by_agent.items()}
    failures = failure_counts(rows_by_agent)
    title = (f"Split {args.split} (seed {split.seed}): {n} generated scenarios x {args.seeds} "
             f"seed{'s' if args.seeds > 1 else ''}{with_keys}")
    print(title)
    print(text_table(results, failures))
    md = markdown_tables(title, results, failures, breakdown(rows_by_agent, info, "style"),
                         breakdown(rows_by_agent, info, "legs"))
    (out / f"table-{args.split}.md").write_text(md)
    if args.md is not None:
        args.md.parent.mkdir(parents=True, exist_ok=True)
        args.md.write_text(md)
    errors = sum(r["errors"] for r in results.values())
    print(f"\n{time.perf_counter() - t0:.0f} s; runs in {out}"
          + (f"; {errors} runs crashed" if errors else ""), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
