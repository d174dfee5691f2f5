"""`testbench hal list`: every HAL backend and whether it can be used here."""

from __future__ import annotations

import argparse
import json

NAME = "hal"
HELP = "hardware abstraction layer tools (hal list: backends and whether they work here)"
ORDER = 62


def add_arguments(parser: argparse.ArgumentParser) -> None:
    sub = parser.add_subparsers(dest="hal_command", metavar="ACTION", required=True)
    listing = sub.add_parser("list", help="every backend and whether it can be used here")
    listing.add_argument("--json", action="store_true", help="one JSON object per backend")


def run(args: argparse.Namespace) -> int:
    from testbench.hal.registry import BACKENDS, availability

    rows = []
    for backend in BACKENDS:
        ok, detail = availability(backend)
        rows.append({"role": backend.role, "kind": backend.kind, "available": ok, "detail": detail})
    if args.json:
        for row in rows:
            print(json.dumps(row))
        return 0
    print(f"{'ROLE':<9} {'KIND':<12} {'USABLE':<7} DETAIL")
    for row in rows:
        usable = "yes" if row["available"] else "no"
        print(f"{row['role']:<9} {row['kind']:<12} {usable:<7} {row['detail']}")
    return 0
