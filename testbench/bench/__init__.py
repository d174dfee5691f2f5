"""Benchmark figures: each module `figures_*.py` here defines `measure(quick) -> dict`.

Figures are flat name -> number (or string) pairs; a group that fails reports
`<group>_error` instead of crashing the whole bench.
"""

from __future__ import annotations

import importlib
import logging
import pkgutil
from collections.abc import Callable, Sequence
from typing import Any

from testbench.errors import BadInputError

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


def check_group_names(names: Sequence[str]) -> None:
    """BadInputError (exit 2) naming the known groups when any of `names` is not one."""
    known = group_names()
    unknown = [n for n in names if n not in known]
    if unknown:
        which = ", ".join(f"'{n}'" for n in unknown)
        noun = "group" if len(unknown) == 1 else "groups"
        raise BadInputError(f"unknown bench {noun} {which}; known: {', '.join(known)}")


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
    """Every group's figures (or only those named in `only`), merged into one flat dict.

    BadInputError (exit 2) before anything is measured when `only` names an unknown group."""
    if only:
        check_group_names(only)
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
