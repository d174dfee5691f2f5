"""`testbench validate FILE...`: check scenario files against format testbench/v1.

Errors and warnings go to stderr as `FILE:LINE: ...`; `FILE: ok` to stdout for each usable
file, warnings or not. Exit 2 if any file has an error.
"""

from __future__ import annotations

import argparse
import sys

from testbench.cli.options import add_set_option

NAME = "validate"
HELP = "check scenario files (format testbench/v1); exit 2 if any is bad"
ORDER = 30


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("files", nargs="+", metavar="FILE", help="scenario YAML files")
    add_set_option(parser, "override a key before checking, e.g. goal.radius=3 (repeatable)")


def run(args: argparse.Namespace) -> int:
    from testbench.errors import ScenarioError
    from testbench.scenario import load_scenario

    bad = 0
    for path in args.files:
        try:
            scenario = load_scenario(path, args.overrides)
        except ScenarioError as exc:
            bad += 1
            print(str(exc), file=sys.stderr)
        else:
            for warning in scenario.warnings:
                print(warning, file=sys.stderr)
            print(f"{path}: ok")
    return 2 if bad else 0
