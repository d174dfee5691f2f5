"""Backends by name, imported only when chosen."""

from __future__ import annotations

import importlib
from typing import Any

from testbench.errors import BadInputError, MissingDependencyError
from testbench.hal.base import BaseDriver

# kind -> (module, class, extra that provides its dependencies or None)
BASE_BACKENDS: dict[str, tuple[str, str, str | None]] = {
    "sim": ("testbench.hal.sim_base", "SimBaseDriver", None),
}


def open_base(kind: str, **options: Any) -> BaseDriver:
    """Create and open the base driver `kind` with backend-specific options."""
    if kind not in BASE_BACKENDS:
        raise BadInputError(
            f"unknown base backend '{kind}'; known: {', '.join(sorted(BASE_BACKENDS))}"
        )
    module_name, class_name, extra = BASE_BACKENDS[kind]
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        if extra:
            raise MissingDependencyError(
                f"base backend '{kind}' needs: pip install 'gcvln-testbench[{extra}]' ({exc})"
            ) from exc
        raise
    driver: BaseDriver = getattr(module, class_name)(**options)
    driver.open()
    return driver
