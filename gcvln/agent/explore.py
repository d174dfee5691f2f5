"""Where the agent can go on its own map: the reachable domain of P1 and frontier points.

Odom frame, metres. The reachable domain (method.md section 5) is every free or unknown cell that
is not inside an obstacle inflated by the robot's footprint and is 8-connected to the robot's
cell. Frontiers are reachable free cells next to unknown space; their clusters give the points an
agent explores toward when an object is not seen yet. A fully known map has no frontier:
`direction_frontiers` proposes points along the stage's direction there.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy import ndimage

from gcvln.config import AgentConfig
from gcvln.geometry.grid import GridFrame
from gcvln.graph.constraint_graph import GraphConstraint
from gcvln.graph.library import Constraint, ConstraintType, EdgeRole
from gcvln.mapping.occupancy import OccupancyGrid
from gcvln.planning.fmm import arrival_field, nearest_cell, reachable_component
from gcvln.solver.problem import Reachable, WaypointProblem
from gcvln.solver.raster import RasterSolver
from gcvln.types import FloatArray

BoolArray = npt.NDArray[np.bool_]
_EIGHT = np.ones((3, 3), dtype=bool)


@dataclass(frozen=True, eq=False)
class ReachableDomain:
    """The connected passable region around the robot, as a predicate over (N, 2) points."""

    frame: GridFrame
    mask: BoolArray
    # The cells connected to the robot's through cells outside the footprint inflation (no
    # clearance, no travel bound): where the robot's centre can go at all. None: the mask.
    connected: BoolArray | None = None

    def __call__(self, points: FloatArray) -> npt.NDArray[np.bool_]:
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        if p.shape[0] == 0 or self.mask.size == 0:
            return np.zeros(p.shape[0], dtype=bool)
        return self.frame.sample(self.mask, p, False)


def reachable_domain(
    grid: OccupancyGrid,
    robot_xy: tuple[float, float],
    radius_m: float,
    clearance_m: float = 0.0,
    snap_m: float = 1.0,
    max_travel_m: float | None = None,
) -> ReachableDomain:
    """Free or unknown cells outside the obstacles inflated by radius_m + clearance_m, connected
    to the robot's cell through cells outside the radius_m inflation (so a narrow door still
    connects; the robot's cell is snapped to the nearest passable one within snap_m).
    Connectivity uses the radius less one map cell: thin door posts seen from afar come out
    about a cell too thick and would seal a door the robot fits through. With max_travel_m,
    only the cells the robot reaches within that much travel (Fast Marching from its cell over
    the connected cells) stay: a long detour puts a point out of the domain."""
    passable = ~grid.inflated(max(radius_m - grid.frame.cell_m, 0.0))
    if passable.size == 0:
        return ReachableDomain(grid.frame, passable)
    cell = nearest_cell(passable, grid.frame, robot_xy, snap_m)
    if cell is None:
        return ReachableDomain(grid.frame, np.zeros_like(passable))
    component = reachable_component(passable, cell)
    mask = component & ~grid.inflated(radius_m + clearance_m)
    if max_travel_m is not None and max_travel_m > 0.0:
        mask &= travel_within(grid.frame, component, robot_xy, max_travel_m)
    return ReachableDomain(grid.frame, mask, component)


def travel_within(
    frame: GridFrame,
    component: BoolArray,
    start_xy: tuple[float, float],
    max_travel_m: float,
    coarse: int = 4,
) -> BoolArray:
    """Cells of `component` reached from start_xy within max_travel_m of travel through it
    (see TravelField; the bound is a loose one, a coarse cell's worth of slack)."""
    field = TravelField.from_component(frame, component, start_xy, coarse)
    if field is None:
        return np.zeros_like(component)
    near = field.time_m <= max_travel_m + field.frame.cell_m
    rows, cols = component.shape
    fine = np.repeat(np.repeat(near, coarse, axis=0), coarse, axis=1)[:rows, :cols]
    return np.asarray(fine & component, dtype=bool)


@dataclass(frozen=True, eq=False)
class TravelField:
    """Metres of travel from a start point through a passable region, on a grid `coarse` times
    coarser than the map's (a coarse cell is passable when any of its cells is, so a door
    stays open): Fast Marching about 16 times cheaper than on the map. Called on (N, 2)
    map-frame points it gives their travel (inf where the start does not reach).

    time_m: from the coarse cell nearest the start; start_offset_m: the start's distance to
    that cell's centre, added when the field is called."""

    frame: GridFrame
    time_m: FloatArray
    start_offset_m: float = 0.0

    @classmethod
    def from_component(
        cls, frame: GridFrame, passable: BoolArray, start_xy: tuple[float, float], coarse: int = 4
    ) -> TravelField | None:
        """From the map-frame passable mask; None when no passable cell is near start_xy."""
        rows, cols = passable.shape
        pr, pc = (-rows) % coarse, (-cols) % coarse
        padded = np.pad(passable, ((0, pr), (0, pc)))
        shape = (padded.shape[0] // coarse, coarse, padded.shape[1] // coarse, coarse)
        blocks = padded.reshape(shape)
        coarse_passable: BoolArray = np.asarray(blocks.any(axis=(1, 3)), dtype=bool)
        cframe = GridFrame(frame.origin_xy, frame.cell_m * coarse, coarse_passable.shape)
        cell = nearest_cell(coarse_passable, cframe, start_xy, 2.0 * cframe.cell_m)
        if cell is None:
            return None
        centre = cframe.to_xy(np.asarray(cell))
        field = arrival_field(cframe, coarse_passable, (float(centre[0]), float(centre[1])))
        offset = math.dist(start_xy, (float(centre[0]), float(centre[1])))
        return cls(cframe, np.asarray(field.time_m, dtype=float), offset)

    def __call__(self, points: npt.ArrayLike) -> FloatArray:
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        travel = self.frame.sample(self.time_m, p, np.inf) + self.start_offset_m
        return np.asarray(travel, dtype=float)


@dataclass(frozen=True)
class Frontier:
    """A point to explore toward: a reachable free cell on the border of unknown space."""

    xy: tuple[float, float]
    size_cells: int
    score: float


def frontier_points(
    grid: OccupancyGrid,
    domain: ReachableDomain,
    origin_xy: tuple[float, float],
    r_max_m: float,
    direction_rad: float | None,
    avoid_xy: list[tuple[float, float]] | tuple[()] = (),
    min_cluster_cells: int = 8,
    min_distance_m: float = 1.0,
    avoid_radius_m: float = 1.5,
    limit: int = 4,
    travel_heading_rad: float | None = None,
    snap_m: float = 1.0,
    range_from_xy: tuple[float, float] | None = None,
    score_offset: Callable[[tuple[float, float]], float] | None = None,
) -> list[Frontier]:
    """Frontier cluster points within r_max_m of origin_xy (of range_from_xy when given: where
    the robot stands after exploring, so a long stage explores on), best first.

    Score: the cluster's size (log) plus twice the cosine between the stage's direction and the
    direction from the origin (no direction: the cosine with `travel_heading_rad`, the
    direction of travel so far, at half that weight, so exploring leads on rather than back;
    neither: size alone), plus `score_offset` of the point when given; points nearer than
    min_distance_m to the origin or within avoid_radius_m of `avoid_xy` (places already
    explored) are skipped.
    """
    if domain.mask.size == 0:
        return []
    # The frontier's edge is taken where the robot's centre can go (the footprint's inflation
    # only): with the domain's clearance on top, a 1.2 m corridor's far edge is a few cells
    # across, under min_cluster_cells, and a corridor would have no frontier at all. Each
    # point is then moved to the nearest domain cell, where P1 and the planner can use it.
    region = domain.mask if domain.connected is None else domain.connected
    free = grid.free & region
    unknown = grid.unknown
    near_unknown = ndimage.binary_dilation(unknown, structure=_EIGHT)
    edge = free & near_unknown
    labels, n = ndimage.label(edge, structure=_EIGHT)
    if n == 0:
        return []
    frame = grid.frame
    rows, cols = np.nonzero(labels)
    ids = labels[rows, cols]
    xy = frame.to_xy(np.stack([rows, cols], axis=-1))
    out: list[Frontier] = []
    ox, oy = origin_xy
    rx, ry = range_from_xy if range_from_xy is not None else origin_xy
    for k in range(1, n + 1):
        sel = ids == k
        count = int(sel.sum())
        if count < min_cluster_cells:
            continue
        pts = xy[sel]
        centre = pts.mean(axis=0)
        # The member cell nearest the centroid: a curved frontier's centroid may lie off it.
        i = int(np.argmin(np.hypot(pts[:, 0] - centre[0], pts[:, 1] - centre[1])))
        px, py = float(pts[i, 0]), float(pts[i, 1])
        if domain.connected is not None and not domain(np.asarray([[px, py]]))[0]:
            snapped = nearest_cell(domain.mask, frame, (px, py), snap_m)
            if snapped is None:
                continue
            sx, sy = frame.to_xy(np.asarray(snapped))
            px, py = float(sx), float(sy)
        dist = math.hypot(px - ox, py - oy)
        if math.hypot(px - rx, py - ry) > r_max_m or dist < min_distance_m:
            continue
        if any(math.hypot(px - a[0], py - a[1]) < avoid_radius_m for a in avoid_xy):
            continue
        score = math.log(count)
        heading, weight = (
            (direction_rad, 2.0) if direction_rad is not None else (travel_heading_rad, 1.0)
        )
        if heading is not None:
            score += weight * ((px - ox) * math.cos(heading) + (py - oy) * math.sin(heading)) / dist
        if score_offset is not None:
            score += score_offset((px, py))
        out.append(Frontier((px, py), count, score))
    out.sort(key=lambda f: (-f.score, f.xy))
    return out[:limit]


def direction_frontiers(
    k: GraphConstraint,
    stage: int,
    coords: Mapping[str, tuple[float, float]],
    start_yaw_rad: float,
    robot_xy: tuple[float, float],
    config: AgentConfig,
    reachable: Reachable | None = None,
    rng_seed: int | None = None,
) -> list[tuple[float, float]]:
    """Up to config.tree.exploration_branches reachable points toward the stage's direction (any
    direction when unknown), farther than L from the robot: P1 of a type 1 (or 4) constraint
    centred on the robot."""
    direction = k.stage_direction_rad(stage, coords, start_yaw_rad)
    spec = Constraint(
        ConstraintType.ANY if direction is None else ConstraintType.ANGLE,
        "frontier",
        ("robot",),
        stage,
        EdgeRole.WAYPOINT,
        heading_offset_deg=None if direction is None else 0.0,
        angle_tolerance_deg=config.solver.angle_tolerance_deg,
    )
    bound = spec.bind({"robot": robot_xy}, direction or 0.0)
    problem = WaypointProblem.from_config((bound,), robot_xy, config, reachable, rng_seed)
    far = [
        s.xy
        for s in RasterSolver(config.solver.coarse_factor).solve(problem)
        if math.dist(s.xy, robot_xy) > config.solver.exclusion_radius_m
    ]
    return far[: config.tree.exploration_branches]
