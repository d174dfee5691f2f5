"""`testbench generate OUT_DIR`: procedural buildings with written instructions, as scenarios."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

NAME = "generate"
HELP = "write procedural scenarios (buildings, routes, instructions), deterministic by seed"
ORDER = 35

PROGRESS_FROM_N = 20  # sets at least this large report progress on stderr


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from testbench.generate.options import SPLITS, STYLES

    parser.add_argument("out_dir", metavar="OUT_DIR", help="folder for the scenario files")
    parser.add_argument("--n", type=int, default=None,
                        help="how many scenarios (default 20; with --split, the split's size)")
    which = parser.add_mutually_exclusive_group()
    which.add_argument("--seed", type=int, default=None, help="the set's seed (default 1)")
    which.add_argument(
        "--split",
        choices=sorted(SPLITS),
        help="a named set of the dev/test protocol: "
        + "; ".join(f"{s.name} = --seed {s.seed} --n {s.n} ({s.purpose})"
                    for s in SPLITS.values()),
    )
    parser.add_argument("--rooms", default="2-8", metavar="MIN-MAX",
                        help="rooms per building, a hallway counting as one (default 2-8)")
    parser.add_argument("--style", choices=STYLES, default="mixed",
                        help="how instructions are written (default mixed: each scenario "
                        "draws one of the others)")
    parser.add_argument("--detector-preset", default=None, metavar="NAME",
                        help="write sensors.detector.preset NAME into every file (needs a "
                        "testbench whose format has sensors.detector)")


def run(args: argparse.Namespace) -> int:
    from testbench.generate.generator import generate_set
    from testbench.generate.options import (
        SPLITS,
        GenerateError,
        GenerateOptions,
        check_count,
        parse_rooms,
    )

    if args.split is not None:
        split = SPLITS[args.split]
        seed, n = split.seed, args.n if args.n is not None else split.n
    else:
        seed = args.seed if args.seed is not None else 1
        n = args.n if args.n is not None else 20
    check_count(n, seed)
    rooms_min, rooms_max = parse_rooms(args.rooms)
    if args.detector_preset is not None:
        _check_detector_preset(args.detector_preset)
    options = GenerateOptions(rooms_min, rooms_max, args.style, args.detector_preset)
    out = Path(args.out_dir)
    if out.exists() and not out.is_dir():
        raise GenerateError(f"{out}: exists and is not a folder")
    t0 = time.perf_counter()
    report = n >= PROGRESS_FROM_N

    def progress(done: int, total: int, g: Any) -> None:
        if report and (done % 10 == 0 or done == total):
            print(f"[{done}/{total}] {g.name}: {len(g.building.spaces)} rooms, "
                  f"{g.instruction.stages} stages, {time.perf_counter() - t0:.0f} s",
                  file=sys.stderr, flush=True)

    paths = generate_set(out, n, seed, options, progress)
    print(f"wrote {len(paths)} scenarios (seed {seed}) to {out}")
    return 0


def _check_detector_preset(name: str) -> None:
    """The preset must be one the scenario format knows; this format may not have the key."""
    from testbench.generate.options import GenerateError
    from testbench.scenario.models import Sensors

    if "detector" not in Sensors.model_fields:
        raise GenerateError(
            "--detector-preset: this testbench's scenario format has no sensors.detector "
            "yet; generate without it"
        )
    from pydantic import ValidationError

    from testbench.scenario.models import SimDetectorConfig

    try:
        SimDetectorConfig.model_validate({"preset": name})
    except ValidationError:
        known = SimDetectorConfig.model_json_schema()["properties"]["preset"].get("enum")
        hint = f"; one of {', '.join(known)}" if known else ""
        raise GenerateError(f"--detector-preset {name!r}: not a detector preset{hint}") from None
