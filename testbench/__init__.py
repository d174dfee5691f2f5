"""The GC-VLN testbench: scenarios, the PyBullet world, the HAL, the runner and the CLI.

Python API: `testbench.run(path, **overrides)` and `testbench.suite(paths, ...)` return the
same objects the CLI writes (imported lazily so `import testbench` stays light).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

__version__ = "0.1.0"


def run(path: str | Path, **overrides: Any) -> Any:
    """Run one scenario file; see testbench.runner.api.run."""
    from testbench.runner.api import run as _run

    return _run(path, **overrides)


def suite(paths: Sequence[str | Path], **options: Any) -> Any:
    """Run scenarios in worker processes; see testbench.runner.api.suite."""
    from testbench.runner.api import suite as _suite

    return _suite(paths, **options)
