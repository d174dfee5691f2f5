"""Throughput figures: episodes per core-hour, run as a suite worker runs them (one process).

episodes_per_core_hour: the library's first N scenarios (by file name; N=3 with --quick, else
6) run one after another in this process as `testbench run --no-record` runs them (their own
agent, GC-VLN in the library), CPU seconds of this process turned into episodes per core-hour.
episodes_per_core_hour_full_render: the same episodes rendering every camera frame in colour
whether read or not (RunConfig.full_render, how the camera worked before), alternated with
the first run by run so both see the same machine. The `_reference` pair is the same with
the reference agent (it reads no camera frames). throughput_results_equal: every run gave the
same result.json both ways, timing fields aside.
`python -m testbench.bench.figures_throughput [--quick]` prints the figures.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

LIBRARY = Path(__file__).resolve().parents[2] / "scenarios"
QUICK_SCENARIOS = 3
FULL_SCENARIOS = 6
SECONDS_PER_HOUR = 3600.0
TIMING_KEYS = frozenset(
    {"wall_time_s", "planning_ms_median", "planning_ms_p95", "sim_rtf", "out_dir"}
)


def episodes_per_core_hour(episodes: int, cpu_s: float) -> float:
    """Episodes one core finishes in an hour at `cpu_s` CPU seconds for `episodes`."""
    return episodes * SECONDS_PER_HOUR / cpu_s if cpu_s > 0 else 0.0


def run_once(
    path: Path, overrides: Sequence[str], full_render: bool, out: Path
) -> tuple[Any, float]:
    """One unrecorded episode in this process: its result.json dict and the CPU seconds."""
    from testbench.runner.api import run_scenario
    from testbench.runner.episode.run import RunConfig
    from testbench.scenario import load_scenario

    scenario = load_scenario(path, overrides)
    cpu0 = time.process_time()
    result = run_scenario(scenario, RunConfig(full_render=full_render), out, record=False)
    return result.to_json_dict(), time.process_time() - cpu0


def compare(paths: Sequence[Path], overrides: Sequence[str] = ()) -> dict[str, Any]:
    """Each episode both ways, alternating: CPU seconds of each way and whether they agree."""
    import testbench.report.topdown  # noqa: F401  (its import is paid once, not by one side)

    cpu = {True: 0.0, False: 0.0}
    equal = True
    with tempfile.TemporaryDirectory(prefix="testbench-throughput-") as tmp:
        for k, path in enumerate(paths):
            rows = {}
            for full in (True, False) if k % 2 == 0 else (False, True):
                row, cpu_s = run_once(path, overrides, full, Path(tmp) / f"{k}-{full}")
                cpu[full] += cpu_s
                rows[full] = {key: v for key, v in row.items() if key not in TIMING_KEYS}
            equal = equal and rows[True] == rows[False]
    return {
        "episodes": len(paths),
        "cpu_s": cpu[False],
        "cpu_s_full_render": cpu[True],
        "equal": equal,
    }


def library_head(n: int) -> list[Path]:
    return sorted(LIBRARY.glob("*.yaml"))[:n]


def measure(quick: bool) -> dict[str, Any]:
    paths = library_head(QUICK_SCENARIOS if quick else FULL_SCENARIOS)
    own = compare(paths)
    reference = compare(paths, ["agent.kind=reference"])
    out: dict[str, Any] = {"throughput_episodes": own["episodes"]}
    for suffix, figures in (("", own), ("_reference", reference)):
        n = figures["episodes"]
        out[f"episodes_per_core_hour{suffix}"] = round(episodes_per_core_hour(n, figures["cpu_s"]))
        out[f"episodes_per_core_hour{suffix}_full_render"] = round(
            episodes_per_core_hour(n, figures["cpu_s_full_render"])
        )
    out["throughput_results_equal"] = bool(own["equal"] and reference["equal"])
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("--quick", action="store_true", help=f"{QUICK_SCENARIOS} scenarios")
    args = parser.parse_args(argv)
    print(json.dumps(measure(args.quick), sort_keys=True))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
