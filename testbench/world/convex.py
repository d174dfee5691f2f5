"""Convex polygons in the plane: how deep two overlap, their intersection, and its extent.

Polygons are tuples of (x, y) vertices in metres, counter-clockwise, convex: the footprints of
testbench.world.layout (rectangles and ellipse approximations). Pure geometry.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

XY = tuple[float, float]
Polygon = Sequence[XY]

_EPS = 1e-12


@dataclass(frozen=True)
class Penetration:
    """How far polygon b must move along unit `direction_xy` (metres) to stop overlapping a."""

    depth_m: float
    direction_xy: XY


def penetration(a: Polygon, b: Polygon) -> Penetration | None:
    """The shortest move of b out of a (separating axis theorem); None when they do not overlap.

    Touching polygons (depth 0) do not overlap.
    """
    best: Penetration | None = None
    for axis in _axes(a, b):
        a_lo, a_hi = _project(a, axis)
        b_lo, b_hi = _project(b, axis)
        overlap = min(a_hi, b_hi) - max(a_lo, b_lo)
        if overlap <= 0.0:
            return None
        # b leaves a through whichever side of a's projection needs the shorter move
        out_high, out_low = a_hi - b_lo, b_hi - a_lo
        depth, sign = (out_high, 1.0) if out_high <= out_low else (out_low, -1.0)
        if best is None or depth < best.depth_m:
            best = Penetration(depth, (axis[0] * sign, axis[1] * sign))
    return best


def intersection(a: Polygon, b: Polygon) -> tuple[XY, ...]:
    """The intersection of two convex counter-clockwise polygons (empty tuple when none)."""
    out: list[XY] = list(a)
    n = len(b)
    for k in range(n):
        if not out:
            break
        p, q = b[k], b[(k + 1) % n]
        out = _clip(out, p, q)
    return tuple(out)


def extent_xy(polygon: Polygon) -> tuple[float, float]:
    """Width in x and depth in y of the polygon's axis-aligned bounding box, metres."""
    if not polygon:
        return (0.0, 0.0)
    xs, ys = [v[0] for v in polygon], [v[1] for v in polygon]
    return (max(xs) - min(xs), max(ys) - min(ys))


Box = tuple[float, float, float, float]  # min x, min y, max x, max y


def bounding_box(polygon: Polygon) -> Box:
    """(min x, min y, max x, max y) of a polygon, metres."""
    xs, ys = [v[0] for v in polygon], [v[1] for v in polygon]
    return (min(xs), min(ys), max(xs), max(ys))


def boxes_overlap(a: Box, b: Box) -> bool:
    """Whether two boxes share some area (touching edges do not)."""
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


class BoxIndex:
    """Boxes hashed into square cells of `cell_m`, to find those near a box without looking
    at every one. A box over more than `max_cells_per_side` cells (a long wall) is kept in a
    list that every query scans."""

    def __init__(self, cell_m: float, max_cells_per_side: int = 32) -> None:
        self.cell_m = cell_m
        self.max_cells_per_side = max_cells_per_side
        self._boxes: dict[int, Box] = {}
        self._cells: dict[tuple[int, int], list[int]] = {}
        self._large: list[int] = []

    def insert(self, key: int, box: Box) -> None:
        self._boxes[key] = box
        cells = self._cell_range(box)
        if cells is None:
            self._large.append(key)
            return
        (i0, i1), (j0, j1) = cells
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                self._cells.setdefault((i, j), []).append(key)

    def near(self, box: Box) -> list[int]:
        """The keys of the boxes that overlap `box`, in ascending order."""
        cells = self._cell_range(box)
        if cells is None:
            keys: set[int] = set(self._boxes)
        else:
            keys = set(self._large)
            (i0, i1), (j0, j1) = cells
            for i in range(i0, i1 + 1):
                for j in range(j0, j1 + 1):
                    keys.update(self._cells.get((i, j), ()))
        return sorted(k for k in keys if boxes_overlap(self._boxes[k], box))

    def _cell_range(self, box: Box) -> tuple[tuple[int, int], tuple[int, int]] | None:
        c = self.cell_m
        i0, i1 = math.floor(box[0] / c), math.floor(box[2] / c)
        j0, j1 = math.floor(box[1] / c), math.floor(box[3] / c)
        if max(i1 - i0, j1 - j0) >= self.max_cells_per_side:
            return None
        return (i0, i1), (j0, j1)


def cell_size_m(boxes: Sequence[Box], lo_m: float = 0.05, hi_m: float = 50.0) -> float:
    """A BoxIndex cell for these boxes: twice the median of their longer sides, bounded."""
    if not boxes:
        return hi_m
    sides = sorted(max(b[2] - b[0], b[3] - b[1]) for b in boxes)
    return min(hi_m, max(lo_m, 2.0 * sides[len(sides) // 2]))


def _axes(a: Polygon, b: Polygon) -> list[XY]:
    """The edge normals of a and b, each direction once (a rectangle has two)."""
    axes: list[XY] = []
    for polygon in (a, b):
        n = len(polygon)
        for k in range(n):
            (x0, y0), (x1, y1) = polygon[k], polygon[(k + 1) % n]
            length = math.hypot(x1 - x0, y1 - y0)
            if length <= _EPS:
                continue
            axis = ((y1 - y0) / length, -(x1 - x0) / length)
            if all(abs(axis[0] * o[1] - axis[1] * o[0]) > 1e-9 for o in axes):
                axes.append(axis)
    return axes


def _project(polygon: Polygon, axis: XY) -> tuple[float, float]:
    values = [v[0] * axis[0] + v[1] * axis[1] for v in polygon]
    return min(values), max(values)


def _clip(polygon: list[XY], p: XY, q: XY) -> list[XY]:
    """The part of `polygon` left of the directed line p -> q (Sutherland-Hodgman)."""

    def side(v: XY) -> float:
        return (q[0] - p[0]) * (v[1] - p[1]) - (q[1] - p[1]) * (v[0] - p[0])

    out: list[XY] = []
    n = len(polygon)
    for k in range(n):
        cur, nxt = polygon[k], polygon[(k + 1) % n]
        s_cur, s_nxt = side(cur), side(nxt)
        if s_cur >= 0.0:
            out.append(cur)
        if (s_cur >= 0.0) != (s_nxt >= 0.0):
            t = s_cur / (s_cur - s_nxt)
            out.append((cur[0] + t * (nxt[0] - cur[0]), cur[1] + t * (nxt[1] - cur[1])))
    return out


__all__ = [
    "Box",
    "BoxIndex",
    "Penetration",
    "bounding_box",
    "boxes_overlap",
    "cell_size_m",
    "extent_xy",
    "intersection",
    "penetration",
]
