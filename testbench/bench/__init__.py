"""Benchmark figures: each module `figures_*.py` here defines `measure(quick) -> dict`.

Figures are flat name -> number (or string) pairs; a group that fails reports
`<group>_error` instead of crashing the whole bench.
"""

from __future__ import annotations

import importlib
import logging
import pkgutil
from collections.abc import Callable
from typing import Any

log = logging.getLogger(__name__)

Measure = Callable[[bool], dict[str, Any]]


def group_names() -> list[str]:
    """The figure groups, found without importing them (the CLI's help stays fast)."""
    import testbench.bench as package

    return sorted(
        info.name.removeprefix("figures_")
        for info in pkgutil.iter_modules(package.__path__)
        if info.name.startswith("figures_")
    )


def figure_groups() -> list[tuple[str, Measure]]:
    groups = []
    for name in group_names():
        module = importlib.import_module(f"{__name__}.figures_{name}")
        groups.append((name, module.measure))
    return groups


def measure_all(
    quick: bool = False,
    only: list[str] | None = None,
    progress: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for name, measure in figure_groups():
        if only and name not in only:
            continue
        if progress:
            progress(name)
        try:
            out.update(measure(quick))
        except Exception as exc:  # one broken group must not hide the others' figures
            log.exception("bench group %s failed", name)
            out[f"{name}_error"] = f"{type(exc).__name__}: {exc}"
    return out
