"""Back-projection of depth pixels to 3D points in the odom frame (vectorised)."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import numpy.typing as npt

from gcvln.types import CameraIntrinsics, Pose3D, RgbdFrame


@lru_cache(maxsize=8)
def pixel_rays(intrinsics: CameraIntrinsics, stride: int = 1) -> npt.NDArray[np.float32]:
    """Optical-frame ray directions (H', W', 3) with unit z for every `stride`-th pixel.

    Pixel (u, v) covers [u, u+1) x [v, v+1) in image coordinates; its centre is at u + 0.5, which
    is why a principal point of W/2 lies on the image centre.
    """
    us = np.arange(0, intrinsics.width, stride, dtype=np.float32) + 0.5
    vs = np.arange(0, intrinsics.height, stride, dtype=np.float32) + 0.5
    x = (us - intrinsics.cx) / intrinsics.fx
    y = (vs - intrinsics.cy) / intrinsics.fy
    rays = np.empty((vs.size, us.size, 3), dtype=np.float32)
    rays[..., 0] = x[None, :]
    rays[..., 1] = y[:, None]
    rays[..., 2] = 1.0
    rays.setflags(write=False)
    return rays


@dataclass(frozen=True, eq=False)
class PointCloud:
    """Points (N, 3) in the odom frame (metres), with the flat pixel index (v * W + u) of each."""

    xyz: npt.NDArray[np.float32]
    pixel_index: npt.NDArray[np.int64]


def camera_to_odom(pose: Pose3D) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float32]]:
    """Rotation (3, 3) and translation (3,) taking optical-frame points into the odom frame."""
    return (
        pose.rotation_matrix().astype(np.float32),
        np.asarray(pose.position, dtype=np.float32),
    )


def backproject(
    frame: RgbdFrame,
    stride: int = 1,
    min_depth_m: float = 0.1,
    max_depth_m: float = 20.0,
    mask: npt.NDArray[np.bool_] | None = None,
) -> PointCloud:
    """Valid depth pixels (optionally only those in `mask`) as odom-frame points.

    Pixels with depth 0, NaN, or outside [min_depth_m, max_depth_m] give no point.
    """
    depth = frame.depth_m[::stride, ::stride]
    valid = np.isfinite(depth) & (depth >= min_depth_m) & (depth <= max_depth_m)
    if mask is not None:
        valid &= mask[::stride, ::stride]
    rows, cols = np.nonzero(valid)
    z = depth[rows, cols].astype(np.float32)
    rays = pixel_rays(frame.intrinsics, stride)[rows, cols]
    cam = rays * z[:, None]
    rot, trans = camera_to_odom(frame.camera_pose)
    xyz = cam @ rot.T + trans
    pixel_index = (rows.astype(np.int64) * stride) * frame.intrinsics.width + cols * stride
    return PointCloud(xyz.astype(np.float32, copy=False), pixel_index)
