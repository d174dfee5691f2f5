"""Fast Marching planning on a grid: arrival-time field from a goal, path by gradient descent.

Cells are (row, col) of a `GridFrame`; points are odom-frame (x, y) in metres. Blocked cells are
masked out; unknown cells are passable but slower (their speed is 1 / unknown_cell_cost), so a
path through unknown space costs that factor more per metre.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt
import skfmm
from scipy import ndimage

from gcvln.geometry.grid import GridFrame
from gcvln.types import FloatArray

log = logging.getLogger(__name__)

BoolArray = npt.NDArray[np.bool_]
_EIGHT = np.ones((3, 3), dtype=bool)


@dataclass(frozen=True, eq=False)
class Plan:
    """A planned path: points (N, 2) in metres from start to goal.

    `goal_xy` is the goal actually planned to (snapped onto reachable space when the asked one is
    blocked or cut off); `snapped` says whether that happened; `cost_m` is the arrival time at the
    start in metres of free travel.
    """

    path_xy: FloatArray
    goal_xy: tuple[float, float]
    snapped: bool
    cost_m: float

    @property
    def length_m(self) -> float:
        if self.path_xy.shape[0] < 2:
            return 0.0
        return float(np.hypot(*np.diff(self.path_xy, axis=0).T).sum())


@dataclass(frozen=True, eq=False)
class ArrivalField:
    """Arrival time (metres of free travel) from a goal to every cell; inf where unreachable."""

    frame: GridFrame
    time_m: FloatArray
    goal_xy: tuple[float, float]

    def at(self, xy: tuple[float, float]) -> float:
        """Bilinear arrival time at a point, from the finite cells around it."""
        return _bilinear(self.time_m, self.frame, xy)


def _cell_of(frame: GridFrame, xy: tuple[float, float]) -> tuple[int, int]:
    c = frame.to_cell(np.asarray(xy, dtype=float))
    return int(c[0]), int(c[1])


def _bilinear(field: FloatArray, frame: GridFrame, xy: tuple[float, float]) -> float:
    fr = (xy[1] - frame.origin_xy[1]) / frame.cell_m - 0.5
    fc = (xy[0] - frame.origin_xy[0]) / frame.cell_m - 0.5
    r0, c0 = math.floor(fr), math.floor(fc)
    wr, wc = fr - r0, fc - c0
    total, weight = 0.0, 0.0
    for dr, dc, w in ((0, 0, (1 - wr) * (1 - wc)), (0, 1, (1 - wr) * wc),
                      (1, 0, wr * (1 - wc)), (1, 1, wr * wc)):  # fmt: skip
        r, c = r0 + dr, c0 + dc
        if 0 <= r < field.shape[0] and 0 <= c < field.shape[1] and math.isfinite(field[r, c]):
            total += w * field[r, c]
            weight += w
    if weight <= 1e-9:
        cell = _cell_of(frame, xy)
        if frame.inside(np.asarray(cell)):
            return float(field[cell])
        return math.inf
    return total / weight


def nearest_cell(
    mask: BoolArray, frame: GridFrame, xy: tuple[float, float], max_radius_m: float | None = None
) -> tuple[int, int] | None:
    """The cell of `mask` nearest to the point (or None if none within max_radius_m)."""
    cell = _cell_of(frame, xy)
    if frame.inside(np.asarray(cell)) and mask[cell]:
        return cell
    if max_radius_m is not None:
        r = math.ceil(max_radius_m / frame.cell_m) + 1
        r0, c0 = max(cell[0] - r, 0), max(cell[1] - r, 0)
        r1, c1 = min(cell[0] + r + 1, mask.shape[0]), min(cell[1] + r + 1, mask.shape[1])
        if r1 <= r0 or c1 <= c0:
            return None
        rows, cols = np.nonzero(mask[r0:r1, c0:c1])
        rows, cols = rows + r0, cols + c0
    else:
        rows, cols = np.nonzero(mask)
    if rows.size == 0:
        return None
    centres = frame.to_xy(np.stack([rows, cols], axis=-1))
    d2 = (centres[:, 0] - xy[0]) ** 2 + (centres[:, 1] - xy[1]) ** 2
    i = int(np.argmin(d2))
    if max_radius_m is not None and d2[i] > max_radius_m**2:
        return None
    return int(rows[i]), int(cols[i])


def arrival_field(
    frame: GridFrame,
    passable: BoolArray,
    goal_xy: tuple[float, float],
    speed: FloatArray | None = None,
    order: int = 2,
) -> ArrivalField:
    """Fast Marching from the goal point over the passable cells (speed 1 unless given)."""
    if passable.shape != frame.shape:
        raise ValueError(f"passable mask {passable.shape} does not match the grid {frame.shape}")
    goal_cell = _cell_of(frame, goal_xy)
    if not (frame.inside(np.asarray(goal_cell)) and passable[goal_cell]):
        raise ValueError(f"goal {goal_xy} is not on a passable cell")
    # The zero contour is a circle of one cell around the exact goal point, given as a signed
    # distance so skfmm places it with sub-cell accuracy; times are then offset by its radius.
    r0, c0 = goal_cell
    radius = frame.cell_m
    w = 3
    phi = np.full(frame.shape, 10.0 * radius, dtype=np.float64)
    rs, re = max(r0 - w, 0), min(r0 + w + 1, frame.shape[0])
    cs, ce = max(c0 - w, 0), min(c0 + w + 1, frame.shape[1])
    ys = frame.origin_xy[1] + (np.arange(rs, re) + 0.5) * frame.cell_m
    xs = frame.origin_xy[0] + (np.arange(cs, ce) + 0.5) * frame.cell_m
    phi[rs:re, cs:ce] = np.hypot(xs[None, :] - goal_xy[0], ys[:, None] - goal_xy[1]) - radius
    phi[r0, c0] = min(phi[r0, c0], -1e-6)
    spd = np.ones(frame.shape) if speed is None else speed
    masked_phi = np.ma.MaskedArray(phi, mask=~passable)
    try:
        t = skfmm.travel_time(masked_phi, spd, dx=frame.cell_m, order=order)
    except ValueError:  # the goal's region is sealed off entirely
        t = np.ma.masked_all(frame.shape)
    time_m = np.ma.filled(t.astype(np.float64), np.inf)
    inner = (phi < 0) & passable
    # Inside the circle the time is the straight distance (at the goal cell's speed).
    time_m[inner] = (phi[inner] + radius) / spd[inner]
    time_m[~inner] += radius / float(spd[r0, c0])
    return ArrivalField(frame, time_m, (float(goal_xy[0]), float(goal_xy[1])))


def descend(
    field: ArrivalField, start_xy: tuple[float, float], step_cells: float = 1.0
) -> FloatArray:
    """Gradient descent on the arrival time from the start to the goal: points (N, 2) in metres.

    Falls back to cell-wise steepest descent (8 neighbours) where the gradient stalls, so it always
    terminates on a finite field.
    """
    frame, t = field.frame, field.time_m
    cell = frame.cell_m
    start_cell = _cell_of(frame, start_xy)
    if not frame.inside(np.asarray(start_cell)) or not math.isfinite(t[start_cell]):
        raise ValueError(f"start {start_xy} cannot reach the goal")
    # Work on the window of finite cells only: a corridor march leaves most of the grid inf.
    finite = np.isfinite(t)
    rows_any = np.flatnonzero(finite.any(axis=1))
    cols_any = np.flatnonzero(finite.any(axis=0))
    r_lo, r_hi = max(int(rows_any[0]) - 1, 0), min(int(rows_any[-1]) + 2, t.shape[0])
    c_lo, c_hi = max(int(cols_any[0]) - 1, 0), min(int(cols_any[-1]) + 2, t.shape[1])
    if r_hi - r_lo < 2 or c_hi - c_lo < 2:
        return np.array([start_xy, field.goal_xy], dtype=float)
    t = t[r_lo:r_hi, c_lo:c_hi]
    finite = finite[r_lo:r_hi, c_lo:c_hi]
    frame = GridFrame(
        (frame.origin_xy[0] + c_lo * cell, frame.origin_xy[1] + r_lo * cell), cell, t.shape
    )
    start_cell = _cell_of(frame, start_xy)
    # Python floats per index (memoryview) are far cheaper per step than numpy scalars; the
    # gradient is computed only at the cells the descent visits.
    tm = np.ascontiguousarray(t, dtype=np.float64).ravel().data
    inf = math.inf
    rows, cols = frame.shape
    cache: dict[int, tuple[float, float]] = {}

    def grad(i: int) -> tuple[float, float]:
        """(d/dx, d/dy) per cell from finite neighbours only (one-sided next to walls), so
        blocked cells do not push the descent off the walls it must follow round corners."""
        g = cache.get(i)
        if g is not None:
            return g
        t0 = tm[i]
        if t0 == inf:
            g = (0.0, 0.0)
        else:
            c = i % cols
            lo = tm[i - 1] if c > 0 else inf
            hi = tm[i + 1] if c < cols - 1 else inf
            if lo < inf and hi < inf:
                gxv = 0.5 * (hi - lo)
            else:
                gxv = hi - t0 if hi < inf else (t0 - lo if lo < inf else 0.0)
            lo = tm[i - cols] if i >= cols else inf
            hi = tm[i + cols] if i + cols < rows * cols else inf
            if lo < inf and hi < inf:
                gyv = 0.5 * (hi - lo)
            else:
                gyv = hi - t0 if hi < inf else (t0 - lo if lo < inf else 0.0)
            g = (gxv, gyv)
        cache[i] = g
        return g

    gxg, gyg = field.goal_xy
    ox, oy = frame.origin_xy
    inv = 1.0 / cell
    px, py = float(start_xy[0]), float(start_xy[1])
    out_x, out_y = [px], [py]
    h = step_cells * cell
    reach2 = (1.5 * cell) ** 2
    slack = 0.5 * cell
    max_steps = int(4 * t[start_cell] / h) + 200
    for _ in range(max_steps):
        if (px - gxg) ** 2 + (py - gyg) ** 2 <= reach2:
            break
        fr = (py - oy) * inv - 0.5
        fc = (px - ox) * inv - 0.5
        r0 = math.floor(fr)
        r0 = 0 if r0 < 0 else (rows - 2 if r0 > rows - 2 else r0)
        c0 = math.floor(fc)
        c0 = 0 if c0 < 0 else (cols - 2 if c0 > cols - 2 else c0)
        wr = fr - r0
        wr = 0.0 if wr < 0.0 else (1.0 if wr > 1.0 else wr)
        wc = fc - c0
        wc = 0.0 if wc < 0.0 else (1.0 if wc > 1.0 else wc)
        i00 = r0 * cols + c0
        i10 = i00 + cols
        g00, g01, g10, g11 = grad(i00), grad(i00 + 1), grad(i10), grad(i10 + 1)
        w00, w01, w10, w11 = (1 - wr) * (1 - wc), (1 - wr) * wc, wr * (1 - wc), wr * wc
        dx = w00 * g00[0] + w01 * g01[0] + w10 * g10[0] + w11 * g11[0]
        dy = w00 * g00[1] + w01 * g01[1] + w10 * g10[1] + w11 * g11[1]
        norm = math.hypot(dx, dy)
        cr, cc = math.floor((py - oy) * inv), math.floor((px - ox) * inv)
        ok = norm > 1e-12
        if ok:
            nx, ny = px - h * dx / norm, py - h * dy / norm
            nr, nc = math.floor((ny - oy) * inv), math.floor((nx - ox) * inv)
            if 0 <= nr < rows and 0 <= nc < cols:
                tn = tm[nr * cols + nc]
                ok = tn < inf and tn <= tm[cr * cols + cc] + slack
            else:
                ok = False
        if not ok:
            step = _steepest_neighbour(t, frame, (cr, cc))
            if step is None:
                break
            nx, ny = float(step[0]), float(step[1])
        px, py = nx, ny
        out_x.append(px)
        out_y.append(py)
    out_x.append(gxg)
    out_y.append(gyg)
    return np.stack([np.asarray(out_x), np.asarray(out_y)], axis=-1)


def _steepest_neighbour(
    tf: FloatArray, frame: GridFrame, cell: tuple[int, int]
) -> FloatArray | None:
    r, c = cell
    best, best_t = None, tf[r, c]
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            rr, cc = r + dr, c + dc
            if (
                (dr or dc)
                and 0 <= rr < tf.shape[0]
                and 0 <= cc < tf.shape[1]
                and tf[rr, cc] < best_t
            ):
                best, best_t = (rr, cc), tf[rr, cc]
    if best is None:
        return None
    return frame.to_xy(np.array(best))


def reachable_component(
    passable: BoolArray, cell: tuple[int, int], eight: bool = True
) -> BoolArray:
    """The 8-connected (eight=False: 4-connected) passable region containing `cell` (empty if
    the cell is blocked)."""
    if not passable[cell]:
        return np.zeros_like(passable)
    labels, _ = ndimage.label(passable, structure=_EIGHT if eight else None)
    return labels == labels[cell]


class FmmPlanner:
    """Plans on an inflated occupancy grid: blocked cells masked, unknown cells costlier."""

    def __init__(
        self,
        unknown_cell_cost: float = 3.0,
        start_snap_m: float = 1.0,
        corridor_m: float | None = 1.0,
        coarse_factor: int = 2,
        clearance_m: float = 0.0,
        clearance_min_speed: float = 0.3,
        order: int = 1,
    ) -> None:
        """corridor_m: march the fine grid only within this distance of a path found first on a
        grid coarser by coarse_factor (None: always march the whole fine grid).
        clearance_m: cells nearer than this to a blocked cell are slower (down to
        clearance_min_speed next to it), so paths keep off walls when there is room.
        order: finite-difference order of the march (1 is faster; the path follows the field's
        gradient, which first order already gets right; geodesic_distance uses 2)."""
        if unknown_cell_cost < 1.0:
            raise ValueError("unknown_cell_cost must be >= 1 (unknown space is never cheaper)")
        self.unknown_cell_cost = unknown_cell_cost
        self.start_snap_m = start_snap_m
        self.corridor_m = corridor_m
        self.coarse_factor = coarse_factor
        self.clearance_m = clearance_m
        self.clearance_min_speed = clearance_min_speed
        self.order = order

    def _corridor(
        self,
        frame: GridFrame,
        passable: BoolArray,
        speed: FloatArray | None,
        start_xy: tuple[float, float],
        goal_xy: tuple[float, float],
    ) -> BoolArray | None:
        """Fine cells near a coarse-grid path, or None if the coarse grid finds none.

        A coarse cell is passable only if all its fine cells are (an optimistic rule would let
        one-cell walls vanish); narrow passages closed at the coarse level fall back to the full
        fine march.
        """
        assert self.corridor_m is not None
        k = self.coarse_factor
        rows, cols = frame.shape
        pr, pc = -rows % k, -cols % k
        padded = np.pad(passable, ((0, pr), (0, pc)))
        cr, cc = padded.shape[0] // k, padded.shape[1] // k
        coarse_pass: BoolArray = np.asarray(padded.reshape(cr, k, cc, k).all(axis=(1, 3)))
        coarse_speed = None
        if speed is not None:
            # Harmonic mean over the block's passable cells: crossing time is what adds up.
            slow = np.pad(np.where(passable, 1.0 / speed, 0.0), ((0, pr), (0, pc)))
            count = padded.reshape(cr, k, cc, k).sum(axis=(1, 3))
            total = slow.reshape(cr, k, cc, k).sum(axis=(1, 3))
            coarse_speed = np.where(count > 0, count / np.maximum(total, 1e-9), 1.0)
        coarse = GridFrame(frame.origin_xy, frame.cell_m * k, (cr, cc))
        try:
            field = arrival_field(coarse, coarse_pass, goal_xy, coarse_speed, order=1)
            path = descend(field, start_xy, step_cells=2.0)
        except ValueError:
            return None
        # Densify so consecutive points are at most one fine cell apart.
        seg = np.diff(path, axis=0)
        n = np.maximum(np.ceil(np.hypot(seg[:, 0], seg[:, 1]) / frame.cell_m), 1).astype(int)
        idx = np.repeat(np.arange(len(seg)), n)
        frac = np.arange(idx.size) - np.repeat(np.cumsum(n) - n, n)
        dense = path[idx] + (frac / n[idx])[:, None] * seg[idx]
        cells = frame.to_cell(np.vstack([dense, path[-1:]]))
        cells = cells[frame.inside(cells)]
        far = np.full(frame.shape, 255, dtype=np.uint8)
        far[cells[:, 0], cells[:, 1]] = 0
        dist_cells = cv2.distanceTransform(far, cv2.DIST_L2, 5)
        near: BoolArray = dist_cells <= self.corridor_m / frame.cell_m
        return near & passable

    def plan(
        self,
        frame: GridFrame,
        blocked: BoolArray,
        unknown: BoolArray | None,
        start_xy: tuple[float, float],
        goal_xy: tuple[float, float],
    ) -> Plan | None:
        """A path from start to the goal, or to the reachable cell nearest the goal.

        Returns None when the start has no passable cell within start_snap_m.
        """
        passable = ~blocked
        start_cell = nearest_cell(passable, frame, start_xy, self.start_snap_m)
        if start_cell is None:
            log.info("no passable cell within %.2f m of the start %s", self.start_snap_m, start_xy)
            return None
        # 4-connected: the fast march does not cross a diagonal-only gap between two cells, so
        # a goal beyond one would leave the start with no finite arrival time.
        component = reachable_component(passable, start_cell, eight=False)
        goal_cell = _cell_of(frame, goal_xy)
        snapped = not (frame.inside(np.asarray(goal_cell)) and component[goal_cell])
        goal = goal_xy
        if snapped:
            gc = nearest_cell(component, frame, goal_xy)
            if gc is None:
                return None
            gxy = frame.to_xy(np.array(gc))
            goal = (float(gxy[0]), float(gxy[1]))
        speed = None
        if unknown is not None:
            speed = np.where(unknown, 1.0 / self.unknown_cell_cost, 1.0)
        if self.clearance_m > 0:
            free_u8 = np.where(blocked, 0, 255).astype(np.uint8)
            dist_m = cv2.distanceTransform(free_u8, cv2.DIST_L2, 5) * frame.cell_m
            lo = self.clearance_min_speed
            factor = lo + (1.0 - lo) * np.clip(dist_m / self.clearance_m, 0.0, 1.0)
            speed = factor if speed is None else speed * factor
        start_point = frame.to_xy(np.array(start_cell))
        start_on = start_xy if start_cell == _cell_of(frame, start_xy) else tuple(start_point)
        start_on = (float(start_on[0]), float(start_on[1]))
        field = None
        if self.corridor_m is not None:
            corridor = self._corridor(frame, component, speed, start_on, goal)
            if corridor is not None and corridor[_cell_of(frame, goal)]:
                field = arrival_field(frame, corridor, goal, speed, order=self.order)
                if not math.isfinite(field.time_m[start_cell]):
                    field = None
        if field is None:
            field = arrival_field(frame, component, goal, speed, order=self.order)
        try:
            path = descend(field, start_on)
        except ValueError:  # defensive: no finite arrival time at the start after all
            log.info("no path from %s to %s on this map", start_xy, goal)
            return None
        if start_on != start_xy:
            path = np.vstack([np.asarray(start_xy, dtype=float)[None, :], path])
        return Plan(path, (float(goal[0]), float(goal[1])), snapped, field.at(start_on))
