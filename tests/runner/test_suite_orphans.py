"""A suite process killed outright (SIGKILL: no handler runs) leaves no worker behind."""

from __future__ import annotations

import os
import subprocess
import sys
import time

import pytest

# A suite driver in miniature: the local engine's pool, one worker busy for a minute, and the
# driver gone without shutting the pool down.
DRIVER = """
import os, sys, time
from testbench.runner.suite.engine_local import _pool
pool = _pool(1)
future = pool.submit(time.sleep, 60)
while not pool._processes:
    time.sleep(0.05)
print(next(iter(pool._processes)), flush=True)
time.sleep(1.0)
os._exit(0)
"""


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split(")")[-1].split()[0] != "Z"
    except FileNotFoundError:
        return False


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.timeout(60)
def test_workers_end_when_the_suite_process_is_gone() -> None:
    out = subprocess.run(
        [sys.executable, "-c", DRIVER], capture_output=True, text=True, timeout=40
    )
    worker = int(out.stdout.split()[0])
    deadline = time.monotonic() + 10.0
    while _alive(worker) and time.monotonic() < deadline:
        time.sleep(0.2)
    alive = _alive(worker)
    if alive:
        os.kill(worker, 9)
    assert not alive, "the worker outlived the suite process"
