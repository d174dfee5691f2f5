"""Analytic RGB-D frames of axis-aligned boxes on a floor, with exact ground truth.

Used by tests and benchmarks to check the map against known geometry (odom frame, metres, floor
at z = 0) without a simulator.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from gcvln.mapping.projection import pixel_rays
from gcvln.types import CameraIntrinsics, Pose3D, RgbdFrame


@dataclass(frozen=True)
class Box:
    """An axis-aligned box from min_xyz to max_xyz (metres); instance_id labels its pixels."""

    min_xyz: tuple[float, float, float]
    max_xyz: tuple[float, float, float]
    instance_id: int = -1


def camera_pose(
    x: float, y: float, z: float, yaw_rad: float, pitch_down_rad: float = 0.0
) -> Pose3D:
    """The optical frame's pose in odom for a camera at (x, y, z) looking along yaw, tilted down
    by pitch_down_rad (optical z forward, x right, y down)."""
    cy, sy = math.cos(yaw_rad), math.sin(yaw_rad)
    cp, sp = math.cos(pitch_down_rad), math.sin(pitch_down_rad)
    forward = np.array([cy * cp, sy * cp, -sp])
    right = np.array([sy, -cy, 0.0])
    down = np.cross(forward, right)
    rot = np.stack([right, down, forward], axis=1)  # columns: optical axes in odom
    return Pose3D((x, y, z), _quat_from_matrix(rot))


def _quat_from_matrix(m: npt.NDArray[np.float64]) -> tuple[float, float, float, float]:
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        w, x, y, z = (
            0.25 * s,
            (m[2, 1] - m[1, 2]) / s,
            (m[0, 2] - m[2, 0]) / s,
            (m[1, 0] - m[0, 1]) / s,
        )
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2
        w, x, y, z = (
            (m[2, 1] - m[1, 2]) / s,
            0.25 * s,
            (m[0, 1] + m[1, 0]) / s,
            (m[0, 2] + m[2, 0]) / s,
        )
    elif m[1, 1] > m[2, 2]:
        s = math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2
        w, x, y, z = (
            (m[0, 2] - m[2, 0]) / s,
            (m[0, 1] + m[1, 0]) / s,
            0.25 * s,
            (m[1, 2] + m[2, 1]) / s,
        )
    else:
        s = math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2
        w, x, y, z = (
            (m[1, 0] - m[0, 1]) / s,
            (m[0, 2] + m[2, 0]) / s,
            (m[1, 2] + m[2, 1]) / s,
            0.25 * s,
        )
    return (float(x), float(y), float(z), float(w))


def render(
    boxes: list[Box],
    pose: Pose3D,
    intrinsics: CameraIntrinsics,
    max_depth_m: float = 20.0,
    stamp_s: float = 0.0,
) -> RgbdFrame:
    """Ray-cast the floor (z = 0) and the boxes; depth 0 where nothing is hit within range."""
    rays = pixel_rays(intrinsics, 1).reshape(-1, 3).astype(np.float64)
    rot = pose.rotation_matrix()
    origin = np.asarray(pose.position, dtype=float)
    dirs = rays @ rot.T  # odom-frame direction per unit optical depth
    t_best = np.full(dirs.shape[0], np.inf)
    seg = np.full(dirs.shape[0], -1, dtype=np.int32)
    axes = [np.ascontiguousarray(dirs[:, k]) for k in range(3)]
    with np.errstate(divide="ignore", invalid="ignore"):
        t_floor = np.where(axes[2] < 0, -origin[2] / axes[2], np.inf)
        t_best = np.minimum(t_best, t_floor)
        inv = [1.0 / np.where(np.abs(d) < 1e-12, 1e-12, d) for d in axes]
        for box in boxes:
            t_near = np.full(dirs.shape[0], -np.inf)
            t_far = np.full(dirs.shape[0], np.inf)
            for k in range(3):
                t1 = (box.min_xyz[k] - origin[k]) * inv[k]
                t2 = (box.max_xyz[k] - origin[k]) * inv[k]
                np.maximum(t_near, np.minimum(t1, t2), out=t_near)
                np.minimum(t_far, np.maximum(t1, t2), out=t_far)
            hit = (t_far >= t_near) & (t_near > 0) & (t_near < t_best)
            t_best[hit] = t_near[hit]
            seg[hit] = box.instance_id
    depth = np.where(t_best <= max_depth_m, t_best, 0.0).astype(np.float32)
    seg[depth == 0] = -1
    h, w = intrinsics.height, intrinsics.width
    rgb = np.zeros((h, w, 3), dtype=np.uint8)
    return RgbdFrame(
        rgb, depth.reshape(h, w), intrinsics, pose, stamp_s, seg.reshape(h, w).astype(np.int32)
    )


def occupancy_truth(
    boxes: list[Box],
    xs: npt.NDArray[np.float64],
    ys: npt.NDArray[np.float64],
    min_height_m: float,
    max_height_m: float,
) -> npt.NDArray[np.bool_]:
    """Cells (given their centre coordinates X, Y) whose centre lies in the footprint of a box
    that reaches into the obstacle heights."""
    out = np.zeros(xs.shape, dtype=bool)
    for b in boxes:
        if b.max_xyz[2] < min_height_m or b.min_xyz[2] > max_height_m:
            continue
        out |= (
            (xs >= b.min_xyz[0])
            & (xs <= b.max_xyz[0])
            & (ys >= b.min_xyz[1])
            & (ys <= b.max_xyz[1])
        )
    return out
