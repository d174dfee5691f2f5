"""The Ray suite engine: one Ray task per run, on a local Ray instance or a cluster.

Without an address it starts a local instance with `workers` CPUs (and stops it at the end);
with one (`auto`, `ray://host:port`) it joins that cluster. Each task runs one job: unless the
output folder is shared by every node (`shared_out`), the worker writes the run into a
temporary folder and returns it as a tar, which the driver unpacks into the job's folder. A
task whose worker or node dies is submitted once more; a second death is an error row.
"""

from __future__ import annotations

import dataclasses
import logging
import tempfile
from collections.abc import Generator, Sequence
from pathlib import Path
from typing import Any

from testbench.errors import BadInputError, MissingDependencyError
from testbench.runner.suite.engines import JobFn
from testbench.runner.suite.run import SuiteJob, error_row

log = logging.getLogger(__name__)

RAY_EXTRA = "pip install 'gcvln-testbench[ray]'"
OBJECT_STORE_MB_BASE = 256  # a local instance's object store; larger returns spill to disk
OBJECT_STORE_MB_PER_WORKER = 64
CONNECT_CHECK_TIMEOUT_S = 5.0  # ray.init waits far longer (minutes) for an address that is down


def import_ray() -> Any:
    """The ray module, or MissingDependencyError (exit 2) naming the extra."""
    try:
        import ray
    except ImportError as exc:
        raise MissingDependencyError(f"--engine ray needs Ray: {RAY_EXTRA}") from exc
    return ray


def check_reachable(address: str, timeout_s: float = CONNECT_CHECK_TIMEOUT_S) -> None:
    """BadInputError (exit 2) when a `host:port` or `ray://host:port` address takes no TCP
    connection within timeout_s; `auto` (and an address without a port) is left to Ray."""
    import socket

    host, sep, port = address.removeprefix("ray://").rpartition(":")
    if not sep or not port.isdigit():
        return
    try:
        with socket.create_connection((host or "127.0.0.1", int(port)), timeout=timeout_s):
            pass
    except OSError as exc:
        raise BadInputError(f"cannot reach the Ray cluster at {address}: {exc}") from exc


def run_remote(job: SuiteJob, shared_out: bool, job_fn: JobFn) -> tuple[dict[str, Any], bytes]:
    """Body of a Ray task: the run's row and, unless `shared_out`, its folder as a tar."""
    if shared_out:
        return job_fn(job), b""
    from testbench.runner.suite.folder_transfer import pack_folder, relabel_result

    with tempfile.TemporaryDirectory(prefix="testbench-run-") as tmp:
        folder = Path(tmp) / "run"
        row = job_fn(dataclasses.replace(job, out_dir=str(folder)))
        row["out_dir"] = job.out_dir
        if folder.is_dir():
            relabel_result(folder, job.out_dir)
            return row, pack_folder(folder)
        return row, b""


class RayEngine:
    """Runs each job as a Ray task; see the module's docstring."""

    name = "ray"

    def __init__(
        self,
        workers: int,
        address: str | None = None,
        shared_out: bool = False,
        job_fn: JobFn | None = None,
    ) -> None:
        from testbench.runner.suite.run import run_job

        self.workers = workers
        self.address = address
        self.shared_out = shared_out
        self.job_fn = job_fn or run_job
        self._started: bool | None = None  # None: not connected; True: this started Ray

    def start(self) -> None:
        if self._started is None:
            self._started = self._connect(import_ray())

    def run(self, jobs: Sequence[SuiteJob]) -> Generator[tuple[int, dict[str, Any]], None, None]:
        ray = import_ray()
        self.start()
        started, self._started = bool(self._started), None  # the next run connects anew
        task = ray.remote(num_cpus=1, max_retries=0)(run_remote)
        pending: dict[Any, int] = {}
        first_death: dict[int, str] = {}
        try:
            for i, job in enumerate(jobs):
                pending[task.remote(job, self.shared_out, self.job_fn)] = i
            while pending:
                ready, _ = ray.wait(list(pending), num_returns=1)
                i = pending.pop(ready[0])
                job = jobs[i]
                try:
                    row, packed = ray.get(ready[0])
                except ray.exceptions.RayTaskError as exc:  # raised outside the run itself
                    row, packed = error_row(job, f"task failed: {exc.cause!r}", str(exc)), b""
                except ray.exceptions.RayError as exc:  # the worker (or its node) died
                    reason = f"worker died: {type(exc).__name__}"
                    if i not in first_death:
                        first_death[i] = reason
                        log.warning("%s: %s; running it once more", job.label, reason)
                        pending[task.remote(job, self.shared_out, self.job_fn)] = i
                        continue
                    row, packed = error_row(job, f"{reason} (after a retry)", str(exc)), b""
                if packed:
                    from testbench.runner.suite.folder_transfer import unpack_folder

                    unpack_folder(packed, Path(job.out_dir))
                if i in first_death:
                    row["retried"] = first_death[i]
                yield i, row
        finally:
            for ref in pending:  # interrupted: nothing more runs for this suite
                ray.cancel(ref, force=True)
            if started:
                ray.shutdown()

    def _connect(self, ray: Any) -> bool:
        """Join the cluster at `address`, or start a local instance; True if this started
        (and so must stop) it. An instance already running in this process is used as it is."""
        if ray.is_initialized():
            return False
        if self.address:
            check_reachable(self.address)
        try:
            if self.address:
                ray.init(address=self.address, log_to_driver=True)
            else:
                store_mb = OBJECT_STORE_MB_BASE + OBJECT_STORE_MB_PER_WORKER * self.workers
                ray.init(
                    num_cpus=self.workers,
                    object_store_memory=store_mb * 1024 * 1024,
                    include_dashboard=False,
                )
        except (ConnectionError, ValueError, RuntimeError) as exc:
            where = f"the Ray cluster at {self.address}" if self.address else "a local Ray"
            raise BadInputError(f"cannot start or join {where}: {exc}") from exc
        return True
