"""A ROS map_server map (YAML + PGM/PNG image) as walls: occupied cells merged into boxes.

The YAML's keys are map_server's: image (relative to the YAML), resolution (m per cell), origin
([x, y, yaw]: the pose of the image's lower-left pixel in the world frame), occupied_thresh,
free_thresh, negate, and optionally mode (trinary, scale or raw). A pixel p in 0..255 is
occupied when its occupancy (255 - p) / 255 (p / 255 with negate) exceeds occupied_thresh; in
raw mode the pixel is the occupancy in percent. Image row 0 is the map's top (largest y).
Only occupied cells become walls: free and unknown cells are floor.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from testbench.errors import BadInputError
from testbench.world.layout import WallSegment

MODES = ("trinary", "scale", "raw")
MAX_CELLS = 4000 * 4000  # a 200 m square at 5 cm: anything larger is not a building


class RosMapError(BadInputError):
    """A map that cannot be used; the message names the map file and what is wrong."""


@dataclass(frozen=True, eq=False)
class RosMap:
    """An occupancy map: occupied[row, col] with row 0 at the top (largest y) as in the image,
    resolution_m per cell, origin_xy_yaw the pose of the lower-left corner of the image."""

    yaml_path: Path
    image_path: Path
    resolution_m: float
    origin_xy_yaw: tuple[float, float, float]
    occupied: npt.NDArray[np.bool_]

    @property
    def shape(self) -> tuple[int, int]:
        rows, cols = self.occupied.shape
        return int(rows), int(cols)

    def cell_of(self, xy: tuple[float, float]) -> tuple[int, int] | None:
        """The (row, col) of the cell holding world point xy, or None outside the image."""
        x0, y0, yaw = self.origin_xy_yaw
        dx, dy = xy[0] - x0, xy[1] - y0
        c, s = math.cos(yaw), math.sin(yaw)
        u, v = c * dx + s * dy, -s * dx + c * dy  # in the map's own axes
        col, row_from_bottom = math.floor(u / self.resolution_m), math.floor(v / self.resolution_m)
        rows, cols = self.shape
        if not (0 <= col < cols and 0 <= row_from_bottom < rows):
            return None
        return rows - 1 - row_from_bottom, col

    def is_occupied(self, xy: tuple[float, float]) -> bool:
        cell = self.cell_of(xy)
        return cell is not None and bool(self.occupied[cell])


def load_ros_map(yaml_path: Path | str) -> RosMap:
    """Read a map_server YAML and its image; RosMapError for anything unusable."""
    import cv2
    import yaml

    path = Path(yaml_path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise RosMapError(f"map {path}: cannot read it ({exc.strerror})") from exc
    except UnicodeDecodeError as exc:
        raise RosMapError(f"map {path}: not a text file ({exc})") from exc
    try:
        meta = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise RosMapError(f"map {path}: not a readable map_server YAML ({exc})") from exc
    if not isinstance(meta, dict):
        raise RosMapError(f"map {path}: a map_server YAML is a mapping (image, resolution, ...)")
    for key in ("image", "resolution", "origin"):
        if key not in meta:
            raise RosMapError(f"map {path}: missing key '{key}'")
    resolution = _number(path, meta, "resolution")
    if not resolution > 0:
        raise RosMapError(f"map {path}: resolution must be positive, got {resolution:g}")
    origin = meta["origin"]
    if (
        not isinstance(origin, list)
        or len(origin) not in (2, 3)
        or not all(_is_number(v) for v in origin)
    ):
        raise RosMapError(f"map {path}: origin must be [x, y, yaw] in metres and radians")
    x0, y0 = float(origin[0]), float(origin[1])
    yaw = float(origin[2]) if len(origin) == 3 else 0.0
    occupied_thresh = _number(path, meta, "occupied_thresh", 0.65)
    free_thresh = _number(path, meta, "free_thresh", 0.196)
    if not 0.0 <= free_thresh <= occupied_thresh <= 1.0:
        raise RosMapError(
            f"map {path}: need 0 <= free_thresh <= occupied_thresh <= 1, got "
            f"{free_thresh:g} and {occupied_thresh:g}"
        )
    negate = meta.get("negate", 0)
    if negate not in (0, 1, True, False):
        raise RosMapError(f"map {path}: negate must be 0 or 1, got {negate!r}")
    mode = meta.get("mode", "trinary")
    if mode not in MODES:
        raise RosMapError(f"map {path}: mode must be one of {', '.join(MODES)}, got {mode!r}")
    image_path = (path.parent / str(meta["image"])).resolve()
    if not image_path.is_file():
        raise RosMapError(f"map {path}: its image {image_path} does not exist")
    pixels = cv2.imread(str(image_path), cv2.IMREAD_GRAYSCALE)
    if pixels is None or pixels.ndim != 2 or pixels.size == 0:
        raise RosMapError(f"map {path}: its image {image_path} is not a PGM or PNG OpenCV reads")
    if pixels.size > MAX_CELLS:
        raise RosMapError(
            f"map {path}: {pixels.shape[1]} x {pixels.shape[0]} cells is larger than a building "
            f"({MAX_CELLS} cells at most)"
        )
    values = pixels.astype(np.float64)
    if mode == "raw":
        occupied = values > occupied_thresh * 100.0
    else:
        occupancy = values / 255.0 if negate else (255.0 - values) / 255.0
        occupied = occupancy > occupied_thresh
    return RosMap(path, image_path, resolution, (x0, y0, yaw), occupied)


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def _number(path: Path, meta: dict[str, Any], key: str, default: float | None = None) -> float:
    value = meta.get(key, default)
    if value is None or not _is_number(value):
        raise RosMapError(f"map {path}: {key} must be a number, got {value!r}")
    return float(value)


def occupied_boxes(occupied: npt.NDArray[np.bool_]) -> list[tuple[int, int, int, int]]:
    """Occupied cells as rectangles (row0, row1, col0, col1), inclusive, covering every occupied
    cell once: runs along each row, merged downwards while the next row has the same run."""
    open_boxes: dict[tuple[int, int], int] = {}  # (col0, col1) -> first row
    boxes: list[tuple[int, int, int, int]] = []
    rows = occupied.shape[0]
    for r in range(rows + 1):
        runs = set(_runs(occupied[r])) if r < rows else set()
        for span in list(open_boxes):
            if span not in runs:
                boxes.append((open_boxes.pop(span), r - 1, span[0], span[1]))
        for span in runs:
            open_boxes.setdefault(span, r)
    return sorted(boxes)


def _runs(row: npt.NDArray[np.bool_]) -> list[tuple[int, int]]:
    padded = np.concatenate([[False], row, [False]]).astype(np.int8)
    edges = np.flatnonzero(np.diff(padded))
    return [(int(a), int(b) - 1) for a, b in zip(edges[::2], edges[1::2], strict=True)]


def map_walls(ros_map: RosMap, height_m: float) -> list[WallSegment]:
    """One wall box per merged rectangle of occupied cells, from the floor to height_m, in the
    world frame (the origin's yaw turns the map about its lower-left corner)."""
    rows, _ = ros_map.shape
    res = ros_map.resolution_m
    x0, y0, yaw = ros_map.origin_xy_yaw
    c, s = math.cos(yaw), math.sin(yaw)
    walls = []
    for r0, r1, c0, c1 in occupied_boxes(ros_map.occupied):
        u0, u1 = c0 * res, (c1 + 1) * res
        v0, v1 = (rows - 1 - r1) * res, (rows - r0) * res
        width, depth = u1 - u0, v1 - v0
        um, vm = (u0 + u1) / 2, (v0 + v1) / 2
        centre = (x0 + c * um - s * vm, y0 + s * um + c * vm)
        # the segment runs along the box's longer side; the shorter one is its thickness
        if width >= depth:
            axis, half, thickness = (c, s), width / 2, depth
        else:
            axis, half, thickness = (-s, c), depth / 2, width
        start = (centre[0] - axis[0] * half, centre[1] - axis[1] * half)
        end = (centre[0] + axis[0] * half, centre[1] + axis[1] * half)
        walls.append(WallSegment(start, end, thickness, 0.0, float(height_m)))
    return walls


__all__ = ["RosMap", "RosMapError", "load_ros_map", "map_walls", "occupied_boxes"]
