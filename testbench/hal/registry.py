"""Backends by name, imported only when chosen; a missing optional extra is one clear line."""

from __future__ import annotations

import importlib
import importlib.util
import sys
from dataclasses import dataclass
from typing import Any

from testbench.errors import BadInputError, MissingDependencyError
from testbench.hal.base import BaseDriver


@dataclass(frozen=True)
class Backend:
    """Where a backend lives and what it needs: `requires` are importable module names,
    `extra` the pip extra that provides them (None: core dependencies)."""

    role: str
    kind: str
    module: str
    cls: str
    requires: tuple[str, ...] = ()
    extra: str | None = None
    note: str = ""


BACKENDS: tuple[Backend, ...] = (
    Backend("base", "sim", "testbench.hal.sim_base", "SimBaseDriver", ("pybullet",)),
    Backend("base", "can", "testbench.hal.can_base", "CanBaseDriver", ("can",)),
    Backend("base", "serial", "testbench.hal.serial_base", "SerialBaseDriver", ("serial",)),
    Backend(
        "camera",
        "orbbec",
        "testbench.hal.orbbec_camera",
        "OrbbecCamera",
        ("pyorbbecsdk",),
        "orbbec",
        "Orbbec Gemini 336L via pyorbbecsdk2",
    ),
    # Detectors are not HAL devices (the agent calls them: gcvln.perception), but an on-robot
    # run needs one, so `hal list` says whether each can be used here.
    Backend(
        "detector",
        "http",
        "gcvln.perception.http_detector",
        "HttpDetector",
        (),
        None,
        "a Grounded-SAM-2-style HTTP server (hardware.yaml detector.url)",
    ),
    Backend(
        "detector",
        "torchscript",
        "gcvln.perception.torchscript_detector",
        "TorchScriptDetector",
        ("torch",),
        "embed",
        "a TorchScript model file run in-process (hardware.yaml detector.path)",
    ),
    Backend(
        "pose",
        "realsense",
        "testbench.hal.realsense_pose",
        "T265PoseSensor",
        ("pyrealsense2",),
        "realsense",
        "Intel RealSense T265; pyrealsense2 2.53.1 exists only for Python <= 3.10",
    ),
)

def find_backend(role: str, kind: str) -> Backend:
    for backend in BACKENDS:
        if backend.role == role and backend.kind == kind:
            return backend
    known = ", ".join(b.kind for b in BACKENDS if b.role == role)
    raise BadInputError(f"unknown {role} backend '{kind}'; known: {known}")


def install_hint(backend: Backend) -> str:
    if backend.kind == "realsense" and sys.version_info >= (3, 11):
        return (
            "pyrealsense2 2.53.1 (the last release supporting the T265) exists only for Python"
            f" <= 3.10 and this is Python {sys.version_info.major}.{sys.version_info.minor}:"
            " use a Python 3.10 environment with pip install 'gcvln-testbench[realsense]',"
            " or another pose source"
        )
    if backend.extra:
        return f"pip install 'gcvln-testbench[{backend.extra}]'"
    return "pip install -e . (a core dependency is missing)"


def availability(backend: Backend) -> tuple[bool, str]:
    """(usable here, reason): every required module and the backend module importable."""
    for module in backend.requires:
        if importlib.util.find_spec(module) is None:
            return False, f"needs {module}: {install_hint(backend)}"
    if importlib.util.find_spec(backend.module) is None:
        return False, f"{backend.module} is not part of this installation"
    return True, backend.note or "ok"


def load_backend(backend: Backend) -> Any:
    """The backend's class; MissingDependencyError (exit 2) when its SDK is not installed."""
    for module in backend.requires:
        if importlib.util.find_spec(module) is None:
            raise MissingDependencyError(
                f"{backend.role} backend '{backend.kind}' needs {module}: {install_hint(backend)}"
            )
    try:
        loaded = importlib.import_module(backend.module)
    except ModuleNotFoundError as exc:
        if exc.name == backend.module:
            raise BadInputError(
                f"{backend.role} backend '{backend.kind}' is not available in this installation"
            ) from exc
        raise MissingDependencyError(
            f"{backend.role} backend '{backend.kind}' needs {exc.name}: {install_hint(backend)}"
        ) from exc
    return getattr(loaded, backend.cls)


def open_base(kind: str, **options: Any) -> BaseDriver:
    """Create and open the base driver `kind` (sim, can, serial) with backend options.

    Common options: clock (a gcvln.ports.Clock) and robot (a RobotSpec)."""
    driver: BaseDriver = load_backend(find_backend("base", kind))(**options)
    driver.open()
    return driver


def open_camera(kind: str, **options: Any) -> Any:
    """Create and open an RGB-D camera driver (orbbec)."""
    camera = load_backend(find_backend("camera", kind))(**options)
    camera.open()
    return camera


def open_pose(kind: str, **options: Any) -> Any:
    """Create and open a pose sensor driver (realsense)."""
    sensor = load_backend(find_backend("pose", kind))(**options)
    sensor.open()
    return sensor
