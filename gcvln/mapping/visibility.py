"""Whether a mapped object was in clear view of a camera frame: a frame the detector should
have reported it in.

A real open-vocabulary detector misses objects and reports things that are not there; an
instance's existence is judged by how often it was reported when it was plainly in view (near,
whole in the image, not hidden behind something nearer, large enough), not by how often it was
reported at all. Odom frame, metres; images in the optical convention.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from gcvln.mapping.projection import camera_to_odom
from gcvln.types import RgbdFrame


@dataclass(frozen=True)
class ViewCheck:
    """When an instance counts as in clear view of a frame."""

    max_range_m: float = 4.0  # from the camera to the instance's nearest sample point
    min_in_image: float = 0.8  # of its sample points inside the image (border_px in)
    min_unoccluded: float = 0.6  # of those, with no nearer depth return in front of them
    occlusion_tolerance_m: float = 0.2  # plus occlusion_tolerance_ratio x the point's depth
    occlusion_tolerance_ratio: float = 0.05
    min_size_px: float = 24.0  # the instance's largest extent as seen, in pixels
    border_px: int = 4
    sample_points: int = 48


def sample_points(points_xyz: npt.NDArray[np.floating], count: int) -> npt.NDArray[np.floating]:
    """At most `count` of the points, evenly spread over their order (deterministic)."""
    n = points_xyz.shape[0]
    if n <= count:
        return points_xyz
    return points_xyz[np.linspace(0, n - 1, count).astype(np.int64)]


def in_clear_view(points_xyz: npt.NDArray[np.floating], frame: RgbdFrame, check: ViewCheck) -> bool:
    """True when the instance with these odom-frame points was plainly visible in `frame`
    (camera pose at capture): near, whole in the image, unoccluded and large enough."""
    pts = sample_points(np.asarray(points_xyz, dtype=np.float64), check.sample_points)
    if pts.shape[0] == 0:
        return False
    rot, t = camera_to_odom(frame.camera_pose)
    cam = (pts - t.astype(np.float64)) @ rot.astype(np.float64)  # odom -> optical
    z = cam[:, 2]
    ahead = z > 0.1
    if not ahead.all():
        return False
    if float(np.min(np.linalg.norm(cam, axis=1))) > check.max_range_m:
        return False
    k = frame.intrinsics
    u = k.fx * cam[:, 0] / z + k.cx
    v = k.fy * cam[:, 1] / z + k.cy
    b = check.border_px
    inside = (u >= b) & (u < k.width - b) & (v >= b) & (v < k.height - b)
    if float(inside.mean()) < check.min_in_image:
        return False
    span_px = max(float(np.ptp(u)), float(np.ptp(v)))
    if span_px < check.min_size_px:
        return False
    cols = u[inside].astype(np.int64)
    rows = v[inside].astype(np.int64)
    depth = frame.depth_m[rows, cols].astype(np.float64)
    zi = z[inside]
    tolerance = check.occlusion_tolerance_m + check.occlusion_tolerance_ratio * zi
    # No return (0 or NaN) hides nothing; a return well in front of the point does.
    with np.errstate(invalid="ignore"):
        hidden = np.isfinite(depth) & (depth > 0.0) & (depth < zi - tolerance)
    return float(1.0 - hidden.mean()) >= check.min_unoccluded
