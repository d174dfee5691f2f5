"""The robot's devices for one run: SDK checks, opening base, camera and pose, readiness."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from gcvln.ports import Clock
from gcvln.types import Pose2D, PoseStamped, RgbdFrame
from testbench.errors import BadInputError, DriverError, MissingDependencyError, RuntimeFault
from testbench.robot_model import RobotModel
from testbench.runner.on_robot.adapters import (
    LatestFrameReader,
    MountedPoseSource,
    close_quietly,
    zero,
)
from testbench.runner.on_robot.hardware_config import HardwareConfig
from testbench.runner.on_robot.pacing import Waiter, WallClockWaiter
from testbench.runner.on_robot.signals import Interrupted, StopRequest


@dataclass
class Devices:
    """Opened devices for one run: a base driver (send, state, tick, close), an RgbdSource,
    a PoseSource (base_link in odom) and the clock they all stamp with."""

    base: Any
    camera: Any
    pose: Any
    clock: Clock

    def close(self) -> None:
        """Zero the base, then close every device (each even if another fails)."""
        zero(self.base)
        for device in (self.base, self.camera, self.pose):
            close_quietly(device)


def check_backends(config: HardwareConfig) -> None:
    """Every backend's SDK importable, or MissingDependencyError naming every missing extra
    (one line). Nothing is opened."""
    from testbench.hal.registry import find_backend, load_backend

    missing: list[str] = []
    for role, kind in (
        ("base", config.base.backend),
        ("camera", config.camera.backend),
        ("pose", config.pose.backend),
    ):
        try:
            load_backend(find_backend(role, kind))
        except MissingDependencyError as exc:
            missing.append(str(exc))
    if missing:
        raise MissingDependencyError("; ".join(missing) + "; nothing was started")


def open_devices(
    config: HardwareConfig,
    robot: RobotModel,
    clock: Clock,
    stop: StopRequest | None = None,
) -> Devices:
    """Open base, camera and pose sensor from the config, then wait until all three answer.

    DriverError (exit 3) when one cannot be opened or does not answer within
    config.control.startup_timeout_s; whatever was opened is zeroed and closed first."""
    from testbench.hal.registry import open_base, open_camera, open_pose
    from testbench.hal.robot_facts import load_base_facts

    facts = load_base_facts(robot.name)
    opened: list[Any] = []
    try:
        base = _opening(
            "base",
            config.base.where(),
            lambda: open_base(
                config.base.backend,
                clock=clock,
                robot=facts.spec,
                timing=facts.timing,
                geometry=facts.geometry,
                **config.base.options(),
            ),
        )
        opened.append(base)
        camera = _opening(
            "camera",
            config.camera.where(),
            lambda: open_camera(config.camera.backend, clock=clock, **config.camera.options()),
        )
        opened.append(camera)
        reader = LatestFrameReader(camera)
        opened[-1] = reader
        sensor = _opening(
            "pose sensor",
            config.pose.where(),
            lambda: open_pose(config.pose.backend, clock=clock, **config.pose.options()),
        )
        mount = robot.sensors.pose
        pose = MountedPoseSource(
            sensor,
            Pose2D(
                mount.mount_xyz_m[0], mount.mount_xyz_m[1], math.radians(mount.mount_rpy_deg[2])
            ),
        )
        opened.append(pose)
        devices = Devices(base, reader, pose, clock)
        wait_until_ready(devices, config.control.startup_timeout_s, stop)
        return devices
    except BaseException:
        if opened:
            zero(opened[0])
        for device in reversed(opened):
            close_quietly(device)
        raise


def _opening(what: str, where: str, open_fn: Callable[[], Any]) -> Any:
    try:
        return open_fn()
    except (BadInputError, RuntimeFault):
        raise
    except Exception as exc:  # an SDK's own error types
        raise DriverError(f"cannot open the {what} ({where}): {exc}") from exc


def wait_until_ready(
    devices: Devices,
    timeout_s: float,
    stop: StopRequest | None = None,
    waiter: Waiter | None = None,
) -> tuple[PoseStamped, RgbdFrame]:
    """Service the base until it is ready and take the first pose and frame, within timeout_s.

    The first pose and frame are consumed (the loop starts with fresh ones). A stop request
    meanwhile raises Interrupted; silence past the timeout, DriverError (exit 3)."""
    clock = devices.clock
    waiter = waiter or WallClockWaiter(clock)
    deadline = clock.now_s() + timeout_s
    pose: PoseStamped | None = None
    frame: RgbdFrame | None = None
    while True:
        devices.base.tick()
        if pose is None:
            pose = devices.pose.read()
        if frame is None:
            frame = devices.camera.read()
        ready = bool(getattr(devices.base, "ready", True))
        if ready and pose is not None and frame is not None:
            return pose, frame
        if stop is not None and stop.requested:
            raise Interrupted(stop.signal_name or "SIGINT")
        if clock.now_s() >= deadline:
            missing = [
                name
                for name, ok in (("base (not enabled)", ready), ("pose", pose), ("camera", frame))
                if not ok
            ]
            raise DriverError(
                f"no answer within {timeout_s:g} s from: {', '.join(missing)}; check power,"
                " cables and the hardware config; nothing was driven"
            )
        waiter.wait_until(clock.now_s() + 0.01, lambda: True)


__all__ = ["Devices", "check_backends", "open_devices", "wait_until_ready"]
