"""Geodesic distance and shortest path on a boolean free-space grid (metrics, scenario checks).

Points are (x, y) in metres in the grid's frame; travel is allowed only through free cells.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from gcvln.geometry.grid import GridFrame
from gcvln.planning.fmm import _cell_of, arrival_field, descend, nearest_cell, reachable_component


def _snap(
    free_mask: npt.NDArray[np.bool_], frame: GridFrame, xy: tuple[float, float], snap_m: float
) -> tuple[tuple[float, float], float] | None:
    """The point itself if its cell is free, else the nearest free cell centre within snap_m,
    with the straight distance to it."""
    cell = nearest_cell(free_mask, frame, xy, snap_m)
    if cell is None:
        return None
    if cell == _cell_of(frame, xy):
        return (float(xy[0]), float(xy[1])), 0.0
    c = frame.to_xy(np.array(cell))
    return (float(c[0]), float(c[1])), math.hypot(c[0] - xy[0], c[1] - xy[1])


def _prepare(
    free_mask: npt.NDArray[np.bool_],
    frame: GridFrame,
    start_xy: tuple[float, float],
    goal_xy: tuple[float, float],
    snap_m: float,
) -> tuple[tuple[float, float], float, tuple[float, float], float, npt.NDArray[np.bool_]] | None:
    if free_mask.shape != frame.shape:
        raise ValueError(f"free mask {free_mask.shape} does not match the grid {frame.shape}")
    s = _snap(free_mask, frame, start_xy, snap_m)
    g = _snap(free_mask, frame, goal_xy, snap_m)
    if s is None or g is None:
        return None
    component = reachable_component(free_mask, _cell_of(frame, s[0]))
    if not component[_cell_of(frame, g[0])]:
        return None
    return s[0], s[1], g[0], g[1], component


def geodesic_distance(
    free_mask: npt.NDArray[np.bool_],
    frame: GridFrame,
    start_xy: tuple[float, float],
    goal_xy: tuple[float, float],
    snap_m: float = 0.25,
) -> float:
    """Shortest travel distance in metres through free cells; inf if unreachable.

    A point on a non-free cell is first moved to the nearest free cell within snap_m (that step's
    straight length is included); farther than that, the distance is inf.
    """
    prep = _prepare(free_mask, frame, start_xy, goal_xy, snap_m)
    if prep is None:
        return math.inf
    s, ds, g, dg, component = prep
    if math.hypot(s[0] - g[0], s[1] - g[1]) < 1e-9:
        return ds + dg
    field = arrival_field(frame, component, g)
    return ds + field.at(s) + dg


def shortest_path(
    free_mask: npt.NDArray[np.bool_],
    frame: GridFrame,
    start_xy: tuple[float, float],
    goal_xy: tuple[float, float],
    snap_m: float = 0.25,
) -> list[tuple[float, float]]:
    """The shortest path as (x, y) points from start to goal; empty if unreachable."""
    prep = _prepare(free_mask, frame, start_xy, goal_xy, snap_m)
    if prep is None:
        return []
    s, ds, g, dg, component = prep
    field = arrival_field(frame, component, g)
    pts = [tuple(map(float, p)) for p in descend(field, s)]
    out: list[tuple[float, float]] = []
    if ds > 0:
        out.append((float(start_xy[0]), float(start_xy[1])))
    out.extend((p[0], p[1]) for p in pts)
    if dg > 0:
        out.append((float(goal_xy[0]), float(goal_xy[1])))
    return out
