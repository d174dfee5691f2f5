"""Where GC-VLN stands between the naive and the ideal: the library under every agent kind.

reference drives the reference path (the upper bound); landmark drives to the nearest instance
of the last object named (a naive baseline); gcvln is the method. Prints one table row per
agent (SR, OSR, SPL, NE, nDTW over scenarios x seeds) and GC-VLN's SR margin over landmark.

  .venv/bin/python benchmarks/baselines_report.py --seeds 1 --workers 2
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

KINDS = ("reference", "landmark", "gcvln")


def main(argv: Sequence[str] | None = None) -> int:
    from testbench.runner.suite.run import run_suite

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=1)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--scenarios", type=Path, default=REPO / "scenarios")
    parser.add_argument("--out", type=Path, default=REPO / "runs" / "baselines")
    parser.add_argument("--kinds", nargs="*", default=list(KINDS))
    args = parser.parse_args(argv)
    rows = {}
    for kind in args.kinds:
        t0 = time.perf_counter()
        summary = run_suite(
            [args.scenarios],
            args.out / kind,
            workers=args.workers,
            seeds=args.seeds,
            overrides=[f"agent.kind={kind}"],
            record=False,
        )
        rows[kind] = summary
        print(f"  {kind}: SR {summary.sr:.2f} in {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    print(f"{'agent':<10} {'runs':>5} {'SR':>6} {'OSR':>6} {'SPL':>6} {'NE (m)':>8} {'nDTW':>6}")
    for kind, s in rows.items():
        print(
            f"{kind:<10} {len(s.runs):>5} {s.sr:>6.2f} {s.osr:>6.2f} {s.spl:>6.2f} "
            f"{s.ne:>8.2f} {s.ndtw:>6.2f}"
        )
    if "gcvln" in rows and "landmark" in rows:
        margin = rows["gcvln"].sr - rows["landmark"].sr
        print(f"\nGC-VLN SR - landmark SR = {margin:+.2f} (target >= +0.20)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
