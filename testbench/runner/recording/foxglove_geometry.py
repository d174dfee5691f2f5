"""REP-103 geometry and Foxglove message pieces for recordings (quaternions x, y, z, w)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
from foxglove import messages as fm

from gcvln.types import Pose2D


def yaw_quaternion(yaw_rad: float) -> tuple[float, float, float, float]:
    return (0.0, 0.0, math.sin(yaw_rad / 2.0), math.cos(yaw_rad / 2.0))


def matrix_quaternion(rotation: npt.ArrayLike) -> tuple[float, float, float, float]:
    """A 3x3 rotation matrix as a unit quaternion (x, y, z, w) with w >= 0."""
    r = np.asarray(rotation, dtype=float)
    trace = r[0, 0] + r[1, 1] + r[2, 2]
    if trace > 0.0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = ((r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s, s / 4)
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        q = (s / 4, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s, (r[2, 1] - r[1, 2]) / s)
    elif r[1, 1] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        q = ((r[0, 1] + r[1, 0]) / s, s / 4, (r[1, 2] + r[2, 1]) / s, (r[0, 2] - r[2, 0]) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        q = ((r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, s / 4, (r[1, 0] - r[0, 1]) / s)
    norm = math.sqrt(sum(c * c for c in q))
    sign = -1.0 if q[3] < 0 else 1.0
    x, y, z, w = (sign * c / norm for c in q)
    return (x, y, z, w)


def pose2d_matrix(pose: Pose2D) -> npt.NDArray[np.float64]:
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    out = np.eye(4)
    out[:2, :2] = [[c, -s], [s, c]]
    out[:2, 3] = [pose.x, pose.y]
    return out


def depth_to_mm(depth_m: npt.NDArray[np.floating]) -> npt.NDArray[np.uint16]:
    """Metres -> 16UC1 millimetres; 0 stays 0 (no return), non-finite -> 0, clipped at 65.535 m."""
    d = np.asarray(depth_m, dtype=np.float64)
    mm = np.where(np.isfinite(d), np.rint(d * 1000.0), 0.0)
    return np.clip(mm, 0, 65535).astype("<u2")


def log_time_ns(t_s: float) -> int:
    """Seconds (simulated) -> MCAP log time in nanoseconds; ValueError if negative or not finite."""
    if not math.isfinite(t_s) or t_s < 0.0:
        raise ValueError(f"recording time must be finite and >= 0 s, got {t_s!r}")
    return round(t_s * 1e9)


def timestamp(t_s: float) -> fm.Timestamp:
    """Seconds -> a Foxglove timestamp (sec, nsec)."""
    ns = log_time_ns(t_s)
    return fm.Timestamp(ns // 1_000_000_000, ns % 1_000_000_000)


def vector3(xyz: Sequence[float] | npt.NDArray[np.float64]) -> fm.Vector3:
    return fm.Vector3(x=float(xyz[0]), y=float(xyz[1]), z=float(xyz[2]))


def quaternion(q: Sequence[float]) -> fm.Quaternion:
    return fm.Quaternion(x=float(q[0]), y=float(q[1]), z=float(q[2]), w=float(q[3]))


def color(rgba: Sequence[float]) -> fm.Color:
    return fm.Color(r=rgba[0], g=rgba[1], b=rgba[2], a=rgba[3])


def frame_transform(
    t_s: float, parent: str, child: str, matrix: npt.ArrayLike
) -> fm.FrameTransform:
    m = np.asarray(matrix, dtype=float)
    return fm.FrameTransform(
        timestamp=timestamp(t_s),
        parent_frame_id=parent,
        child_frame_id=child,
        translation=vector3(m[:3, 3]),
        rotation=quaternion(matrix_quaternion(m[:3, :3])),
    )
