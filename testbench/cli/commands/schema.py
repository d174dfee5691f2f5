"""`testbench schema`: the JSON Schema of scenario format testbench/v1."""

from __future__ import annotations

import argparse
import json

NAME = "schema"
HELP = "print the JSON Schema of the scenario format testbench/v1"
ORDER = 31


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--indent", type=int, default=2, help="JSON indentation (default 2)")


def run(args: argparse.Namespace) -> int:
    from testbench.scenario.schema import scenario_json_schema

    print(json.dumps(scenario_json_schema(), indent=args.indent or None))
    return 0
