"""Detection masks trimmed where they bleed past the object's outline onto the background.

A segmenter's mask edge is off by a pixel or two; where it spills over the silhouette, the
spilled pixels see whatever lies behind the object (the wall it stands against, the floor, the
room through a door) and would add that surface to the object on the map. Such a pixel is
farther than the object's own pixels next to it, so a mask pixel is dropped when a mask pixel
within `edge_px` of it is nearer by more than the tolerance. Depth in metres along the optical
axis; masks H x W.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
from scipy import ndimage


def trim_bleed(
    mask: npt.NDArray[np.bool_],
    depth_m: npt.NDArray[np.floating],
    edge_px: int,
    tolerance_m: float = 0.15,
    tolerance_ratio: float = 0.03,
    box_xyxy: tuple[float, float, float, float] | None = None,
) -> npt.NDArray[np.bool_]:
    """`mask` without its pixels that lie well behind a mask pixel within `edge_px` (depth
    farther by more than tolerance_m + tolerance_ratio x depth). Pixels without depth stay (they
    give no point anyway). `box_xyxy` (pixels) bounds the mask, so only that window is
    filtered. edge_px <= 0 returns the mask unchanged."""
    if edge_px <= 0 or not mask.any():
        return mask
    h, w = mask.shape
    if box_xyxy is None:
        rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
        r0, r1, c0, c1 = int(rows[0]), int(rows[-1]) + 1, int(cols[0]), int(cols[-1]) + 1
    else:
        x0, y0, x1, y1 = box_xyxy
        r0, r1 = max(int(y0), 0), min(int(np.ceil(y1)), h)
        c0, c1 = max(int(x0), 0), min(int(np.ceil(x1)), w)
    window = mask[r0:r1, c0:c1]
    depth = np.asarray(depth_m[r0:r1, c0:c1], dtype=np.float64)
    with np.errstate(invalid="ignore"):
        has_depth = np.isfinite(depth) & (depth > 0.0)
    near = np.where(window & has_depth, depth, np.inf)
    size = 2 * edge_px + 1
    nearest = ndimage.minimum_filter(near, size=size, mode="constant", cval=np.inf)
    behind = window & has_depth & (depth > nearest + tolerance_m + tolerance_ratio * depth)
    if not behind.any():
        return mask
    out = mask.copy()
    out[r0:r1, c0:c1] = window & ~behind
    return out
