"""Suite engines: what runs a suite's jobs (worker processes here, or Ray), chosen by name.

An engine submits every job and yields (job index, result row) as each run finishes, in
whatever order they finish; it never raises for one run (a crash or a dead worker is that
run's error row), and stops outstanding runs when the caller stops reading (Ctrl-C).
"""

from __future__ import annotations

from collections.abc import Callable, Generator, Sequence
from typing import Any, Protocol

from testbench.errors import BadInputError
from testbench.runner.suite.run import SuiteJob

ENGINES = ("local", "ray")

JobFn = Callable[[SuiteJob], dict[str, Any]]


class Engine(Protocol):
    """Runs jobs; `name` is what summary.json calls it. `start` connects to what runs them
    (BadInputError, exit 2, when that fails) before anything is written; `run` starts it too
    if it was not called."""

    name: str

    def start(self) -> None: ...

    def run(
        self, jobs: Sequence[SuiteJob]
    ) -> Generator[tuple[int, dict[str, Any]], None, None]: ...


def make_engine(
    name: str,
    workers: int,
    address: str | None = None,
    shared_out: bool = False,
    job_fn: JobFn | None = None,
) -> Engine:
    """The engine called `name`; BadInputError (exit 2) for an unknown name, Ray options given
    to the local engine, or Ray not installed."""
    from testbench.runner.suite.run import run_job

    fn = job_fn or run_job
    if workers < 1:
        raise BadInputError(f"--workers must be at least 1, got {workers}")
    if name == "local":
        if address is not None:
            raise BadInputError("--address needs --engine ray")
        if shared_out:
            raise BadInputError("--shared-out needs --engine ray (local workers write into OUT)")
        from testbench.runner.suite.engine_local import LocalEngine

        return LocalEngine(workers, fn)
    if name == "ray":
        from testbench.runner.suite.engine_ray import RayEngine, import_ray

        import_ray()  # says which extra to install before anything is planned
        return RayEngine(workers, address=address, shared_out=shared_out, job_fn=fn)
    raise BadInputError(f"unknown engine '{name}'; known: {', '.join(ENGINES)}")
