"""Device adapters for the robot: the pose sensor's mount, a non-blocking camera, safe closing."""

from __future__ import annotations

import contextlib
import logging
import math
import threading
import time
from typing import Any

from gcvln.ports import PoseSource
from gcvln.types import Pose2D, PoseStamped, RgbdFrame, Twist
from testbench.errors import DriverError, RuntimeFault

log = logging.getLogger(__name__)


class MountedPoseSource:
    """A pose sensor mounted off the base centre -> base_link poses in the odom frame.

    The sensor reports its own pose in its start frame; with the mount M (base_link -> sensor,
    planar) the base pose is B = M * R' * M^-1, R' being the reading relative to the first one,
    so the odom origin is where the base stood at the first reading. Twists are moved from the
    sensor to the base centre (v_base = Rz(psi) v_sensor - w x r)."""

    def __init__(self, sensor: PoseSource, mount: Pose2D) -> None:
        self.sensor = sensor
        self.mount = mount
        self._first_inverse: Pose2D | None = None

    def read(self) -> PoseStamped | None:
        reading = self.sensor.read()
        if reading is None:
            return None
        if self._first_inverse is None:
            self._first_inverse = reading.pose.inverse()
        relative = self._first_inverse.compose(reading.pose)
        pose = self.mount.compose(relative).compose(self.mount.inverse())
        c, s = math.cos(self.mount.yaw), math.sin(self.mount.yaw)
        t = reading.twist
        wz = t.wz
        vx = c * t.vx - s * t.vy + wz * self.mount.y
        vy = s * t.vx + c * t.vy - wz * self.mount.x
        return PoseStamped(pose, reading.stamp_s, reading.confidence, Twist(vx, vy, wz))

    def close(self) -> None:
        close_quietly(self.sensor)


class LatestFrameReader:
    """Reads a (blocking) camera in a background thread; read() returns the newest unseen frame.

    The Orbbec SDK blocks up to timeout_ms per frame set; the control loop must not, or the
    base's speed stream and watchdogs would stall. An error in the thread is raised by the
    next read() (DriverError)."""

    def __init__(self, camera: Any, idle_s: float = 0.001) -> None:
        self.camera = camera
        self.idle_s = idle_s
        self._lock = threading.Lock()
        self._latest: RgbdFrame | None = None
        self._error: BaseException | None = None
        self._running = True
        self.frames_read = 0
        self._thread = threading.Thread(target=self._run, name="camera-reader", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while self._running:
            try:
                frame = self.camera.read()
            except BaseException as exc:
                with self._lock:
                    self._error = exc
                return
            if frame is None:
                time.sleep(self.idle_s)
                continue
            with self._lock:
                self._latest = frame
                self.frames_read += 1

    def read(self) -> RgbdFrame | None:
        with self._lock:
            frame, self._latest = self._latest, None
            error = self._error
        if error is not None:
            if isinstance(error, RuntimeFault):
                raise error
            raise DriverError(f"camera failed: {error}") from error
        return frame

    def close(self) -> None:
        self._running = False
        self._thread.join(timeout=2.0)
        close_quietly(self.camera)


def close_quietly(device: Any) -> None:
    """close() the device if it has one; a failure is logged, not raised."""
    close = getattr(device, "close", None)
    if close is None:
        return
    try:
        close()
    except Exception as exc:  # closing must go on for the other devices
        log.warning("could not close %s: %s", type(device).__name__, exc)


def zero(base: Any) -> None:
    """Command zero, best effort (a faulted base has already stopped itself)."""
    try:
        base.send(Twist())
    except Exception as exc:
        log.debug("zero command not sent (%s): %s", type(base).__name__, exc)
        with contextlib.suppress(Exception):
            base.estop()


__all__ = ["LatestFrameReader", "MountedPoseSource", "close_quietly", "zero"]
