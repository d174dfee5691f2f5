"""`testbench sweep`: a suite per point of a grid of overrides, and a table comparing them."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from testbench.cli.options import add_engine_options, add_set_option

NAME = "sweep"
HELP = (
    "run the scenarios at every point of a grid of overrides (--grid KEY=V1,V2 ...); "
    "a suite per point, sweep.json and sweep.md comparing them"
)
ORDER = 21


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("paths", nargs="+", metavar="PATH", help="scenario files or folders")
    parser.add_argument(
        "--grid",
        action="append",
        default=[],
        required=True,
        metavar="KEY=V1,V2",
        help="a scenario key and its values (repeatable: the grid is every combination), "
        "e.g. agent.params.near_distance_m=1.0,1.5",
    )
    parser.add_argument("--seeds", type=int, default=1, help="seeds per scenario (default 1)")
    parser.add_argument("--workers", type=int, default=1, help="worker processes (default 1)")
    parser.add_argument("--out", metavar="DIR", help="output folder (default runs/sweep-<time>/)")
    add_set_option(parser, "override a key at every grid point, e.g. limits.time_s=120")
    parser.add_argument("--no-record", action="store_true", help="do not write run.mcap files")
    add_engine_options(parser)


def run(args: argparse.Namespace) -> int:
    """Exit 0 when every run produced a result (met expectations or not), 1 if any run
    crashed or lost its worker, 2 for bad input."""
    from testbench.runner.suite.sweep import run_sweep

    successes: dict[str, list[bool]] = {}

    def progress(point: str, done: int, total: int, row: dict[str, Any]) -> None:
        seen = successes.setdefault(point, [])
        seen.append(bool(row.get("success")))
        outcome = "error" if row.get("error") else ("reached" if row.get("success") else "missed")
        print(
            f"[{done}/{total}] {point}: {row.get('scenario')} seed {row.get('seed')} {outcome}"
            f"  (SR so far at this point {sum(seen) / len(seen):.2f})",
            file=sys.stderr,
            flush=True,
        )

    result = run_sweep(
        [Path(p) for p in args.paths],
        args.grid,
        Path(args.out) if args.out else None,
        seeds=args.seeds,
        workers=args.workers,
        overrides=args.overrides,
        record=not args.no_record,
        engine=args.engine,
        address=args.address,
        shared_out=args.shared_out,
        progress=progress,
    )
    print(Path(result.out_dir, "sweep.md").read_text())
    print(f"artefacts: {result.out_dir} (sweep.json, sweep.md, one folder per grid point)")
    return 0 if result.all_runs_have_results else 1
