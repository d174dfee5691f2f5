"""The scripts under benchmarks/ as modules, for tests of their measuring code."""

from __future__ import annotations

import importlib.util
from typing import Any

from tests.conftest import REPO_ROOT


def load_benchmark(name: str) -> Any:
    """benchmarks/<name>.py, imported afresh (the scripts are not a package)."""
    path = REPO_ROOT / "benchmarks" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
