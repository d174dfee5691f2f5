"""Writes scenarios/maps/lab.pgm and lab.yaml: a SLAM-like map_server map of a corridor and two
rooms (0.1 m cells), deterministic, for the map_lab scenario.

Like a lidar SLAM map it has walls two to three cells thick with ragged faces, unknown space
(grey) outside the building and a few unobserved patches inside. Run from the repository root:
    python scripts/make_lab_map.py
"""

from __future__ import annotations

import math
from pathlib import Path

import cv2
import numpy as np

RESOLUTION_M = 0.1
ORIGIN_XY = (-0.5, -0.5)  # the image's lower-left corner in the world, m
SIZE_M = (13.0, 8.0)  # x, y
FREE, UNKNOWN, OCCUPIED = 254, 205, 0
WALL_M = 0.2
# wall centre lines (x0, y0, x1, y1), m, each extended by half its thickness at both ends so
# corners close; the corridor's north wall leaves two doorways 1.2 m clear (DOORWAYS_M)
WALLS_M = [
    (0.0, 0.0, 12.0, 0.0),  # outer south
    (0.0, 7.0, 12.0, 7.0),  # outer north
    (0.0, 0.0, 0.0, 7.0),  # outer west
    (12.0, 0.0, 12.0, 7.0),  # outer east
    (0.0, 2.2, 3.3, 2.2),  # corridor north, up to the lab's doorway
    (4.7, 2.2, 8.3, 2.2),  # between the doorways
    (9.7, 2.2, 12.0, 2.2),  # after the office's doorway
    (6.0, 2.2, 6.0, 7.0),  # lab | office
]
DOORWAYS_M = [(3.4, 4.6, 2.2), (8.4, 9.6, 2.2)]  # x0, x1 at y: kept clear of ragged cells
DOORWAY_CLEAR_M = 1.0
UNOBSERVED_M = [(1.0, 5.5, 1.6, 6.4), (10.2, 3.0, 10.9, 3.5)]  # x0, y0, x1, y1: never scanned


def _cells(x: float, y: float) -> tuple[int, int]:
    """The (row, col) of the cell holding world point (x, y); a point on a cell edge belongs
    to the cell above and to the right of it."""
    rows = round(SIZE_M[1] / RESOLUTION_M)
    col = math.floor(round((x - ORIGIN_XY[0]) / RESOLUTION_M, 6))
    row = rows - 1 - math.floor(round((y - ORIGIN_XY[1]) / RESOLUTION_M, 6))
    return row, col


def _near_a_doorway(x: float, y: float) -> bool:
    return any(
        abs(y - wy) < 0.5 and x0 - DOORWAY_CLEAR_M <= x <= x1 + DOORWAY_CLEAR_M
        for x0, x1, wy in DOORWAYS_M
    )


def make_map(seed: int = 5) -> np.ndarray:
    rng = np.random.default_rng(seed)
    rows, cols = round(SIZE_M[1] / RESOLUTION_M), round(SIZE_M[0] / RESOLUTION_M)
    image = np.full((rows, cols), UNKNOWN, np.uint8)
    r_top, c_left = _cells(0.0, 7.0)
    r_bottom, c_right = _cells(12.0, 0.0)
    image[r_top : r_bottom + 1, c_left : c_right + 1] = FREE  # the scanned inside
    half = WALL_M / 2
    for x0, y0, x1, y1 in WALLS_M:
        ra, ca = _cells(min(x0, x1) - half, max(y0, y1) + half - RESOLUTION_M / 2)
        rb, cb = _cells(max(x0, x1) + half - RESOLUTION_M / 2, min(y0, y1) - half)
        image[ra : rb + 1, ca : cb + 1] = OCCUPIED
        # ragged faces: a cell more here and there along the wall, as scan matching leaves
        horizontal = y0 == y1
        length = (cb - ca) if horizontal else (rb - ra)
        for k in rng.choice(max(length, 1), size=max(length // 6, 1), replace=False):
            if horizontal and _near_a_doorway(ORIGIN_XY[0] + (ca + k + 0.5) * RESOLUTION_M, y0):
                continue
            if horizontal:
                r = ra - 1 if rng.random() < 0.5 else rb + 1
                image[np.clip(r, 0, rows - 1), ca + k] = OCCUPIED
            else:
                c = ca - 1 if rng.random() < 0.5 else cb + 1
                image[ra + k, np.clip(c, 0, cols - 1)] = OCCUPIED
    for x0, y0, x1, y1 in UNOBSERVED_M:
        ra, ca = _cells(x0, y1)
        rb, cb = _cells(x1, y0)
        image[ra : rb + 1, ca : cb + 1] = UNKNOWN
    return image


def main() -> None:
    out = Path(__file__).resolve().parents[1] / "scenarios" / "maps"
    out.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(out / "lab.pgm"), make_map()):
        raise SystemExit("could not write lab.pgm")
    (out / "lab.yaml").write_text(
        "# A SLAM-like map of a corridor and two rooms (scripts/make_lab_map.py wrote it).\n"
        "image: lab.pgm\n"
        "mode: trinary\n"
        f"resolution: {RESOLUTION_M}\n"
        f"origin: [{ORIGIN_XY[0]}, {ORIGIN_XY[1]}, 0.0]\n"
        "negate: 0\n"
        "occupied_thresh: 0.65\n"
        "free_thresh: 0.25\n",
        encoding="utf-8",
    )
    print(f"wrote {out / 'lab.pgm'} and {out / 'lab.yaml'}")


if __name__ == "__main__":
    main()
