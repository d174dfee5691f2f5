"""Many runs: the suite (scenarios x seeds), the sweep (x parameter values), their engines.

Modules: run (`run_suite`, summary.json/.md, JUnit), sweep (`run_sweep`), stats (intervals),
engines (by name), engine_local (worker processes), engine_ray (Ray tasks), folder_transfer (a
run's folder sent back from a remote worker).

The names of `run` are also this package's (`from testbench.runner.suite import run_suite`),
imported when first used.
"""

from __future__ import annotations

import importlib
from typing import Any


def __getattr__(name: str) -> Any:
    run = importlib.import_module("testbench.runner.suite.run")
    try:
        return getattr(run, name)
    except AttributeError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
