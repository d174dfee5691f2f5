"""The scenario suite: every scenario (x seeds) on an engine, summary.json/.md and JUnit.

Each run writes its own artefacts under OUT/<scenario>-seed<N>/; a run that crashes is reported
as an error for that run and never stops the others. An engine (suite.engines: local worker
processes or Ray) only submits jobs and yields (index, row) as runs finish; everything after
that (progress, summary, JUnit) is one path whatever ran the jobs.
"""

from __future__ import annotations

import contextlib
import json
import logging
import math
import time
import traceback
import xml.etree.ElementTree as ET
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from testbench.errors import BadInputError, ScenarioError
from testbench.runner.evaluation.failure import describe_failure, failure, failure_counts

if TYPE_CHECKING:
    from testbench.runner.suite.engines import Engine

log = logging.getLogger(__name__)

SUMMARY_METRICS = ("sr", "spl", "ne", "osr", "ndtw", "sdtw")


@dataclass(frozen=True)
class SuiteJob:
    """One run: a scenario file with its overrides and seed, into its own folder.

    `source_text` is the file's text as read when the suite was planned, so a worker on another
    machine needs the package only, not the scenario files."""

    path: str
    name: str
    seed: int
    overrides: tuple[str, ...]
    out_dir: str
    record: bool
    source_text: str = ""

    @property
    def label(self) -> str:
        return f"{self.name} seed {self.seed}"


@dataclass
class Summary:
    """What summary.json holds; `runs` are result.json rows (plus `error` for crashed runs)."""

    scenarios: int
    sr: float
    spl: float
    ne: float
    osr: float
    ndtw: float
    sdtw: float
    runs: list[dict[str, Any]] = field(default_factory=list)
    wall_time_s: float = 0.0
    out_dir: str = ""
    engine: str = "local"
    # the same means over the runs whose scenario expects success (`expect: {success: true}`)
    expecting_success: dict[str, Any] = field(default_factory=dict)

    @property
    def all_expectations_met(self) -> bool:
        return all(r.get("expect_met", False) and not r.get("error") for r in self.runs)

    def to_json_dict(self) -> dict[str, Any]:
        return {
            "scenarios": self.scenarios,
            **{k: _finite(getattr(self, k)) for k in SUMMARY_METRICS},
            "run_count": len(self.runs),
            "expectations_met": sum(
                1 for r in self.runs if r.get("expect_met") and not r.get("error")
            ),
            "expecting_success": self.expecting_success,
            "wall_time_s": self.wall_time_s,
            "engine": self.engine,
            "retried": [_run_ref(r, "retried") for r in self.runs if r.get("retried")],
            "errors": [_run_ref(r, "expect_failures") for r in self.runs if r.get("error")],
            "failures_by_cause": failure_counts(self.runs),
            "runs": self.runs,
        }

    def headline(self) -> str:
        """One line: SR and SPL over every run, and over the runs expecting success."""
        line = f"SR {self.sr:.2f}, SPL {self.spl:.2f} over all {len(self.runs)} runs"
        sub = self.expecting_success
        if sub.get("runs") and sub["runs"] != len(self.runs):
            line += (
                f"; SR {_fmt(sub.get('sr'))}, SPL {_fmt(sub.get('spl'))} over the {sub['runs']}"
                " runs whose scenario expects success"
            )
        return line


def expects_success(row: dict[str, Any]) -> bool:
    """Whether the run's scenario says `expect: {success: true}`."""
    expect = row.get("expect") or {}
    return bool(expect.get("success") is True)


def has_expectation(row: dict[str, Any]) -> bool:
    return bool(row.get("expect"))


def verdict(row: dict[str, Any]) -> str:
    """pass, FAIL (its expectation did not hold), error, or `reported (no expect)`."""
    if row.get("error"):
        return "error"
    if not has_expectation(row) and "expect" in row:
        return "reported (no expect)"
    return "pass" if row.get("expect_met") else "FAIL"


def expand_paths(paths: Sequence[Path]) -> list[Path]:
    """Files as given; folders contribute their *.yaml files, sorted by name."""
    out: list[Path] = []
    for p in paths:
        if p.is_dir():
            out.extend(sorted(p.glob("*.yaml")))
        elif p.exists():
            out.append(p)
        else:
            raise BadInputError(f"{p}: no such file or folder")
    if not out:
        raise BadInputError("no scenario files found in " + ", ".join(str(p) for p in paths))
    return out


def plan_jobs(
    files: Sequence[Path], out_dir: Path, seeds: int, overrides: Sequence[str], record: bool
) -> list[SuiteJob]:
    """Validate every file first (nothing runs if one is bad), then one job per seed."""
    from testbench.scenario import load_scenario

    if seeds < 1:
        raise BadInputError(f"--seeds must be at least 1, got {seeds}")
    problems: list[str] = []
    jobs: list[SuiteJob] = []
    for path in files:
        try:
            scenario = load_scenario(path, overrides)
        except ScenarioError as exc:
            problems.append(str(exc))
            continue
        text = path.read_text(encoding="utf-8")
        for k in range(seeds):
            seed = scenario.seed + k
            jobs.append(
                SuiteJob(
                    str(path),
                    scenario.name,
                    seed,
                    tuple(overrides),
                    str(out_dir / f"{scenario.name}-seed{seed}"),
                    record,
                    text,
                )
            )
    if problems:
        raise ScenarioError("\n".join(problems))
    names = [j.name for j in jobs]
    duplicates = sorted({n for n in names if names.count(n) > seeds})
    if duplicates:
        raise BadInputError(f"two scenario files share the name: {', '.join(duplicates)}")
    return jobs


def run_job(job: SuiteJob) -> dict[str, Any]:
    """Run one job (in a worker process); never raises: a crash becomes an `error` row."""
    logging.basicConfig(level=logging.WARNING)
    from testbench.runner.episode.run import RunConfig
    from testbench.runner.one_run import run_scenario
    from testbench.scenario.loader import parse_scenario

    try:
        text = job.source_text or Path(job.path).read_text(encoding="utf-8")
        # files the scenario names by relative path (world.map) are found beside it, as
        # load_scenario finds them (on a cluster: where the driver had the file)
        scenario = parse_scenario(text, job.path, job.overrides, base_dir=Path(job.path).parent)
        scenario._source_path = Path(job.path)  # as load_scenario does: results name the file
        result = run_scenario(
            scenario,
            RunConfig(seed=job.seed),
            Path(job.out_dir),
            record=job.record,
            source_text=text,
            overrides=job.overrides,
        )
        row = result.to_json_dict()
        row["expect"] = (
            scenario.expect.model_dump(exclude_none=True) if scenario.expect is not None else {}
        )
        return row
    except Exception as exc:  # one broken run must not stop the suite
        from testbench.errors import TestbenchError

        # input the run refused (exit 2 from `testbench run`) is not a crash of the software
        how = "run refused" if isinstance(exc, TestbenchError) else "run crashed"
        return error_row(job, f"{how}: {type(exc).__name__}: {exc}", traceback.format_exc(limit=8))


def error_row(job: SuiteJob, reason: str, detail: str = "") -> dict[str, Any]:
    """The row of a run that produced no result (it crashed, or its worker died)."""
    return {
        "scenario": job.name,
        "seed": job.seed,
        "scenario_file": job.path,
        "out_dir": job.out_dir,
        "expect_met": False,
        "expect_failures": [reason],
        "error": detail or reason,
        "failure": failure("fault"),  # no result: the run itself failed
    }


def run_suite(
    paths: Sequence[Path],
    out_dir: Path | None = None,
    workers: int = 1,
    seeds: int = 1,
    junit: Path | None = None,
    overrides: Sequence[str] = (),
    record: bool = True,
    progress: Callable[[int, int, dict[str, Any]], None] | None = None,
    engine: str | Engine = "local",
    address: str | None = None,
    shared_out: bool = False,
) -> Summary:
    """Run every scenario x seed; write OUT/summary.json, OUT/summary.md and the JUnit file.

    `engine` is "local" (worker processes here), "ray" (a local Ray instance with `workers`
    CPUs, or the cluster at `address`), or an Engine; `shared_out`: Ray workers write into OUT
    directly (it is on storage every node sees) instead of sending each run's folder back."""
    from testbench.runner.one_run import default_out_dir
    from testbench.runner.suite.engines import make_engine

    files = expand_paths(list(paths))
    runner = (
        make_engine(engine, workers, address=address, shared_out=shared_out)
        if isinstance(engine, str)
        else engine
    )
    out = out_dir or default_out_dir("suite")
    if shared_out:
        out = out.resolve()  # the same path on every node
    jobs = plan_jobs(files, out, seeds, overrides, record)
    runner.start()
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    rows: list[dict[str, Any] | None] = [None] * len(jobs)
    # closed at once when the caller stops reading (Ctrl-C): the engine cancels what is left
    with contextlib.closing(runner.run(jobs)) as stream:
        for done, (i, row) in enumerate(stream, start=1):
            rows[i] = row
            if progress:
                progress(done, len(jobs), row)
    runs = [r for r in rows if r is not None]
    return write_suite(runs, out, time.perf_counter() - t0, runner.name, junit)


def write_suite(
    runs: list[dict[str, Any]],
    out: Path,
    wall_time_s: float,
    engine: str = "local",
    junit: Path | None = None,
) -> Summary:
    """The summary of finished runs, written as OUT/summary.json, OUT/summary.md (and JUnit)."""
    summary = summarise(runs, wall_time_s)
    summary.out_dir = str(out)
    summary.engine = engine
    out.mkdir(parents=True, exist_ok=True)
    (out / "summary.json").write_text(json.dumps(summary.to_json_dict(), indent=2) + "\n")
    (out / "summary.md").write_text(summary_markdown(summary))
    if junit is not None:
        write_junit(summary, junit)
    return summary


def summarise(runs: list[dict[str, Any]], wall_time_s: float = 0.0) -> Summary:
    """Means over runs (rates as fractions); NE over runs that ended somewhere reachable;
    `expecting_success` the same over the runs whose scenario expects success."""
    summary = _means(runs, wall_time_s)
    expecting = [r for r in runs if expects_success(r)]
    sub = _means(expecting)
    summary.expecting_success = {
        "runs": len(expecting),
        "scenarios": sub.scenarios,
        **{k: _finite(getattr(sub, k)) for k in SUMMARY_METRICS},
    }
    return summary


def _means(runs: list[dict[str, Any]], wall_time_s: float = 0.0) -> Summary:
    ok = [r for r in runs if not r.get("error")]

    def mean(key: str, rows: list[dict[str, Any]]) -> float:
        values = [float(r[key]) for r in rows if r.get(key) is not None]
        values = [v for v in values if math.isfinite(v)]
        return sum(values) / len(values) if values else math.nan

    def rate(key: str) -> float:
        return sum(1.0 for r in runs if r.get(key)) / len(runs) if runs else math.nan

    return Summary(
        scenarios=len({r.get("scenario") for r in runs}),
        sr=rate("success"),
        spl=sum(float(r.get("spl") or 0.0) for r in runs) / len(runs) if runs else math.nan,
        ne=mean("ne", ok),
        osr=rate("osr"),
        ndtw=mean("ndtw", ok),
        sdtw=sum(float(r.get("sdtw") or 0.0) for r in runs) / len(runs) if runs else math.nan,
        runs=runs,
        wall_time_s=wall_time_s,
    )


def summary_markdown(summary: Summary) -> str:
    lines = [
        "# Scenario suite",
        "",
        f"{len(summary.runs)} runs of {summary.scenarios} scenarios in "
        f"{summary.wall_time_s:.0f} s: SR {summary.sr:.2f}, SPL {summary.spl:.2f}, "
        f"NE {summary.ne:.2f} m, OSR {summary.osr:.2f}, nDTW {summary.ndtw:.2f}, "
        f"SDTW {summary.sdtw:.2f}.",
        "",
        *_failure_lines(summary),
        *_expecting_lines(summary),
        *_engine_lines(summary),
        "| scenario | seed | agent | success | NE (m) | SPL | nDTW | collisions | stop | "
        "failure | expectation |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for r in summary.runs:
        outcome = verdict(r)
        if outcome == "error":
            text = "ERROR: " + "; ".join(r.get("expect_failures", []))
        elif outcome == "FAIL":
            text = "FAILED: " + "; ".join(r.get("expect_failures", []))
        else:
            text = "met" if outcome == "pass" else outcome
        ne = r.get("ne")
        lines.append(
            f"| {r.get('scenario')} | {r.get('seed')} | {r.get('agent', '')} | "
            f"{'yes' if r.get('success') else 'no'} | "
            f"{'-' if ne is None else f'{float(ne):.2f}'} | {float(r.get('spl') or 0):.2f} | "
            f"{float(r.get('ndtw') or 0):.2f} | {r.get('collisions', '-')} | "
            f"{r.get('stop_reason', '-')} | {describe_failure(r.get('failure'))} | {text} |"
        )
    return "\n".join(lines) + "\n"


def _failure_lines(summary: Summary) -> list[str]:
    """The "failures by cause" table (nothing when no run failed)."""
    counts = failure_counts(summary.runs)
    if not counts:
        return []
    rows = [f"| {cause} | {n} |" for cause, n in counts.items()]
    return ["Failures by cause:", "", "| cause | runs |", "| --- | --- |", *rows, ""]


def _expecting_lines(summary: Summary) -> list[str]:
    sub = summary.expecting_success
    if not sub.get("runs") or sub["runs"] == len(summary.runs):
        return []
    unexpected = len(summary.runs) - sub["runs"]
    return [
        f"Over the {sub['runs']} runs whose scenario expects success: SR {_fmt(sub.get('sr'))}, "
        f"SPL {_fmt(sub.get('spl'))}, NE {_fmt(sub.get('ne'))} m, OSR {_fmt(sub.get('osr'))} "
        f"(the other {unexpected} expect something else or nothing).",
        "",
    ]


def _engine_lines(summary: Summary) -> list[str]:
    """Which runs were retried after their worker died, and which produced no result."""
    lines = []
    retried = [r for r in summary.runs if r.get("retried")]
    if retried:
        listed = "; ".join(f"{_run_name(r)} ({r['retried']})" for r in retried)
        lines.append(f"Retried once after their worker died: {listed}.")
    errors = [r for r in summary.runs if r.get("error")]
    if errors:
        listed = "; ".join(
            f"{_run_name(r)} ({'; '.join(r.get('expect_failures', []))})" for r in errors
        )
        lines.append(f"No result (errors): {listed}.")
    return [*lines, ""] if lines else []


def write_junit(summary: Summary, path: Path) -> None:
    """One test case per run; failure = its expectation not met (with the reason); a failed run
    whose scenario has no expectation is skipped (reported, with its metrics), never a pass."""
    outcomes = [verdict(r) for r in summary.runs]
    reported = [
        o == "reported (no expect)" and not r.get("success")
        for o, r in zip(outcomes, summary.runs, strict=True)
    ]
    suite = ET.Element(
        "testsuite",
        name="testbench scenarios",
        tests=str(len(summary.runs)),
        failures=str(outcomes.count("FAIL")),
        errors=str(outcomes.count("error")),
        skipped=str(sum(reported)),
        time=f"{summary.wall_time_s:.3f}",
    )
    for r, outcome, skip in zip(summary.runs, outcomes, reported, strict=True):
        case = ET.SubElement(
            suite,
            "testcase",
            classname=f"scenarios.{r.get('scenario')}",
            name=f"{r.get('scenario')}[seed={r.get('seed')}]",
            time=f"{float(r.get('wall_time_s') or 0.0):.3f}",
        )
        reasons = "; ".join(r.get("expect_failures", []))
        metrics = json.dumps({k: r.get(k) for k in ("success", "ne", "spl", "stop_reason")})
        if outcome == "error":
            node = ET.SubElement(case, "error", message=reasons)
            node.text = str(r.get("error"))
        elif outcome == "FAIL":
            node = ET.SubElement(case, "failure", message=reasons)
            node.text = metrics
        elif skip:
            node = ET.SubElement(
                case, "skipped", message=f"no expectation; did not reach the goal: {metrics}"
            )
        ET.SubElement(case, "system-out").text = (
            f"success={r.get('success')} ne={r.get('ne')} spl={r.get('spl')} "
            f"stop_reason={r.get('stop_reason')} out_dir={r.get('out_dir')}"
        )
    path.parent.mkdir(parents=True, exist_ok=True)
    ET.ElementTree(suite).write(path, encoding="utf-8", xml_declaration=True)


def _run_name(row: dict[str, Any]) -> str:
    return f"{row.get('scenario')} seed {row.get('seed')}"


def _run_ref(row: dict[str, Any], why_key: str) -> dict[str, Any]:
    why = row.get(why_key)
    return {
        "scenario": row.get("scenario"),
        "seed": row.get("seed"),
        "why": "; ".join(why) if isinstance(why, list) else why,
    }


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None


def _fmt(value: float | None) -> str:
    return "-" if value is None or not math.isfinite(value) else f"{value:.2f}"
