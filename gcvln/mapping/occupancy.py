"""Occupancy grid in the odom plane: log-odds cells from depth points, free space carved per ray.

The grid grows when observations fall outside it; cell <-> xy goes through `GridFrame`.
Heights are metres above the floor, which is the odom frame's z = 0 plane.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt

from gcvln.geometry.grid import GridFrame

log = logging.getLogger(__name__)

BoolArray = npt.NDArray[np.bool_]


@dataclass(frozen=True)
class OccupancyConfig:
    """How depth points become cells. Heights in metres above the floor; log-odds are unitless."""

    cell_m: float = 0.05
    obstacle_min_height_m: float = 0.1
    obstacle_max_height_m: float = 1.0  # the robot's full height, mast included
    max_range_m: float = 5.0
    logodds_hit: float = 0.9
    logodds_miss: float = 0.4
    logodds_min: float = -2.0
    logodds_max: float = 3.5
    min_points_per_cell: int = 1
    azimuth_bins: int = 1440
    grow_pad_m: float = 3.0
    max_extent_m: float = 400.0  # a bad pose must not make the grid eat the memory


class OccupancyGrid:
    """Occupied / free / unknown cells, an explored mask and the robot-inflated obstacles."""

    def __init__(self, params: OccupancyConfig | None = None) -> None:
        self.params = params or OccupancyConfig()
        self.frame = GridFrame((0.0, 0.0), self.params.cell_m, (0, 0))
        self._logodds = np.zeros((0, 0), dtype=np.float32)
        self._observed = np.zeros((0, 0), dtype=bool)
        self.version = 0  # bumped whenever any cell changes, so planners know to replan
        self._inflated_cache: tuple[int, float, BoolArray] | None = None

    @classmethod
    def from_masks(
        cls,
        frame: GridFrame,
        occupied: BoolArray,
        explored: BoolArray | None = None,
        params: OccupancyConfig | None = None,
    ) -> OccupancyGrid:
        """A grid with known cells: `occupied` ones, the rest of `explored` (default all) free."""
        if occupied.shape != frame.shape:
            raise ValueError(
                f"occupied mask {occupied.shape} does not match the grid {frame.shape}"
            )
        grid = cls(params or OccupancyConfig(cell_m=frame.cell_m))
        p = grid.params
        grid.frame = frame
        seen = np.ones(frame.shape, dtype=bool) if explored is None else explored.copy()
        grid._observed = seen | occupied
        grid._logodds = np.where(
            occupied, p.logodds_max, np.where(seen, p.logodds_min, 0.0)
        ).astype(np.float32)
        grid.version += 1
        return grid

    def set_occupied(self, mask: BoolArray) -> None:
        """Force cells occupied (e.g. an obstacle the bumper found)."""
        self._logodds[mask] = self.params.logodds_max
        self._observed |= mask
        self.version += 1

    # --- layers ---------------------------------------------------------------------------
    @property
    def occupied(self) -> BoolArray:
        return self._logodds > 0.0

    @property
    def free(self) -> BoolArray:
        return self._observed & (self._logodds <= 0.0)

    @property
    def unknown(self) -> BoolArray:
        return ~self._observed

    @property
    def explored(self) -> BoolArray:
        return self._observed.copy()

    @property
    def logodds(self) -> npt.NDArray[np.float32]:
        return self._logodds.copy()

    def inflated(self, radius_m: float) -> BoolArray:
        """Occupied cells grown by a disc of radius_m: cells the robot's centre must not enter."""
        cache = self._inflated_cache
        if cache is not None and cache[0] == self.version and cache[1] == radius_m:
            return cache[2]
        occ = self.occupied.astype(np.uint8)
        r = max(0, math.ceil(radius_m / self.frame.cell_m - 0.5))
        if r > 0 and occ.size:
            yy, xx = np.mgrid[-r : r + 1, -r : r + 1]
            kernel = ((xx * xx + yy * yy) * self.frame.cell_m**2 <= radius_m**2).astype(np.uint8)
            out = cv2.dilate(occ, kernel) > 0
        else:
            out = occ > 0
        self._inflated_cache = (self.version, radius_m, out)
        return out

    # --- growth ---------------------------------------------------------------------------
    def _check_extent(self, shape: tuple[int, int]) -> None:
        cell = self.params.cell_m
        if max(shape) * cell > self.params.max_extent_m:
            raise ValueError(
                f"the map would grow to {shape[1] * cell:.0f} x {shape[0] * cell:.0f} m "
                f"(max_extent_m {self.params.max_extent_m:.0f}): is the camera pose right?"
            )

    def ensure_covers(self, min_xy: tuple[float, float], max_xy: tuple[float, float]) -> None:
        """Grow the arrays (by whole cells, keeping old cells' positions) to cover the box.

        ValueError if the box is not finite or the grid would exceed max_extent_m on a side.
        """
        cell = self.params.cell_m
        if not all(math.isfinite(v) for v in (*min_xy, *max_xy)):
            raise ValueError(f"cannot grow the map to a non-finite box {min_xy} - {max_xy}")
        rows, cols = self.frame.shape
        if rows and cols:
            x0, x1, y0, y1 = self.frame.extent_xy
            if min_xy[0] >= x0 and min_xy[1] >= y0 and max_xy[0] < x1 and max_xy[1] < y1:
                return
            pad = self.params.grow_pad_m
            add_left = max(0, math.ceil((x0 - min_xy[0] + pad) / cell)) if min_xy[0] < x0 else 0
            add_down = max(0, math.ceil((y0 - min_xy[1] + pad) / cell)) if min_xy[1] < y0 else 0
            add_right = max(0, math.ceil((max_xy[0] - x1 + pad) / cell)) if max_xy[0] >= x1 else 0
            add_up = max(0, math.ceil((max_xy[1] - y1 + pad) / cell)) if max_xy[1] >= y1 else 0
            new_shape = (rows + add_down + add_up, cols + add_left + add_right)
            origin = (x0 - add_left * cell, y0 - add_down * cell)
            self._check_extent(new_shape)
            logodds = np.zeros(new_shape, dtype=np.float32)
            observed = np.zeros(new_shape, dtype=bool)
            logodds[add_down : add_down + rows, add_left : add_left + cols] = self._logodds
            observed[add_down : add_down + rows, add_left : add_left + cols] = self._observed
        else:
            pad = self.params.grow_pad_m
            # Anchor the origin on a multiple of the cell size so maps of one run line up.
            ox = math.floor((min_xy[0] - pad) / cell) * cell
            oy = math.floor((min_xy[1] - pad) / cell) * cell
            new_shape = (
                math.ceil((max_xy[1] + pad - oy) / cell) + 1,
                math.ceil((max_xy[0] + pad - ox) / cell) + 1,
            )
            origin = (ox, oy)
            self._check_extent(new_shape)
            logodds = np.zeros(new_shape, dtype=np.float32)
            observed = np.zeros(new_shape, dtype=bool)
        log.debug("occupancy grid grows to %s cells, origin %s", new_shape, origin)
        self.frame = GridFrame(origin, cell, new_shape)
        self._logodds, self._observed = logodds, observed
        self.version += 1

    # --- updates --------------------------------------------------------------------------
    def integrate(self, points_xyz: npt.NDArray[np.float32], origin_xyz: npt.ArrayLike) -> None:
        """Fold one frame's odom-frame points, seen from `origin_xyz` (the camera), into the grid.

        Points between the obstacle heights mark their cells occupied; floor points mark their
        cells free; along each azimuth the cells from the nearest floor point seen to the first
        obstacle (or the farthest point) are carved free. Cells nearer than the nearest floor point
        stay as they were: the camera cannot see whether something low stands there.
        """
        p = self.params
        origin = np.asarray(origin_xyz, dtype=np.float32)
        if points_xyz.shape[0] == 0:
            return
        # per column: a (N, 2) slice minus a 2-vector is ten times slower in numpy
        dx_pts, dy_pts = points_xyz[:, 0] - origin[0], points_xyz[:, 1] - origin[1]
        rng = np.hypot(dx_pts, dy_pts)
        keep = rng <= p.max_range_m
        h = points_xyz[:, 2]
        obstacle = keep & (h >= p.obstacle_min_height_m) & (h <= p.obstacle_max_height_m)
        floor = keep & (h < p.obstacle_min_height_m)
        reach = min(float(rng.max()), p.max_range_m)
        try:
            self.ensure_covers(
                (float(origin[0]) - reach - p.cell_m, float(origin[1]) - reach - p.cell_m),
                (float(origin[0]) + reach + p.cell_m, float(origin[1]) + reach + p.cell_m),
            )
        except ValueError as exc:
            log.warning("frame not mapped: %s", exc)
            return
        frame = self.frame
        shape = frame.shape
        occ_cells = frame.to_cell(points_xyz[obstacle, :2])
        fl_cells = frame.to_cell(points_xyz[floor, :2])
        c0 = frame.to_cell(origin[:2] - reach)
        c1 = frame.to_cell(origin[:2] + reach)
        r0, r1 = max(int(c0[0]), 0), min(int(c1[0]) + 1, shape[0])
        k0, k1 = max(int(c0[1]), 0), min(int(c1[1]) + 1, shape[1])
        # Every change of this frame lies in one window of the grid: the carving box and the
        # cells of its points; masks and updates work on that window, not the whole grid.
        w_r0, w_r1, w_k0, w_k1 = _window((r0, r1, k0, k1), occ_cells, fl_cells)
        win_shape = (w_r1 - w_r0, w_k1 - w_k0)

        # Occupied cells of this frame.
        occ_lin = (occ_cells[:, 0] - w_r0) * win_shape[1] + (occ_cells[:, 1] - w_k0)
        counts = np.bincount(occ_lin, minlength=win_shape[0] * win_shape[1])
        occ_mask = (counts >= p.min_points_per_cell).reshape(win_shape)

        # Free cells of this frame: floor hits and the carved wedge per azimuth bin.
        nb = p.azimuth_bins
        az = np.arctan2(dy_pts, dx_pts)
        bins = ((az + math.pi) * (nb / (2 * math.pi))).astype(np.int64) % nb
        near, far, first_hit = _per_bin_extremes(bins, nb, rng, floor, keep, obstacle)
        far = np.minimum(np.minimum(far, first_hit - 0.5 * p.cell_m), p.max_range_m)

        free_mask = np.zeros(win_shape, dtype=bool)
        free_mask[fl_cells[:, 0] - w_r0, fl_cells[:, 1] - w_k0] = True
        if r1 > r0 and k1 > k0:
            xs = frame.origin_xy[0] + (np.arange(k0, k1, dtype=np.float32) + 0.5) * p.cell_m
            ys = frame.origin_xy[1] + (np.arange(r0, r1, dtype=np.float32) + 0.5) * p.cell_m
            dx = xs[None, :] - origin[0]
            dy = ys[:, None] - origin[1]
            cr = np.hypot(dx, dy)
            cb = ((np.arctan2(dy, dx) + math.pi) * (nb / (2 * math.pi))).astype(np.int64) % nb
            wedge = (cr >= near[cb]) & (cr <= far[cb])
            free_mask[r0 - w_r0 : r1 - w_r0, k0 - w_k0 : k1 - w_k0] |= wedge
        free_mask &= ~occ_mask

        lo = self._logodds[w_r0:w_r1, w_k0:w_k1]
        lo[occ_mask] = np.minimum(lo[occ_mask] + p.logodds_hit, p.logodds_max)
        lo[free_mask] = np.maximum(lo[free_mask] - p.logodds_miss, p.logodds_min)
        self._observed[w_r0:w_r1, w_k0:w_k1] |= occ_mask | free_mask
        self.version += 1

    def mark_free_disc(self, center_xy: tuple[float, float], radius_m: float) -> None:
        """Mark a disc free and explored: where the robot stands there is no obstacle."""
        try:
            self.ensure_covers(
                (center_xy[0] - radius_m, center_xy[1] - radius_m),
                (center_xy[0] + radius_m, center_xy[1] + radius_m),
            )
        except ValueError as exc:
            log.warning("footprint not marked free: %s", exc)
            return
        f = self.frame
        lo = f.to_cell(np.array([center_xy[0] - radius_m, center_xy[1] - radius_m]))
        hi = f.to_cell(np.array([center_xy[0] + radius_m, center_xy[1] + radius_m]))
        r0, c0 = max(int(lo[0]), 0), max(int(lo[1]), 0)
        r1, c1 = min(int(hi[0]) + 1, f.shape[0]), min(int(hi[1]) + 1, f.shape[1])
        xs = f.origin_xy[0] + (np.arange(c0, c1) + 0.5) * f.cell_m
        ys = f.origin_xy[1] + (np.arange(r0, r1) + 0.5) * f.cell_m
        disc = (xs[None, :] - center_xy[0]) ** 2 + (ys[:, None] - center_xy[1]) ** 2 <= radius_m**2
        window = self._logodds[r0:r1, c0:c1]
        if (
            np.all(window[disc] <= self.params.logodds_min)
            and self._observed[r0:r1, c0:c1][disc].all()
        ):
            return  # nothing changes: keep the version, so planners do not replan for nothing
        window[disc] = np.minimum(window[disc], self.params.logodds_min)
        self._observed[r0:r1, c0:c1] |= disc
        self.version += 1


def _window(
    box: tuple[int, int, int, int], *cells: npt.NDArray[np.int64]
) -> tuple[int, int, int, int]:
    """(row0, row1, col0, col1), end-exclusive: the smallest window holding `box` (empty when
    row1 <= row0 or col1 <= col0) and every (row, col) in `cells`."""
    r0, r1, k0, k1 = box
    if r1 <= r0 or k1 <= k0:
        r0, r1, k0, k1 = 2**62, -(2**62), 2**62, -(2**62)
    for c in cells:
        if c.shape[0]:
            r0, r1 = min(r0, int(c[:, 0].min())), max(r1, int(c[:, 0].max()) + 1)
            k0, k1 = min(k0, int(c[:, 1].min())), max(k1, int(c[:, 1].max()) + 1)
    if r1 <= r0 or k1 <= k0:
        return 0, 0, 0, 0
    return r0, r1, k0, k1


def _per_bin_extremes(
    bins: npt.NDArray[np.int64],
    n_bins: int,
    rng: npt.NDArray[np.float32],
    floor: BoolArray,
    keep: BoolArray,
    obstacle: BoolArray,
) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float32], npt.NDArray[np.float32]]:
    """Per azimuth bin: the nearest floor range (inf if none), the farthest kept range (-1 if
    none) and the nearest obstacle range (inf if none), in metres.

    One sort of the points by bin and three segment reductions: the same values as
    np.minimum.at / np.maximum.at per subset, about four times faster (ufunc.at is slow).
    """
    inf, none = np.float32(np.inf), np.float32(-1.0)
    near = np.full(n_bins, inf, dtype=np.float32)
    far = np.full(n_bins, none, dtype=np.float32)
    first_hit = np.full(n_bins, inf, dtype=np.float32)
    if bins.shape[0] == 0:
        return near, far, first_hit
    # a stable sort of 16-bit keys is a radix sort
    key = bins.astype(np.int16) if n_bins <= np.iinfo(np.int16).max else bins
    order = np.argsort(key, kind="stable")
    sorted_bins = bins[order]
    starts = np.flatnonzero(np.r_[True, sorted_bins[1:] != sorted_bins[:-1]])
    present = sorted_bins[starts]
    r = rng[order]
    near[present] = np.minimum.reduceat(np.where(floor[order], r, inf), starts)
    far[present] = np.maximum.reduceat(np.where(keep[order], r, none), starts)
    first_hit[present] = np.minimum.reduceat(np.where(obstacle[order], r, inf), starts)
    return near, far, first_hit
