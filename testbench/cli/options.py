"""Options that several subcommands take, defined once so they cannot drift apart."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_set_option(parser: argparse.ArgumentParser, help_text: str) -> None:
    """`--set KEY=VALUE` (repeatable) into args.overrides: dotted paths into the scenario."""
    parser.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help=help_text,
    )


def add_recording_argument(parser: argparse.ArgumentParser) -> None:
    """The RUN.mcap positional (`replay`, `export`) into args.recording (a Path)."""
    parser.add_argument(
        "recording", metavar="RUN.mcap", type=Path, help="a recording of testbench run"
    )


def add_engine_options(parser: argparse.ArgumentParser) -> None:
    """--engine local|ray, --address ADDR, --shared-out (`suite` and `sweep`)."""
    parser.add_argument(
        "--engine",
        choices=("local", "ray"),
        default="local",
        help="local: worker processes on this machine (default); ray: a local Ray instance "
        "with --workers CPUs, or the cluster at --address (pip install 'gcvln-testbench[ray]')",
    )
    parser.add_argument(
        "--address",
        metavar="ADDR",
        help="with --engine ray: join this cluster (auto, or ray://host:port) instead of "
        "starting a local instance; the cluster's CPUs then set the parallelism",
    )
    parser.add_argument(
        "--shared-out",
        action="store_true",
        help="with --engine ray: --out is on storage every node sees, workers write into it "
        "directly (default: each run's folder is sent back to this machine)",
    )


__all__ = ["add_engine_options", "add_recording_argument", "add_set_option"]
