"""A suite job whose worker process dies: for the local and the Ray engine's retry tests.

In a module of its own so that both engines' workers import the same function by name.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from testbench.runner.suite.run import SuiteJob, run_job


def dying_job(board: Path, job: SuiteJob) -> dict[str, Any]:
    """corridor's worker process dies on every attempt; hall's on its first attempt only
    (`board`: a folder the attempts share)."""
    if job.name == "corridor":
        os._exit(1)
    marker = board / "hall-died-once"
    if job.name == "hall" and not marker.exists():
        marker.write_text("")
        os._exit(1)
    return run_job(job)
