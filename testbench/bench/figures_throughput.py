"""Throughput figures: episodes per core-hour, run as a suite worker runs them (one process).

episodes_per_core_hour: the library's first N scenarios (by file name; N=3 with --quick, else
6) run one after another in this process as `testbench run --no-record` runs them (their own
agent, GC-VLN in the library), CPU seconds of this process turned into episodes per core-hour.
episodes_per_core_hour_baseline: the same episodes run by the code of BASELINE_REF (the commit
before the CPU work on mapping; env TESTBENCH_THROUGHPUT_BASELINE names another git ref),
extracted with `git archive` into a temporary folder and run in one worker subprocess with its
PYTHONPATH there, episode by episode in turn with this process's, so both see the same
machine; that worker times each episode with its own CPU clock. throughput_speedup is the
ratio; throughput_baseline says which code it was (or why there is none: no git checkout).
episodes_per_core_hour_full_render: the same episodes rendering every camera frame in colour
whether read or not (RunConfig.full_render, how the camera worked before), also in turn.
The `_reference` figures are the same with the reference agent (it reads no camera frames).
throughput_results_equal: every run gave the same result.json every way, timing fields aside.
`python -m testbench.bench.figures_throughput [--quick]` prints the figures.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tarfile
import tempfile
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

REPO_ROOT = Path(__file__).resolve().parents[2]
LIBRARY = REPO_ROOT / "scenarios"
QUICK_SCENARIOS = 3
FULL_SCENARIOS = 6
SECONDS_PER_HOUR = 3600.0
TIMING_KEYS = frozenset(
    {"wall_time_s", "planning_ms_median", "planning_ms_p95", "sim_rtf", "out_dir"}
)
# the code before the CPU work on mapping and simulation: what the speed-up is measured against
BASELINE_REF = "e306bdc2786fc77762a31c21235436854ed54d5c"
BASELINE_ENV = "TESTBENCH_THROUGHPUT_BASELINE"
GIT_TIMEOUT_S = 120.0
EPISODE_TIMEOUT_S = 1800.0

# The baseline worker: runs in the baseline code's tree, so it uses only the API that code has
# (load_scenario, RunConfig, run_scenario). One JSON request per line on stdin, one reply per
# line on the channel (the original stdout; anything the code prints goes to stderr).
_WORKER = """
import json, os, sys, time
from pathlib import Path
channel = os.fdopen(os.dup(1), "w")
os.dup2(2, 1)
import testbench.report.topdown
from testbench.runner.api import run_scenario
from testbench.runner.episode.run import RunConfig
from testbench.scenario import load_scenario
for line in sys.stdin:
    job = json.loads(line)
    scenario = load_scenario(Path(job["path"]), job["overrides"])
    cpu0 = time.process_time()
    result = run_scenario(scenario, RunConfig(), Path(job["out"]), record=False)
    cpu_s = time.process_time() - cpu0
    channel.write(json.dumps({"row": result.to_json_dict(), "cpu_s": cpu_s}) + "\\n")
    channel.flush()
"""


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


class BaselineWorker:
    """A subprocess running the baseline code's episodes one at a time (see _WORKER)."""

    def __init__(self, code_dir: Path) -> None:
        env = dict(os.environ, PYTHONPATH=str(code_dir))
        self._proc = subprocess.Popen(
            [sys.executable, "-c", _WORKER],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            env=env,
            cwd=str(code_dir),
            text=True,
        )

    def run(self, path: Path, overrides: Sequence[str], out: Path) -> tuple[Any, float]:
        """One unrecorded episode of the baseline code: its result.json dict and CPU seconds."""
        assert self._proc.stdin is not None and self._proc.stdout is not None
        job = {"path": str(path.resolve()), "overrides": list(overrides), "out": str(out)}
        self._proc.stdin.write(json.dumps(job) + "\n")
        self._proc.stdin.flush()
        line = self._proc.stdout.readline()
        if not line:
            raise RuntimeError(f"the baseline worker stopped (exit {self._proc.wait()})")
        reply = json.loads(line)
        return reply["row"], float(reply["cpu_s"])

    def close(self) -> None:
        if self._proc.stdin is not None:
            self._proc.stdin.close()
        try:
            self._proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self._proc.kill()
            self._proc.wait()


@contextmanager
def baseline_code(ref: str) -> Iterator[Path]:
    """The tree of git ref `ref` of this checkout, extracted into a temporary folder.

    RuntimeError when there is no git, no checkout or no such ref."""
    with tempfile.TemporaryDirectory(prefix="testbench-baseline-") as tmp:
        archive = Path(tmp) / "code.tar"
        try:
            subprocess.run(
                ["git", "-C", str(REPO_ROOT), "archive", "--format=tar", "-o", str(archive), ref],
                check=True,
                capture_output=True,
                timeout=GIT_TIMEOUT_S,
            )
        except (OSError, subprocess.SubprocessError) as exc:
            detail = getattr(exc, "stderr", b"") or b""
            raise RuntimeError(
                f"cannot extract {ref} with git archive: {detail.decode().strip() or exc}"
            ) from exc
        code = Path(tmp) / "code"
        with tarfile.open(archive) as tar:
            tar.extractall(code, filter="data")
        yield code


def _comparable(row: dict[str, Any]) -> dict[str, Any]:
    return {key: v for key, v in row.items() if key not in TIMING_KEYS}


def compare(
    paths: Sequence[Path],
    overrides: Sequence[str] = (),
    baseline: BaselineWorker | None = None,
) -> dict[str, Any]:
    """Each episode every way (lean, full render, and the baseline code when given), in turn:
    CPU seconds of each way and whether they all agree."""
    import testbench.report.topdown  # noqa: F401  (its import is paid once, not by one side)

    ways = ["lean", "full_render"] + (["baseline"] if baseline is not None else [])
    cpu = dict.fromkeys(ways, 0.0)
    equal = True
    with tempfile.TemporaryDirectory(prefix="testbench-throughput-") as tmp:
        for k, path in enumerate(paths):
            rows = {}
            order = ways[k % len(ways) :] + ways[: k % len(ways)]  # each way goes first in turn
            for way in order:
                out = Path(tmp) / f"{k}-{way}"
                if way == "baseline":
                    assert baseline is not None
                    row, cpu_s = baseline.run(path, overrides, out)
                else:
                    row, cpu_s = run_once(path, overrides, way == "full_render", out)
                cpu[way] += cpu_s
                rows[way] = _comparable(row)
            equal = equal and all(r == rows["lean"] for r in rows.values())
    figures: dict[str, Any] = {
        "episodes": len(paths),
        "cpu_s": cpu["lean"],
        "cpu_s_full_render": cpu["full_render"],
        "equal": equal,
    }
    if baseline is not None:
        figures["cpu_s_baseline"] = cpu["baseline"]
    return figures


def library_head(n: int) -> list[Path]:
    return sorted(LIBRARY.glob("*.yaml"))[:n]


def _measure_with(paths: Sequence[Path], baseline: BaselineWorker | None) -> dict[str, Any]:
    own = compare(paths, baseline=baseline)
    reference = compare(paths, ["agent.kind=reference"], baseline=baseline)
    out: dict[str, Any] = {"throughput_episodes": own["episodes"]}
    for suffix, figures in (("", own), ("_reference", reference)):
        n = figures["episodes"]
        eph = episodes_per_core_hour(n, figures["cpu_s"])
        out[f"episodes_per_core_hour{suffix}"] = round(eph)
        out[f"episodes_per_core_hour{suffix}_full_render"] = round(
            episodes_per_core_hour(n, figures["cpu_s_full_render"])
        )
        if "cpu_s_baseline" in figures:
            base = episodes_per_core_hour(n, figures["cpu_s_baseline"])
            out[f"episodes_per_core_hour{suffix}_baseline"] = round(base)
            out[f"throughput_speedup{suffix}"] = round(eph / base, 2) if base > 0 else 0.0
    out["throughput_results_equal"] = bool(own["equal"] and reference["equal"])
    return out


def measure(quick: bool) -> dict[str, Any]:
    paths = library_head(QUICK_SCENARIOS if quick else FULL_SCENARIOS)
    ref = os.environ.get(BASELINE_ENV, BASELINE_REF)
    try:
        with baseline_code(ref) as code:
            worker = BaselineWorker(code)
            try:
                out = _measure_with(paths, worker)
            finally:
                worker.close()
        out["throughput_baseline"] = ref
    except RuntimeError as exc:  # no baseline to compare with: the figures of this code alone
        out = _measure_with(paths, None)
        out["throughput_baseline"] = f"none: {exc}"
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("--quick", action="store_true", help=f"{QUICK_SCENARIOS} scenarios")
    args = parser.parse_args(argv)
    print(json.dumps(measure(args.quick), sort_keys=True))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
