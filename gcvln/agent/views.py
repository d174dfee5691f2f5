"""What the agent shows of itself: its plan, map and objects, in gcvln's own types (odom frame).

`PlanView` holds the solved waypoints in tree order with their status, the backtracks, and each
constraint's feasible region (min(c) >= 0) as polygon outlines; `ObjectView` one fused instance.
Recorders and pictures convert these; the agent never depends on them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt

from gcvln.graph.library import BoundConstraint
from gcvln.tree import BranchKind, NavigationTree
from gcvln.types import FloatArray

OCCUPIED, FREE, UNKNOWN = 100, 0, -1


@dataclass(frozen=True)
class WaypointView:
    """A branch of the navigation tree the robot may drive to (waypoint or exploration)."""

    order: int
    xy: tuple[float, float]
    node: str
    level: int
    status: str  # unexplored | visited | dead_end | failed | dropped
    kind: str = "solution"  # solution | exploration | root


@dataclass(frozen=True)
class BacktrackView:
    from_xy: tuple[float, float]
    to_xy: tuple[float, float]
    level: int


@dataclass(frozen=True)
class RegionView:
    """One constraint's feasible region on `node`, as a closed polygon (odom, metres)."""

    node: str
    polygon_xy: tuple[tuple[float, float], ...]
    kind: str  # "type N"


@dataclass(frozen=True)
class PlanView:
    waypoints: tuple[WaypointView, ...]
    backtracks: tuple[BacktrackView, ...]
    regions: tuple[RegionView, ...]


@dataclass(frozen=True)
class ObjectView:
    """A fused object instance: centre and axis-aligned size in metres, confidence 0..1."""

    instance: str
    label: str
    center_xyz: tuple[float, float, float]
    size_xyz: tuple[float, float, float]
    confidence: float
    sightings: int
    yaw_rad: float = 0.0


def plan_view(tree: NavigationTree, regions: Sequence[RegionView]) -> PlanView:
    """The tree's drivable branches in creation order, its backtracks, and `regions`."""
    nodes = [n for n in tree.nodes if n.is_waypoint or n.kind is BranchKind.EXPLORATION]
    waypoints = tuple(
        WaypointView(i, n.xy, n.node, n.level, tree.status(n).value, n.kind.value)
        for i, n in enumerate(nodes)
    )
    by_id = {n.id: n for n in tree.nodes}
    backtracks = []
    for ev in tree.events:
        if ev.kind == "backtrack":
            src = by_id[int(ev.detail["from_id"])]
            to = ev.detail.get("xy", list(by_id[int(ev.tree_id or 0)].xy))
            backtracks.append(BacktrackView(tree.drive_point(src), (to[0], to[1]), ev.level))
    return PlanView(waypoints, tuple(backtracks), tuple(regions))


def occupancy_values(
    occupied: npt.NDArray[np.bool_], free: npt.NDArray[np.bool_]
) -> npt.NDArray[np.int8]:
    """Boolean layers -> int8 cells: 100 occupied, 0 free, -1 unknown (also the /map values
    of a recording)."""
    out = np.full(occupied.shape, UNKNOWN, dtype=np.int8)
    out[free] = FREE
    out[occupied] = OCCUPIED
    return out


def region_outlines(
    node: str,
    constraints: Sequence[BoundConstraint],
    origin_xy: tuple[float, float],
    r_max_m: float,
    cell_m: float = 0.1,
    max_points: int = 64,
) -> list[RegionView]:
    """Each constraint's satisfied set within r_max of the origin, traced as polygons."""
    n = int(np.ceil(r_max_m / cell_m))
    offsets = (np.arange(-n, n + 1) + 0.0) * cell_m
    gx, gy = np.meshgrid(origin_xy[0] + offsets, origin_xy[1] + offsets)
    pts: FloatArray = np.stack([gx.ravel(), gy.ravel()], axis=1)
    in_range = np.hypot(pts[:, 0] - origin_xy[0], pts[:, 1] - origin_xy[1]) <= r_max_m
    out: list[RegionView] = []
    for c in constraints:
        ok = in_range.copy()
        ok[in_range] = c.satisfied(pts[in_range])
        mask = ok.reshape(gx.shape).astype(np.uint8)
        if not mask.any():
            continue
        contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
        for contour in contours:
            if len(contour) < 3:
                continue
            eps = 0.5 * max(1.0, len(contour) / max_points)
            poly = cv2.approxPolyDP(contour, eps, True).reshape(-1, 2)
            xy = tuple(
                (float(origin_xy[0] + (col - n) * cell_m), float(origin_xy[1] + (row - n) * cell_m))
                for col, row in poly
            )
            out.append(RegionView(node, xy, f"type {int(c.spec.ctype)}"))
    return out
