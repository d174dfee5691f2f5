"""The local suite engine: runs in this process (one worker) or in spawned worker processes.

A worker process that dies breaks the whole process pool, so every run not finished by then
fails with it. Those runs are run once more, each in a process of its own (still `workers` at
a time): a run that dies again is an error row, the others complete; each row says it was
retried.
"""

from __future__ import annotations

import concurrent.futures as futures
import multiprocessing
import os
import threading
import time
from collections.abc import Generator, Sequence
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from testbench.runner.suite.engines import JobFn
from testbench.runner.suite.run import SuiteJob, error_row

RETRY_REASON = "worker died (a worker process of the pool exited)"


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
        lost: list[int] = []
        pool = _pool(min(self.workers, len(jobs)))
        finished = False
        try:
            pending = {pool.submit(self.job_fn, job): i for i, job in enumerate(jobs)}
            for fut in futures.as_completed(pending):
                i = pending[fut]
                try:
                    row = fut.result()
                except BrokenProcessPool:
                    lost.append(i)
                    continue
                except Exception as exc:  # the job could not be sent or its row returned
                    row = error_row(jobs[i], f"worker failed: {exc!r}", str(exc))
                yield i, row
            finished = True
        finally:
            if not finished:
                _stop_workers(pool)
            pool.shutdown(wait=True, cancel_futures=True)
        if lost:
            yield from self._one_process_each(jobs, sorted(lost))

    def _one_process_each(
        self, jobs: Sequence[SuiteJob], indices: list[int]
    ) -> Generator[tuple[int, dict[str, Any]], None, None]:
        """Run each job again in a pool of its own, so a death is that job's alone."""
        queue = list(indices)
        running: dict[futures.Future[dict[str, Any]], tuple[int, futures.ProcessPoolExecutor]] = {}
        try:
            while queue or running:
                while queue and len(running) < self.workers:
                    i = queue.pop(0)
                    pool = _pool(1)
                    running[pool.submit(self.job_fn, jobs[i])] = (i, pool)
                done, _ = futures.wait(running, return_when=futures.FIRST_COMPLETED)
                for fut in done:
                    i, pool = running.pop(fut)
                    try:
                        row = fut.result()
                    except Exception as exc:
                        row = error_row(
                            jobs[i], f"worker died: {type(exc).__name__} (after a retry)", str(exc)
                        )
                    pool.shutdown(wait=True)
                    row["retried"] = RETRY_REASON
                    yield i, row
        finally:
            for _, pool in running.values():
                _stop_workers(pool)
                pool.shutdown(wait=True, cancel_futures=True)


# How often a worker checks that the suite's process is still there.
PARENT_CHECK_S = 1.0


def _pool(workers: int) -> futures.ProcessPoolExecutor:
    return futures.ProcessPoolExecutor(
        max_workers=workers,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=exit_with_parent,
        initargs=(os.getpid(),),
    )


def exit_with_parent(parent_pid: int) -> None:
    """Worker initializer: the worker ends itself once the suite's process is gone (killed,
    so it could not stop its workers), instead of running its episodes on for nobody."""

    def watch() -> None:
        while True:
            time.sleep(PARENT_CHECK_S)
            if os.getppid() != parent_pid:
                os._exit(3)

    threading.Thread(target=watch, name="parent-watch", daemon=True).start()


def _stop_workers(pool: futures.ProcessPoolExecutor) -> None:
    """Interrupted (Ctrl-C) or abandoned: end the runs in progress too, not only the queued
    ones (the executor has no public way to stop a running call)."""
    for process in list((getattr(pool, "_processes", None) or {}).values()):
        if process.is_alive():
            process.terminate()
