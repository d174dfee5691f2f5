"""`testbench replay RUN.mcap [--out DIR]`: recompute a run's metrics and redraw its picture."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from testbench.cli.options import add_recording_argument

NAME = "replay"
HELP = "recompute the metrics and redraw the top-down picture from a run.mcap recording"
ORDER = 40


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_recording_argument(parser)
    parser.add_argument(
        "--out",
        metavar="DIR",
        type=Path,
        default=None,
        help=(
            "where to write result.json and topdown.png (default: replay/ in the recording's"
            " folder, so the run's own files are kept)"
        ),
    )


def run(args: argparse.Namespace) -> int:
    from testbench.runner.evaluation.metrics import METRIC_KEYS
    from testbench.runner.recording.replay import replay

    output = replay(args.recording, args.out)
    result = output.result
    recorded = output.recording.result or {}
    keys = ("scenario", "seed", "agent", "stop_reason", *METRIC_KEYS, "sim_time_s")
    rows = [(key, result.get(key)) for key in keys]
    width = max(len(k) for k, _ in rows)
    print(f"{'metric':<{width}}  {'replayed':>10}  {'recorded':>10}")
    for key, value in rows:
        print(f"{key:<{width}}  {_show(value):>10}  {_show(recorded.get(key, '')):>10}")
    if not output.recording.complete:
        print("note: the recording ends early (the run did not finish writing it)")
    if output.differences:
        print("differs from the recorded result: " + ", ".join(output.differences))
    print(f"wrote {output.result_path} and {output.topdown_path}")
    return 0


def _show(value: object) -> str:
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.3f}" if math.isfinite(value) else "inf"
    return str(value)
