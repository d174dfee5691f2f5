"""The PyBullet simulation: world builder, TRIGGER-A base, virtual Gemini 336L and T265, faults.

The runner uses `Simulation` (testbench.sim.simulation); the other modules are its parts.
PyBullet prints a build banner when it is imported, noise in every command's output, so it is
imported here first with the process's standard output and error pointed at /dev/null.
"""

from __future__ import annotations

import contextlib
import os
import sys


def _import_pybullet_quietly() -> None:
    if "pybullet" in sys.modules:
        return
    sys.stdout.flush()
    sys.stderr.flush()
    saved = {fd: os.dup(fd) for fd in (1, 2)}
    try:
        with open(os.devnull, "wb") as null:
            for fd in saved:
                os.dup2(null.fileno(), fd)
            import pybullet  # noqa: F401

            with contextlib.suppress(Exception):  # flush C stdio while it points at /dev/null
                import ctypes

                ctypes.CDLL(None).fflush(None)
    finally:
        for fd, copy in saved.items():
            os.dup2(copy, fd)
            os.close(copy)


_import_pybullet_quietly()

from testbench.sim.faults import Fault, FaultSchedule  # noqa: E402 (after the quiet import)
from testbench.sim.simulation import PHYSICS_RATE_HZ, SensorConfig, Simulation  # noqa: E402
from testbench.sim.world import BACKGROUND_ID, InstanceInfo  # noqa: E402

__all__ = [
    "BACKGROUND_ID",
    "PHYSICS_RATE_HZ",
    "Fault",
    "FaultSchedule",
    "InstanceInfo",
    "SensorConfig",
    "Simulation",
]
