"""Map quality against ground truth: occupancy IoU with a cell tolerance."""

from __future__ import annotations

import cv2
import numpy as np
import numpy.typing as npt

BoolArray = npt.NDArray[np.bool_]


def dilate(mask: BoolArray, cells: int) -> BoolArray:
    """Grow a mask by `cells` in the 8-neighbourhood sense (a square of side 2 * cells + 1)."""
    if cells <= 0:
        return mask.copy()
    kernel = np.ones((2 * cells + 1, 2 * cells + 1), dtype=np.uint8)
    return cv2.dilate(mask.astype(np.uint8), kernel) > 0


def tolerant_iou(
    estimate: BoolArray,
    truth: BoolArray,
    tolerance_cells: int = 1,
    region: BoolArray | None = None,
) -> float:
    """IoU where a cell counts as matched if the other map has one within tolerance_cells.

    Intersection: true cells with an estimated cell nearby; union: all true cells plus the
    estimated cells with no true cell nearby. Only cells in `region` are compared. 1.0 when both
    are empty.
    """
    if estimate.shape != truth.shape:
        raise ValueError(f"estimate {estimate.shape} and truth {truth.shape} differ in shape")
    est, tru = estimate, truth
    if region is not None:
        est, tru = est & region, tru & region
    hit = tru & dilate(est, tolerance_cells)
    false_pos = est & ~dilate(tru, tolerance_cells)
    union = int(tru.sum()) + int(false_pos.sum())
    return 1.0 if union == 0 else float(hit.sum()) / union
