"""`testbench suite`: run every scenario (x seeds) in worker processes or on Ray, with JUnit."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from testbench.cli.options import add_engine_options, add_set_option

NAME = "suite"
HELP = "run a library of scenarios in worker processes or on Ray; summary.json, summary.md, JUnit"
ORDER = 20


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("paths", nargs="+", metavar="PATH", help="scenario files or folders")
    parser.add_argument("--out", metavar="DIR", help="output folder (default runs/suite-<time>/)")
    parser.add_argument("--workers", type=int, default=1, help="worker processes (default 1)")
    parser.add_argument("--seeds", type=int, default=1, help="seeds per scenario (default 1)")
    parser.add_argument("--junit", metavar="FILE", help="write a JUnit XML report")
    add_set_option(parser, "override a key in every scenario, e.g. agent.ablation=no_backtracking")
    parser.add_argument("--no-record", action="store_true", help="do not write run.mcap files")
    add_engine_options(parser)


def run(args: argparse.Namespace) -> int:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from testbench.errors import BadInputError
    from testbench.runner.suite.run import run_suite

    if args.workers < 1:
        raise BadInputError(f"--workers must be at least 1, got {args.workers}")
    with Progress(
        TextColumn("[bold]suite"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TextColumn("{task.description}"),
        transient=False,
        disable=not sys.stderr.isatty(),
    ) as bar:
        task = bar.add_task("", total=None)

        successes: list[bool] = []

        def progress(done: int, total: int, row: dict[str, Any]) -> None:
            successes.append(bool(row.get("success")))
            text = f"{_row_text(row)}  (SR so far {sum(successes) / len(successes):.2f})"
            bar.update(task, completed=done, total=total, description=text)
            if not sys.stderr.isatty():
                print(f"[{done}/{total}] {text}", file=sys.stderr, flush=True)

        summary = run_suite(
            [Path(p) for p in args.paths],
            Path(args.out) if args.out else None,
            workers=args.workers,
            seeds=args.seeds,
            junit=Path(args.junit) if args.junit else None,
            overrides=args.overrides,
            record=not args.no_record,
            progress=progress,
            engine=args.engine,
            address=args.address,
            shared_out=args.shared_out,
        )
    print(Path(summary.out_dir, "summary.md").read_text())
    print(summary.headline())
    print(f"artefacts: {summary.out_dir}")
    return 0 if summary.all_expectations_met else 1


def _row_text(row: dict[str, Any]) -> str:
    from testbench.runner.suite.run import verdict

    reached = "reached the goal" if row.get("success") else "did not reach the goal"
    retried = f", retried after {row['retried']}" if row.get("retried") else ""
    return f"{row.get('scenario')} seed {row.get('seed')}: {verdict(row)} ({reached}{retried})"
