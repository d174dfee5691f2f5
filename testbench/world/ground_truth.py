"""Ground truth of a layout: occupancy grid, inflated free space, geodesic distance and path.

World frame x east, y north, metres. Cells are 5 cm by default (gcvln.geometry.GridFrame: row
grows with y, column with x). A cell is occupied when its centre lies within half a cell of a
wall, an open door leaf or a motion-blocking object (so thin walls never leak); the inflated
grid also blocks every cell whose centre is closer than the robot's footprint radius to an
occupied cell's centre. Geodesic distances come from the Fast Marching Method (scikit-fmm,
second order) on the free cells of the inflated grid; shortest paths descend that field over
8-connected cells and are then shortened by line-of-sight pulling into a polyline.
"""

from __future__ import annotations

import functools
import heapq
import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt
import skfmm
from scipy import ndimage

from gcvln.geometry.grid import GridFrame
from testbench.world.layout import Layout, Polygon

log = logging.getLogger(__name__)

CELL_M = 0.05
XY = tuple[float, float]
BoolGrid = npt.NDArray[np.bool_]
FloatGrid = npt.NDArray[np.float64]
_REFINE_WINDOW = 30  # cells
_NEIGHBOURS = tuple((dr, dc) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if (dr, dc) != (0, 0))


@dataclass(frozen=True, eq=False)
class GroundTruth:
    """Occupancy of one layout for one robot size; distance fields are cached per goal."""

    frame: GridFrame
    occupied: BoolGrid  # (rows, cols): walls, leaves, blocking objects
    blocked: BoolGrid  # occupied, inflated by the footprint radius, plus the grid's border
    footprint_radius_m: float
    _fields: dict[tuple[int, int], FloatGrid] = field(default_factory=dict, repr=False)

    @property
    def free(self) -> BoolGrid:
        return ~self.blocked

    def is_free(self, xy: Sequence[float]) -> bool:
        cell = self.frame.to_cell(np.asarray(xy[:2], dtype=float))
        return bool(self.frame.inside(cell)) and not bool(self.blocked[cell[0], cell[1]])

    def snap(self, xy: Sequence[float]) -> tuple[int, int] | None:
        """The point's cell if free, else the nearest free cell within one cell; else None."""
        cell = self.frame.to_cell(np.asarray(xy[:2], dtype=float))
        r0, c0 = int(cell[0]), int(cell[1])
        best: tuple[float, tuple[int, int]] | None = None
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                r, c = r0 + dr, c0 + dc
                if not (0 <= r < self.frame.shape[0] and 0 <= c < self.frame.shape[1]):
                    continue
                if self.blocked[r, c]:
                    continue
                if (dr, dc) == (0, 0):
                    return (r, c)
                centre = self.frame.to_xy(np.array([r, c]))
                d = math.hypot(centre[0] - xy[0], centre[1] - xy[1])
                if d <= self.frame.cell_m * 1.5 and (best is None or d < best[0]):
                    best = (d, (r, c))
        return None if best is None else best[1]

    def distance_field(self, goal_xy: Sequence[float]) -> FloatGrid:
        """Geodesic distance (m) from every cell centre to goal_xy; inf where unreachable.

        Raises ValueError when the goal is not within one cell of free space.
        """
        goal_cell = self.snap(goal_xy)
        if goal_cell is None:
            raise ValueError(f"goal {_fmt(goal_xy)} is not in free space")
        cached = self._fields.get(goal_cell)
        if cached is not None:
            return cached
        source = self.frame.to_xy(np.array(goal_cell))
        X, Y = self.frame.cell_centres()
        r0 = self.frame.cell_m
        phi = np.hypot(X - source[0], Y - source[1]) - r0
        masked = np.ma.MaskedArray(phi, mask=self.blocked)
        dist = skfmm.distance(masked, dx=self.frame.cell_m, order=2)
        out = np.ma.filled(np.ma.asarray(dist) + r0, np.inf).astype(np.float64)
        out[self.blocked] = np.inf
        out[goal_cell] = 0.0
        self._fields[goal_cell] = out
        return out

    def geodesic_distance(self, start_xy: Sequence[float], goal_xy: Sequence[float]) -> float:
        """Shortest collision-free travel distance (m) from start to goal; inf if none.

        Points not within one cell of free space give inf.
        """
        start_cell, goal_cell = self.snap(start_xy), self.snap(goal_xy)
        if start_cell is None or goal_cell is None:
            return math.inf
        dist = self.distance_field(goal_xy)
        d = float(dist[start_cell])
        if not math.isfinite(d):
            return math.inf
        s = self.frame.to_xy(np.array(start_cell))
        g = self.frame.to_xy(np.array(goal_cell))
        return (
            d
            + math.hypot(s[0] - start_xy[0], s[1] - start_xy[1])
            + math.hypot(g[0] - goal_xy[0], g[1] - goal_xy[1])
        )

    def shortest_path(self, start_xy: Sequence[float], goal_xy: Sequence[float]) -> list[XY]:
        """The geodesic shortest path as a polyline [start, waypoints..., goal]; [] if none."""
        start_cell, goal_cell = self.snap(start_xy), self.snap(goal_xy)
        if start_cell is None or goal_cell is None:
            return []
        dist = self.distance_field(goal_xy)
        if not math.isfinite(dist[start_cell]):
            return []
        cells = _descend(dist, start_cell, goal_cell)
        if cells is None:
            log.debug("FMM descent stalled; falling back to Dijkstra")
            cells = _dijkstra(self.blocked, start_cell, goal_cell)
        if cells is None:
            return []
        kept = _pull_string(self.blocked, cells)
        pts = [tuple(map(float, self.frame.to_xy(np.array(c)))) for c in kept]
        out: list[XY] = [(float(start_xy[0]), float(start_xy[1]))]
        out += [(p[0], p[1]) for p in pts[1:-1]]
        out.append((float(goal_xy[0]), float(goal_xy[1])))
        return out


def ground_truth(layout: Layout, footprint_radius_m: float, cell_m: float = CELL_M) -> GroundTruth:
    """The (cached) ground truth of `layout` for a robot of `footprint_radius_m`.

    Obstacles are counted when they start below 2 m (door headers start at the door height and
    are left out; pictures do not block motion at all).
    """
    return _cached_ground_truth(layout, round(float(footprint_radius_m), 6), float(cell_m))


@functools.lru_cache(maxsize=32)
def _cached_ground_truth(layout: Layout, radius_m: float, cell_m: float) -> GroundTruth:
    pad = radius_m + 2 * cell_m
    frame = GridFrame.covering(layout.bounds_min_xy, layout.bounds_max_xy, cell_m, pad_m=pad)
    occupied = np.zeros(frame.shape, dtype=bool)
    for _, polygon in layout.obstacle_footprints(below_z_m=2.0):
        _fill_polygon(occupied, frame, polygon, grow_m=cell_m / 2)
    if occupied.any():
        clearance = ndimage.distance_transform_edt(~occupied) * cell_m
        blocked = clearance < radius_m - cell_m / 4
    else:
        blocked = occupied.copy()
    blocked[0, :] = blocked[-1, :] = True
    blocked[:, 0] = blocked[:, -1] = True
    return GroundTruth(frame, occupied, blocked, radius_m)


def reference_path(
    layout: Layout,
    start_xy: Sequence[float],
    goal_xy: Sequence[float],
    footprint_radius_m: float,
) -> list[XY]:
    """The format's default reference path: the geodesic shortest path as waypoints.

    Starts at start_xy and ends at goal_xy; [] when the goal cannot be reached.
    """
    return ground_truth(layout, footprint_radius_m).shortest_path(start_xy, goal_xy)


def path_length_m(points: Sequence[Sequence[float]]) -> float:
    return float(sum(math.dist(points[i], points[i + 1]) for i in range(len(points) - 1)))


# ---------------------------------------------------------------------------------------------


def _fill_polygon(grid: BoolGrid, frame: GridFrame, polygon: Polygon, grow_m: float) -> None:
    """Mark cells whose centres lie inside the convex polygon grown by grow_m (mitred)."""
    pts = np.asarray(polygon, dtype=float)
    lo = frame.to_cell(pts.min(axis=0) - grow_m)
    hi = frame.to_cell(pts.max(axis=0) + grow_m)
    r0, c0 = max(int(lo[0]), 0), max(int(lo[1]), 0)
    r1, c1 = min(int(hi[0]) + 1, frame.shape[0]), min(int(hi[1]) + 1, frame.shape[1])
    if r0 >= r1 or c0 >= c1:
        return
    xs = frame.origin_xy[0] + (np.arange(c0, c1) + 0.5) * frame.cell_m
    ys = frame.origin_xy[1] + (np.arange(r0, r1) + 0.5) * frame.cell_m
    X, Y = np.meshgrid(xs, ys)
    # Signed distance outside each edge; the orientation sign makes it work for CW or CCW.
    area = 0.5 * float(
        np.sum(pts[:, 0] * np.roll(pts[:, 1], -1) - np.roll(pts[:, 0], -1) * pts[:, 1])
    )
    sign = 1.0 if area > 0 else -1.0
    outside = np.full(X.shape, -np.inf)
    for k in range(len(pts)):
        a, b = pts[k], pts[(k + 1) % len(pts)]
        edge = b - a
        n = np.hypot(edge[0], edge[1])
        if n == 0:
            continue
        # Outward normal of a CCW polygon is (dy, -dx).
        nx, ny = sign * edge[1] / n, -sign * edge[0] / n
        outside = np.maximum(outside, (X - a[0]) * nx + (Y - a[1]) * ny)
    grid[r0:r1, c0:c1] |= outside <= grow_m


def _descend(
    dist: FloatGrid, start: tuple[int, int], goal: tuple[int, int]
) -> list[tuple[int, int]] | None:
    rows, cols = dist.shape
    path = [start]
    cell = start
    for _ in range(rows * cols):
        if cell == goal:
            return path
        best, best_d = None, dist[cell]
        for dr, dc in _NEIGHBOURS:
            r, c = cell[0] + dr, cell[1] + dc
            if 0 <= r < rows and 0 <= c < cols and dist[r, c] < best_d:
                best, best_d = (r, c), dist[r, c]
        if best is None:
            return None
        cell = best
        path.append(cell)
    return None


def _dijkstra(
    blocked: BoolGrid, start: tuple[int, int], goal: tuple[int, int]
) -> list[tuple[int, int]] | None:
    rows, cols = blocked.shape
    best = {start: 0.0}
    parent: dict[tuple[int, int], tuple[int, int]] = {}
    heap = [(0.0, start)]
    while heap:
        d, cell = heapq.heappop(heap)
        if cell == goal:
            out = [cell]
            while cell in parent:
                cell = parent[cell]
                out.append(cell)
            return out[::-1]
        if d > best.get(cell, math.inf):
            continue
        for dr, dc in _NEIGHBOURS:
            n = (cell[0] + dr, cell[1] + dc)
            if not (0 <= n[0] < rows and 0 <= n[1] < cols) or blocked[n]:
                continue
            nd = d + (math.sqrt(2.0) if dr and dc else 1.0)
            if nd < best.get(n, math.inf):
                best[n] = nd
                parent[n] = cell
                heapq.heappush(heap, (nd, n))
    return None


def _visible(blocked: BoolGrid, a: tuple[int, int], b: tuple[int, int]) -> bool:
    n = int(max(abs(b[0] - a[0]), abs(b[1] - a[1])) * 3) + 1
    rs = np.rint(np.linspace(a[0], b[0], n + 1)).astype(int)
    cs = np.rint(np.linspace(a[1], b[1], n + 1)).astype(int)
    return not bool(blocked[rs, cs].any())


def _pull_string(blocked: BoolGrid, cells: list[tuple[int, int]]) -> list[tuple[int, int]]:
    """Keep only the cells where the path must turn: each kept cell sees the next one.

    A greedy pass keeps the farthest cell seen from the last kept one; a refinement pass then
    moves each turn to the cell of the original path (between its neighbours) that gives the
    shortest polyline, or drops it when its neighbours see each other.
    """
    kept = [0]
    i = 0
    while i < len(cells) - 1:
        j = i + 1
        for k in range(len(cells) - 1, i, -1):
            if _visible(blocked, cells[i], cells[k]):
                j = k
                break
        kept.append(j)
        i = j
    for _ in range(3):
        changed = False
        n = 1
        while n < len(kept) - 1:
            a, b = cells[kept[n - 1]], cells[kept[n + 1]]
            if _visible(blocked, a, b):
                del kept[n]
                changed = True
                continue
            best_j, best_len = kept[n], _dist(a, cells[kept[n]]) + _dist(cells[kept[n]], b)
            # Turns move only locally: a window around the current one keeps this pass cheap.
            lo_j = max(kept[n - 1] + 1, kept[n] - _REFINE_WINDOW)
            for j in range(lo_j, min(kept[n + 1], kept[n] + _REFINE_WINDOW + 1)):
                length = _dist(a, cells[j]) + _dist(cells[j], b)
                if (
                    length < best_len - 1e-9
                    and _visible(blocked, a, cells[j])
                    and _visible(blocked, cells[j], b)
                ):
                    best_j, best_len = j, length
            if best_j != kept[n]:
                kept[n] = best_j
                changed = True
            n += 1
        if not changed:
            break
    return [cells[k] for k in kept]


def _dist(a: tuple[int, int], b: tuple[int, int]) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


def _fmt(p: Sequence[float]) -> str:
    return f"[{p[0]:g}, {p[1]:g}]"
