"""The `realsense` pose backend: the Intel RealSense T265 through pyrealsense2 <= 2.53.1.

The T265 frame is x right, y up, z backwards; for a forward-facing camera the REP-103 body
axes are x = -z_t, y = -x_t, z = y_t (hardware.md). Poses become odom-frame Pose2D with the
body-frame twist and the tracker confidence (0 failed .. 3 high), stamped on the Clock port.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from gcvln.ports import Clock
from gcvln.types import Pose2D, PoseStamped, Twist
from testbench.errors import DriverError, MissingDependencyError
from testbench.hal.devices import PoseSensor
from testbench.hal.sdk_pipeline import SdkPipelineDevice

# Rows: body x, y, z expressed in T265 axes.
T265_TO_BODY = np.array([[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
LAST_T265_VERSION = (2, 53, 1)


def quaternion_matrix(x: float, y: float, z: float, w: float) -> np.ndarray:
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def t265_to_body(
    translation: tuple[float, float, float],
    rotation_xyzw: tuple[float, float, float, float],
    velocity: tuple[float, float, float] = (0.0, 0.0, 0.0),
    angular_velocity: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> tuple[Pose2D, Twist]:
    """T265 pose (its reference frame) -> planar odom pose and body-frame twist (REP-103)."""
    c = T265_TO_BODY
    p = c @ np.asarray(translation, dtype=float)
    r = c @ quaternion_matrix(*rotation_xyzw) @ c.T
    yaw = math.atan2(r[1, 0], r[0, 0])
    v_odom = c @ np.asarray(velocity, dtype=float)
    w_odom = c @ np.asarray(angular_velocity, dtype=float)
    cy, sy = math.cos(yaw), math.sin(yaw)
    twist = Twist(
        cy * v_odom[0] + sy * v_odom[1], -sy * v_odom[0] + cy * v_odom[1], float(w_odom[2])
    )
    return Pose2D(float(p[0]), float(p[1]), yaw), twist


def _version_tuple(text: str) -> tuple[int, ...]:
    parts = []
    for piece in text.split(".")[:3]:
        digits = "".join(ch for ch in piece if ch.isdigit())
        parts.append(int(digits or 0))
    return tuple(parts)


class T265PoseSensor(SdkPipelineDevice, PoseSensor):
    """Polls the T265 pose stream without blocking; None when no new pose arrived."""

    kind = "realsense"
    device_name = "T265"

    def __init__(self, clock: Clock, serial_number: str | None = None) -> None:
        super().__init__()
        self.clock = clock
        self.serial_number = serial_number
        self._rs: Any = None
        self._pipeline: Any = None

    def _open(self) -> None:
        import pyrealsense2 as rs

        version = getattr(rs, "__version__", "0")
        if _version_tuple(version) > LAST_T265_VERSION:
            raise MissingDependencyError(
                f"pyrealsense2 {version} has no T265 support (the last is 2.53.1, Python <= 3.10):"
                " pip install 'gcvln-testbench[realsense]' in a Python 3.10 environment"
            )
        self._rs = rs
        try:
            config = rs.config()
            if self.serial_number:
                config.enable_device(self.serial_number)
            config.enable_stream(rs.stream.pose)
            self._pipeline = rs.pipeline()
            self._pipeline.start(config)
        except RuntimeError as exc:
            raise DriverError(f"cannot start the {self.device_name}: {exc}") from exc

    def read(self) -> PoseStamped | None:
        frames = self._running_pipeline().poll_for_frames()
        if not frames:
            return None
        pose_frame = frames.get_pose_frame()
        if not pose_frame:
            return None
        d = pose_frame.get_pose_data()
        pose, twist = t265_to_body(
            (d.translation.x, d.translation.y, d.translation.z),
            (d.rotation.x, d.rotation.y, d.rotation.z, d.rotation.w),
            (d.velocity.x, d.velocity.y, d.velocity.z),
            (d.angular_velocity.x, d.angular_velocity.y, d.angular_velocity.z),
        )
        return PoseStamped(pose, self.clock.now_s(), int(d.tracker_confidence), twist)
