"""The runner's module paths from before it was organised by job, kept importable.

`import testbench.runner.failure` (or any path below) gives the module where that code lives
now, the same module object, imported on first use; nothing is loaded before.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import importlib.util
import sys
from collections.abc import Callable, Sequence
from types import ModuleType
from typing import Any

MOVED = {
    f"testbench.runner.{old}": f"testbench.runner.{new}"
    for old, new in {
        "agent_views": "recording.agent_views",
        "base_link": "episode.base_link",
        "context": "episode.context",
        "engine_local": "suite.engine_local",
        "engine_ray": "suite.engine_ray",
        "engines": "suite.engines",
        "episode_agent": "episode.agent_setup",
        "expectations": "evaluation.expectations",
        "failure": "evaluation.failure",
        "failure_inputs": "episode.failure_inputs",
        "folder_transfer": "suite.folder_transfer",
        "foxglove_geometry": "recording.foxglove_geometry",
        "hardware_config": "on_robot.hardware_config",
        "live": "recording.live",
        "metrics": "evaluation.metrics",
        "recorder": "recording.recorder",
        "recording_messages": "recording.messages",
        "recording_topics": "recording.topics",
        "replay": "recording.replay",
        "result": "evaluation.result",
        "ros2_convert": "ros2.convert",
        "ros2_export": "ros2.export",
        "ros2_types": "ros2.message_types",
        "stats": "suite.stats",
        "sweep": "suite.sweep",
    }.items()
}


class MovedModuleFinder(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Finds an old path in MOVED and loads it as the module it moved to."""

    def find_spec(
        self, fullname: str, path: Sequence[str] | None, target: ModuleType | None = None
    ) -> importlib.machinery.ModuleSpec | None:
        if fullname not in MOVED:
            return None
        return importlib.util.spec_from_loader(fullname, self)

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> ModuleType:
        return importlib.import_module(MOVED[spec.name])

    def exec_module(self, module: ModuleType) -> None:
        """Already executed under its new name."""


def names_of(module_name: str) -> Callable[[str], Any]:
    """A package's module `__getattr__` that gives the names of `module_name`, importing it on
    first use (a package that took the place of a module keeps that module's names)."""

    def getattr_(name: str) -> Any:
        module = importlib.import_module(module_name)
        try:
            return getattr(module, name)
        except AttributeError:
            package = module_name.rpartition(".")[0]
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None

    return getattr_


def install() -> None:
    """Put the finder on sys.meta_path once (after the ordinary finders)."""
    if not any(isinstance(finder, MovedModuleFinder) for finder in sys.meta_path):
        sys.meta_path.append(MovedModuleFinder())


__all__ = ["MOVED", "MovedModuleFinder", "install", "names_of"]
