"""`--engine ray`: the same runs as the local engine, a worker that dies, Ctrl-C.

One local Ray instance (2 CPUs, a small object store) serves the whole module; the engine uses
an instance that is already running and leaves it running.
"""

from __future__ import annotations

import functools
import json
import os
import sys
import time
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from testbench.cli import main
from testbench.runner.suite.engines import make_engine
from testbench.runner.suite.run import SuiteJob, run_suite
from tests.conftest import SCENARIOS_DIR
from tests.runner.dying_job import dying_job

ray = pytest.importorskip("ray")
pytestmark = [pytest.mark.slow, pytest.mark.timeout(300)]

FAST = [SCENARIOS_DIR / f"{name}.yaml" for name in ("hall", "corridor", "office")]
SHORT = ("limits.time_s=4",)  # a few simulated seconds: the runs differ and stay cheap
TIMING_KEYS = {"wall_time_s", "planning_ms_median", "planning_ms_p95", "sim_rtf", "out_dir"}


@pytest.fixture(scope="module", autouse=True)
def ray_instance() -> Iterator[None]:
    # the test functions below travel to the workers by value: no need for `tests` on their path
    ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])
    # Ray's memory monitor kills workers when the whole machine is short of memory, which on a
    # shared CI machine says nothing about these runs
    os.environ.setdefault("RAY_memory_monitor_refresh_ms", "0")
    ray.init(num_cpus=2, object_store_memory=80 * 1024 * 1024, include_dashboard=False)
    yield
    ray.shutdown()


def _by_run(runs: list[dict[str, Any]]) -> dict[tuple[str, int], dict[str, Any]]:
    return {
        (r["scenario"], r["seed"]): {k: v for k, v in r.items() if k not in TIMING_KEYS}
        for r in runs
    }


def test_ray_runs_equal_local_runs(tmp_path: Path) -> None:
    local = run_suite(FAST, tmp_path / "local", workers=2, overrides=SHORT)
    argv = ["suite", *map(str, FAST), "--engine", "ray", "--workers", "2", "--out"]
    argv += [str(tmp_path / "ray"), "--junit", str(tmp_path / "ray.xml")]
    argv += [x for o in SHORT for x in ("--set", o)]
    assert main(argv) == 1  # a few seconds reach no goal: their expectations fail, as locally
    summary = json.loads((tmp_path / "ray" / "summary.json").read_text())
    assert summary["engine"] == "ray" and summary["retried"] == [] and summary["errors"] == []
    assert len(summary["runs"]) == 3 and not any(r.get("error") for r in summary["runs"])
    assert _by_run(summary["runs"]) == _by_run(local.runs)
    for run in summary["runs"]:
        folder = Path(run["out_dir"])
        assert folder.parent == tmp_path / "ray"
        assert sorted(p.name for p in folder.iterdir()) == [
            "result.json",
            "run.mcap",
            "topdown.png",
        ]
        stored = json.loads((folder / "result.json").read_text())
        assert stored["out_dir"] == str(folder)  # where the driver put it, not the worker's
        twin = tmp_path / "local" / folder.name
        assert (folder / "run.mcap").stat().st_size > 1000
        assert {k: v for k, v in stored.items() if k not in TIMING_KEYS} == {
            k: v
            for k, v in json.loads((twin / "result.json").read_text()).items()
            if k not in TIMING_KEYS
        }
    cases = ET.parse(tmp_path / "ray.xml").getroot().findall("testcase")
    assert sorted(c.get("name") for c in cases) == [
        "corridor[seed=3]",
        "hall[seed=7]",
        "office[seed=11]",
    ]
    assert (tmp_path / "ray" / "summary.md").read_text().count("| FAILED: ") == 3


def test_a_worker_that_dies_is_retried_once_then_an_error(tmp_path: Path) -> None:
    out = tmp_path / "out"
    engine = make_engine("ray", 2, job_fn=functools.partial(dying_job, tmp_path))
    summary = run_suite(FAST, out, overrides=SHORT, record=False, engine=engine)
    rows = {r["scenario"]: r for r in summary.runs}
    assert len(rows) == 3
    assert rows["hall"]["retried"].startswith("worker died") and not rows["hall"].get("error")
    assert "ne" in rows["hall"] and (out / "hall-seed7" / "result.json").exists()
    assert rows["corridor"]["error"]
    assert "after a retry" in rows["corridor"]["expect_failures"][0]
    assert not rows["office"].get("error") and not rows["office"].get("retried")
    stored = json.loads((out / "summary.json").read_text())
    assert sorted(r["scenario"] for r in stored["retried"]) == ["corridor", "hall"]
    assert [r["scenario"] for r in stored["errors"]] == ["corridor"]
    text = (out / "summary.md").read_text()
    assert "Retried once after their worker died: hall seed 7" in text
    assert "No result (errors): corridor seed 3 (worker died" in text


def slow_job(board: Path, job: SuiteJob) -> dict[str, Any]:
    """Notes its process id; hall ends as soon as another run has started, the others sleep far
    longer than the test waits; notes its end."""
    (board / f"started-{job.name}").write_text(str(os.getpid()))
    if job.name != "hall":
        time.sleep(60.0)
    deadline = time.monotonic() + 60.0  # hall ends once another run is under way
    while len(list(board.glob("started-*"))) < 2 and time.monotonic() < deadline:
        time.sleep(0.05)
    (board / f"finished-{job.name}").write_text("")
    return {"scenario": job.name, "seed": job.seed, "expect_met": True, "expect": {}}


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


def test_interrupt_cancels_the_outstanding_runs(tmp_path: Path) -> None:
    def interrupt(done: int, total: int, row: dict[str, Any]) -> None:
        raise KeyboardInterrupt

    files = [*FAST, SCENARIOS_DIR / "kitchen.yaml"]
    engine = make_engine("ray", 2, job_fn=functools.partial(slow_job, tmp_path))
    with pytest.raises(KeyboardInterrupt):
        run_suite(files, tmp_path / "out", record=False, engine=engine, progress=interrupt)
    sleeping = [int(p.read_text()) for p in tmp_path.glob("started-*") if p.name != "started-hall"]
    assert sleeping  # a run was still going when the suite was interrupted
    deadline = time.monotonic() + 20.0
    while any(_alive(pid) for pid in sleeping) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not any(_alive(pid) for pid in sleeping)  # their workers were stopped
    assert sorted(p.name for p in tmp_path.glob("finished-*")) == ["finished-hall"]
