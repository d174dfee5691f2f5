"""Back-projection of depth pixels to 3D points in the odom frame (vectorised)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import numpy.typing as npt

from gcvln.types import CameraIntrinsics, Pose3D, RgbdFrame


@lru_cache(maxsize=8)
def pixel_rays(
    intrinsics: CameraIntrinsics, stride: int = 1, row_stride: int | None = None
) -> npt.NDArray[np.float32]:
    """Optical-frame ray directions (H', W', 3) with unit z for every `stride`-th pixel
    (every `row_stride`-th row, default the same).

    Pixel (u, v) covers [u, u+1) x [v, v+1) in image coordinates; its centre is at u + 0.5, which
    is why a principal point of W/2 lies on the image centre.
    """
    us = np.arange(0, intrinsics.width, stride, dtype=np.float32) + 0.5
    vs = np.arange(0, intrinsics.height, row_stride or stride, dtype=np.float32) + 0.5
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
    return backproject_image(frame, stride, min_depth_m, max_depth_m).select(mask)


@dataclass(frozen=True, eq=False)
class PointImage:
    """Odom-frame points of every `row_stride`-th row and `stride`-th column, image-shaped
    (H', W'), with a validity mask."""

    x: npt.NDArray[np.float32]
    y: npt.NDArray[np.float32]
    z: npt.NDArray[np.float32]
    valid: npt.NDArray[np.bool_]
    stride: int
    width: int
    row_stride: int = 0  # 0: same as stride

    def select(
        self,
        mask: npt.NDArray[np.bool_] | None = None,
        box_xyxy: tuple[float, float, float, float] | None = None,
    ) -> PointCloud:
        """The valid points, inside a full-resolution `mask` if given. `box_xyxy` (pixels) is a
        box known to hold the whole mask: only that window is scanned."""
        rs, cs = self.row_stride or self.stride, self.stride
        h, w = self.valid.shape
        r0, r1, c0, c1 = 0, h, 0, w
        if box_xyxy is not None:
            x0, y0, x1, y1 = box_xyxy
            r0, r1 = max(int(y0) // rs, 0), min(-(-math.ceil(y1) // rs), h)
            c0, c1 = max(int(x0) // cs, 0), min(-(-math.ceil(x1) // cs), w)
        keep = self.valid[r0:r1, c0:c1]
        if mask is not None:
            keep = keep & mask[r0 * rs : r1 * rs : rs, c0 * cs : c1 * cs : cs]
        # Row-major order, as np.nonzero gives it; one flat gather per coordinate is several
        # times faster than three (rows, cols) fancy-index gathers.
        rows, cols = np.divmod(np.flatnonzero(keep), keep.shape[1])
        rows += r0
        cols += c0
        flat = rows * w + cols
        xyz = np.empty((flat.shape[0], 3), dtype=np.result_type(self.x, self.y, self.z))
        for k, coord in enumerate((self.x, self.y, self.z)):
            xyz[:, k] = coord.reshape(-1)[flat]
        pixel_index = (rows.astype(np.int64) * rs) * self.width + cols * cs
        return PointCloud(xyz, pixel_index)


def backproject_image(
    frame: RgbdFrame,
    stride: int = 1,
    min_depth_m: float = 0.1,
    max_depth_m: float = 20.0,
    row_stride: int | None = None,
) -> PointImage:
    """Back-project the whole (strided) depth image at once; callers pick points by mask."""
    rs = row_stride or stride
    depth = frame.depth_m[::rs, ::stride]
    with np.errstate(invalid="ignore"):
        valid = np.isfinite(depth) & (depth >= min_depth_m) & (depth <= max_depth_m)
    d = np.where(valid, depth, 0.0).astype(np.float32, copy=False)
    rays = pixel_rays(frame.intrinsics, stride, rs)
    xr = rays[0, :, 0][None, :]
    yr = rays[:, 0, 1][:, None]
    rot, t = camera_to_odom(frame.camera_pose)
    # Optical point (d*xr, d*yr, d): each odom coordinate is one broadcast linear combination.
    out = []
    for k in range(3):
        out.append((d * (rot[k, 0] * xr + rot[k, 1] * yr + rot[k, 2]) + t[k]).astype(np.float32))
    return PointImage(out[0], out[1], out[2], valid, stride, frame.intrinsics.width, rs)
