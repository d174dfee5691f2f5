"""`testbench bench`: performance figures as one flat JSON object."""

from __future__ import annotations

import argparse
import json
import sys

NAME = "bench"
HELP = "measure performance figures (solver, mapping, planning, decomposer, simulation)"
ORDER = 90


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--quick", action="store_true", help="fewer repetitions, for a fast look")
    parser.add_argument("--json", action="store_true", help="print one flat JSON object only")
    parser.add_argument(
        "--only",
        action="append",
        default=None,
        metavar="GROUP",
        help="run only this figure group (repeatable; an unknown name is exit 2); groups: "
        + ", ".join(_group_names()),
    )


def _group_names() -> list[str]:
    from testbench.bench import group_names

    return group_names()


def run(args: argparse.Namespace) -> int:
    from testbench.bench import measure_all

    def progress(name: str) -> None:
        if not args.json:
            print(f"measuring {name} ...", file=sys.stderr, flush=True)

    figures = measure_all(quick=args.quick, only=args.only, progress=progress)
    if args.json:
        print(json.dumps(figures, sort_keys=True))
    else:
        width = max((len(k) for k in figures), default=10)
        for key in sorted(figures):
            print(f"{key:<{width}}  {figures[key]}")
    return 0
