"""The local suite engine: runs in this process (one worker) or in spawned worker processes."""

from __future__ import annotations

import concurrent.futures as futures
import multiprocessing
from collections.abc import Generator, Sequence
from typing import Any

from testbench.runner.engines import JobFn
from testbench.runner.suite import SuiteJob, error_row


class LocalEngine:
    """`workers` processes on this machine (none spawned for one worker or one job)."""

    name = "local"

    def __init__(self, workers: int, job_fn: JobFn) -> None:
        self.workers = workers
        self.job_fn = job_fn

    def start(self) -> None:
        """Nothing to connect to: worker processes start with the run."""

    def run(self, jobs: Sequence[SuiteJob]) -> Generator[tuple[int, dict[str, Any]], None, None]:
        if self.workers <= 1 or len(jobs) <= 1:
            for i, job in enumerate(jobs):
                yield i, self.job_fn(job)
            return
        context = multiprocessing.get_context("spawn")
        pool = futures.ProcessPoolExecutor(
            max_workers=min(self.workers, len(jobs)), mp_context=context
        )
        finished = False
        try:
            pending = {pool.submit(self.job_fn, job): i for i, job in enumerate(jobs)}
            for fut in futures.as_completed(pending):
                i = pending[fut]
                try:
                    row = fut.result()
                except Exception as exc:  # the worker process itself died
                    row = error_row(jobs[i], f"worker died: {exc}", str(exc))
                yield i, row
            finished = True
        finally:
            if not finished:
                _stop_workers(pool)
            pool.shutdown(wait=True, cancel_futures=True)


def _stop_workers(pool: futures.ProcessPoolExecutor) -> None:
    """Interrupted (Ctrl-C) or abandoned: end the runs in progress too, not only the queued
    ones (the executor has no public way to stop a running call)."""
    for process in list(getattr(pool, "_processes", {}).values()):
        if process.is_alive():
            process.terminate()
