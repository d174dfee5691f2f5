"""Rooms as regions of the map: known free space cut at its doorways.

A doorway is a gap in a wall: two wall ends at most `door_max_width_m` apart along the
building's axes, the wall no thicker than `wall_max_thickness_m`. The axes are the walls'
dominant direction (modulo 90 degrees, `wall_angle_rad`), not the map's: the map is in the
robot's odometry frame, which is turned by whatever heading the robot started with. Closing the
gap (morphologically, along the wall) fills a thin bridge of cells; those bridges are the
doorways, and the connected free space between them are the rooms. A corridor is as narrow as a
door but long, so closing it fills a deep band, which is not a doorway. An opening wider than a
door (an open plan) joins two areas into one. Unknown cells belong to no region, so on the
agent's map a room grows as it is seen. Map frame, metres; the grid's rows are y, its columns x.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt
from scipy import ndimage

from gcvln.geometry.grid import GridFrame
from gcvln.types import FloatArray

IntArray = npt.NDArray[np.int32]
BoolArray = npt.NDArray[np.bool_]
XY = tuple[float, float]

_EIGHT = np.ones((3, 3), dtype=bool)


@dataclass(frozen=True, eq=False)
class Region:
    """One room-like region: its label, area (m^2), the interior point farthest from its
    obstacles (where a room is "at"), and its bounding box (x0, x1, y0, y1)."""

    label: int
    area_m2: float
    interior_xy: XY
    box: tuple[float, float, float, float]
    width_m: float  # twice the largest clearance inside it: a corridor is narrow
    component: int = 0  # the connected free space (doorways open) it is part of


@dataclass(frozen=True, eq=False)
class Segmentation:
    """Region labels over a grid (0: no region: obstacle, unknown or a sliver)."""

    frame: GridFrame
    labels: IntArray
    regions: tuple[Region, ...]
    # Signed distance fields already computed, by region label.
    _sdf_cache: dict[int, FloatArray] = field(default_factory=dict, repr=False)

    def component_at(self, xy: XY) -> int:
        """The connected free space xy stands in (the region's there, 0 if none)."""
        region = self.region(self.label_at(xy))
        return 0 if region is None else region.component

    def label_at(self, xy: XY, snap_m: float = 0.5) -> int:
        """The region at xy (the nearest within snap_m when xy is on no region), 0 if none."""
        cell = self.frame.to_cell(np.asarray([xy], dtype=float))[0]
        if not self.frame.inside(cell[None, :])[0]:
            return 0
        r, c = int(cell[0]), int(cell[1])
        if self.labels[r, c]:
            return int(self.labels[r, c])
        k = max(1, int(np.ceil(snap_m / self.frame.cell_m)))
        r0, r1 = max(r - k, 0), min(r + k + 1, self.labels.shape[0])
        c0, c1 = max(c - k, 0), min(c + k + 1, self.labels.shape[1])
        window = self.labels[r0:r1, c0:c1]
        rows, cols = np.nonzero(window)
        if rows.size == 0:
            return 0
        d2 = (rows + r0 - r) ** 2 + (cols + c0 - c) ** 2
        i = int(np.argmin(d2))
        if d2[i] > k * k:
            return 0
        return int(window[rows[i], cols[i]])

    def region(self, label: int) -> Region | None:
        for reg in self.regions:
            if reg.label == label:
                return reg
        return None

    def signed_distance(self, label: int) -> FloatArray:
        """Metres inside region `label` (positive) or outside it (negative), per cell
        (computed once per region)."""
        if label not in self._sdf_cache:
            inside = self.labels == label
            cell = self.frame.cell_m
            out_d = ndimage.distance_transform_edt(~inside) * cell
            in_d = ndimage.distance_transform_edt(inside) * cell
            self._sdf_cache[label] = np.asarray(np.where(inside, in_d, -out_d), dtype=float)
        return self._sdf_cache[label]


def segment_rooms(
    frame: GridFrame,
    free: BoolArray,
    obstacles: BoolArray,
    door_max_width_m: float = 1.3,
    wall_max_thickness_m: float = 0.4,
    min_area_m2: float = 1.0,
    drop_edge: bool = True,
) -> Segmentation:
    """Regions of `free` (known free cells) cut at the doorways of `obstacles` (walls; leave
    out furniture one knows of); see the module docstring. drop_edge: a region that touches
    the map's edge is left out (on a known map, the outside of the building)."""
    cell = frame.cell_m
    empty = Segmentation(frame, np.zeros(free.shape, dtype=np.int32), ())
    if free.size == 0 or not free.any():
        return empty
    doors = doorway_cells_along_walls(obstacles, cell, door_max_width_m, wall_max_thickness_m)
    rooms, n = ndimage.label(free & ~doors)
    if n == 0:
        return empty
    clearance = ndimage.distance_transform_edt(~obstacles) * cell
    components, _ = ndimage.label(free)
    areas = ndimage.sum_labels(np.ones(rooms.shape), rooms, index=np.arange(n + 1)) * cell * cell
    out = np.zeros(rooms.shape, dtype=np.int32)
    regions: list[Region] = []
    objects = ndimage.find_objects(rooms)
    for old, window in enumerate(objects, start=1):
        if window is None or areas[old] < min_area_m2:
            continue
        rows_w, cols_w = window
        if drop_edge and (
            rows_w.start == 0
            or cols_w.start == 0
            or rows_w.stop == rooms.shape[0]
            or (cols_w.stop == rooms.shape[1])
        ):
            continue  # it runs off the map: the outside of a known building, not a room
        label = len(regions) + 1
        mask = rooms[window] == old
        out[window][mask] = label
        masked = np.where(mask, clearance[window], -1.0)
        r, c = np.unravel_index(int(np.argmax(masked)), masked.shape)
        r0, c0 = window[0].start, window[1].start
        interior = frame.to_xy(np.asarray([[r + r0, c + c0]]))[0]
        lo = frame.to_xy(np.asarray([[r0, c0]]))[0]
        hi = frame.to_xy(np.asarray([[window[0].stop - 1, window[1].stop - 1]]))[0]
        regions.append(
            Region(
                label, float(areas[old]), (float(interior[0]), float(interior[1])),
                (float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1])),
                2.0 * float(masked[r, c]),
                int(components[r + r0, c + c0]),
            )
        )  # fmt: skip
    return Segmentation(frame, out, tuple(regions))


def doorway_cells(
    obstacles: BoolArray, cell_m: float, max_width_m: float, max_thickness_m: float
) -> BoolArray:
    """Cells that close a gap of at most max_width_m between two obstacle ends in a line
    along x or y, where the closing is at most max_thickness_m deep across it: the opening
    of a door in a wall. A corridor is as narrow as a door but long, so its closing is deep and
    it stays open."""
    span = int(np.ceil(max_width_m / cell_m)) + 1
    depth = int(np.ceil(max_thickness_m / cell_m))
    out = np.zeros_like(obstacles)
    for line, across in (((1, span), (3, 1)), ((span, 1), (1, 3))):
        closed = ndimage.binary_closing(obstacles, structure=np.ones(line, dtype=bool))
        fill = closed & ~obstacles
        if not fill.any():
            continue
        runs, n = ndimage.label(fill, structure=_across(across))
        lengths = ndimage.sum_labels(np.ones(runs.shape), runs, index=np.arange(n + 1))
        out |= fill & (lengths[runs] <= depth)
    return out


def wall_angle_rad(obstacles: BoolArray, smooth_cells: float = 2.0) -> float:
    """The walls' dominant direction modulo 90 degrees, in [-pi/4, pi/4) (map frame, x
    towards y positive): the mean of four times the edges' normal angles, each weighed by its
    squared gradient, on the obstacle raster smoothed by `smooth_cells` (a staircase of cells
    then has the slope of the wall it rasterises). 0 without edges."""
    if not obstacles.any():
        return 0.0
    smooth = ndimage.gaussian_filter(obstacles.astype(float), smooth_cells)
    grad_y = ndimage.sobel(smooth, axis=0)
    grad_x = ndimage.sobel(smooth, axis=1)
    weight = grad_x * grad_x + grad_y * grad_y
    total = complex(np.sum(weight * np.exp(4j * np.arctan2(grad_y, grad_x))))
    if abs(total) <= 1e-12:
        return 0.0
    angle = float(np.angle(total)) / 4.0
    return angle if angle < np.pi / 4 else angle - np.pi / 2


def doorway_cells_along_walls(
    obstacles: BoolArray,
    cell_m: float,
    max_width_m: float,
    max_thickness_m: float,
    min_angle_rad: float = np.radians(1.0),
) -> BoolArray:
    """`doorway_cells` along the walls' own axes (`wall_angle_rad`): the obstacles are turned
    onto the raster's axes (nearest cell), the doorways found there and turned back, grown by a
    cell so that a turned bridge still seals its gap. Within min_angle_rad of the raster's
    axes, `doorway_cells` as it is."""
    angle = wall_angle_rad(obstacles)
    if abs(angle) < min_angle_rad:
        return doorway_cells(obstacles, cell_m, max_width_m, max_thickness_m)
    # (row, col) = (y, x). `to_map` sends a turned cell to the map cell it samples: the turned
    # raster's column axis lies along the walls' direction (cos, sin) in (x, y).
    cos, sin = float(np.cos(angle)), float(np.sin(angle))
    to_map = np.asarray([[cos, sin], [-sin, cos]])
    rows, cols = obstacles.shape
    shape = (
        int(np.ceil(rows * abs(cos) + cols * abs(sin))) + 2,
        int(np.ceil(cols * abs(cos) + rows * abs(sin))) + 2,
    )
    centre = (np.asarray(obstacles.shape, dtype=float) - 1.0) / 2.0
    turned_centre = (np.asarray(shape, dtype=float) - 1.0) / 2.0
    offset = centre - to_map @ turned_centre
    turned = ndimage.affine_transform(
        obstacles.astype(np.uint8), to_map, offset=offset, output_shape=shape, order=0
    ).astype(bool)
    doors = doorway_cells(turned, cell_m, max_width_m, max_thickness_m)
    if not doors.any():
        return np.zeros_like(obstacles)
    back = ndimage.affine_transform(
        doors.astype(np.uint8), to_map.T, offset=-to_map.T @ offset,
        output_shape=obstacles.shape, order=0,
    ).astype(bool)  # fmt: skip
    grown = ndimage.binary_dilation(back, structure=ndimage.generate_binary_structure(2, 1))
    return np.asarray(grown & ~obstacles, dtype=bool)


def _across(shape: tuple[int, int]) -> BoolArray:
    """A structure that connects cells along one axis only (the run across a closed gap)."""
    s = np.zeros((3, 3), dtype=bool)
    if shape[0] == 3:
        s[:, 1] = True
    else:
        s[1, :] = True
    return s


@dataclass(frozen=True, eq=False)
class RegionBandTerm:
    """A feasibility term (gcvln.graph.terms.Term): v's signed distance into a region (metres,
    negative outside) within [lo_m, hi_m]; 0 there, the shortfall (negative) elsewhere.

    Inside a room by at least 0.6 m: lo_m=0.6, hi_m=inf. Just out of it, past its doorway:
    lo_m=-2.5, hi_m=-0.5."""

    frame: GridFrame
    sdf_m: FloatArray
    lo_m: float
    hi_m: float
    box: tuple[float, float, float, float]
    kind: str = "room_region"

    def evaluate(self, points: npt.ArrayLike) -> FloatArray:
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        d = self.frame.sample(self.sdf_m, p, -1e3)
        return np.asarray(np.minimum(0.0, np.minimum(d - self.lo_m, self.hi_m - d)), dtype=float)

    def gradient(self, point: npt.ArrayLike) -> FloatArray:
        return np.zeros(2)  # a rasterised field: the raster solver does not need one

    def bounds(self) -> tuple[float, float, float, float] | None:
        return self.box

    def slack(self, points: npt.ArrayLike, radius_m: float) -> FloatArray:
        # A distance field is 1-Lipschitz; one cell for the rasterisation.
        n = np.asarray(points).reshape(-1, 2).shape[0]
        return np.full(n, radius_m + 1.5 * self.frame.cell_m)


def outside_other_regions(seg: Segmentation, label: int, depth_m: float) -> RegionBandTerm | None:
    """A RegionBandTerm that keeps v out of every region but `label` by more than depth_m
    (unknown space and `label` itself are free to it): "down the hall" from inside the hall
    stays in the hall, not through a side door into a room. None when there is no other
    region. Its kind is "outside_other_regions" (a bound that may be dropped when nothing
    meets it)."""
    others = (seg.labels > 0) & (seg.labels != label)
    if not others.any():
        return None
    depth = ndimage.distance_transform_edt(others) * seg.frame.cell_m
    x0, y0 = seg.frame.origin_xy
    rows, cols = seg.labels.shape
    box = (x0, x0 + cols * seg.frame.cell_m, y0, y0 + rows * seg.frame.cell_m)
    return RegionBandTerm(
        seg.frame, np.asarray(depth, dtype=float), -np.inf, depth_m, box, "outside_other_regions"
    )


def region_band(seg: Segmentation, label: int, lo_m: float, hi_m: float) -> RegionBandTerm:
    """The RegionBandTerm of region `label` of `seg` (its box grown by how far out it reaches)."""
    reg = seg.region(label)
    assert reg is not None, f"no region {label}"
    grow = max(0.0, -lo_m) + seg.frame.cell_m
    x0, x1, y0, y1 = reg.box
    return RegionBandTerm(
        seg.frame, seg.signed_distance(label), lo_m, hi_m,
        (x0 - grow, x1 + grow, y0 - grow, y1 + grow),
    )  # fmt: skip
