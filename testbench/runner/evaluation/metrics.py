"""VLN-CE evaluation metrics (method.md section 8) on planar paths in the world frame.

Distances in metres. `goal_distance` maps an (N, 2) array of points to their geodesic distance
to the goal on the ground-truth occupancy grid (inf where unreachable).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
import numpy.typing as npt

from gcvln.types import FloatArray

GoalDistance = Callable[[FloatArray], FloatArray]
NDTW_RESAMPLE_M = 0.25


@dataclass
class EpisodeMetrics:
    """The metrics of one episode; rates are 0/1 for one episode, fractions over a suite.
    Their names are result.json's keys: Result extends this class."""

    success: bool
    ne: float
    osr: bool
    spl: float
    ndtw: float
    sdtw: float
    path_length: float
    collisions: int

    def as_dict(self) -> dict[str, Any]:
        """The metrics by their result.json keys (ne may be inf: unreachable)."""
        return {f.name: getattr(self, f.name) for f in fields(EpisodeMetrics)}


METRIC_KEYS = tuple(f.name for f in fields(EpisodeMetrics))


def path_length(path_xy: npt.ArrayLike) -> float:
    """Length of a polyline (N, 2) in metres."""
    p = np.asarray(path_xy, dtype=float)
    if len(p) < 2:
        return 0.0
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())


def resample_path(path_xy: npt.ArrayLike, step_m: float = NDTW_RESAMPLE_M) -> FloatArray:
    """Points every step_m along the polyline, both ends included."""
    p = np.asarray(path_xy, dtype=float).reshape(-1, 2)
    if len(p) == 0:
        raise ValueError("cannot resample an empty path")
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    total = float(seg.sum())
    if total == 0.0:
        return p[:1].copy()
    cumulative = np.concatenate([[0.0], np.cumsum(seg)])
    count = max(math.floor(total / step_m + 1e-9), 0)
    stations = np.arange(count + 1) * step_m
    if total - stations[-1] > 1e-9:
        stations = np.append(stations, total)
    x = np.interp(stations, cumulative, p[:, 0])
    y = np.interp(stations, cumulative, p[:, 1])
    return np.stack([x, y], axis=1)


def dtw_distance(query_xy: npt.ArrayLike, reference_xy: npt.ArrayLike) -> float:
    """Exact dynamic time warping with Euclidean point costs (O(N M) time, O(M) memory)."""
    q = np.asarray(query_xy, dtype=float)
    r = np.asarray(reference_xy, dtype=float)
    cost = np.linalg.norm(q[:, None, :] - r[None, :, :], axis=2)
    previous = np.full(len(r) + 1, np.inf)
    previous[0] = 0.0
    for i in range(len(q)):
        current = np.full(len(r) + 1, np.inf)
        row = cost[i]
        for j in range(1, len(r) + 1):
            current[j] = row[j - 1] + min(previous[j], previous[j - 1], current[j - 1])
        previous = current
    return float(previous[-1])


def ndtw(path_xy: npt.ArrayLike, reference_xy: npt.ArrayLike, threshold_m: float) -> float:
    """Normalised DTW: exp(-DTW(Q, R) / (|R| * threshold)), both paths resampled every 0.25 m."""
    q = resample_path(path_xy)
    r = resample_path(reference_xy)
    return float(math.exp(-dtw_distance(q, r) / (len(r) * threshold_m)))


def episode_metrics(
    path_xy: npt.ArrayLike,
    reference_xy: npt.ArrayLike,
    goal_distance: GoalDistance,
    shortest_path_m: float,
    success_radius_m: float,
    agent_stopped: bool,
    collisions: int,
) -> EpisodeMetrics:
    """All metrics of one episode. Success needs the agent's own stop inside the radius."""
    path = np.asarray(path_xy, dtype=float).reshape(-1, 2)
    distances = goal_distance(path)
    ne = float(distances[-1])
    success = bool(agent_stopped and ne <= success_radius_m)
    osr = bool(np.min(distances) <= success_radius_m)
    driven = path_length(path)
    spl = float(success) * shortest_path_m / max(shortest_path_m, driven, 1e-9)
    n = ndtw(path, reference_xy, success_radius_m)
    return EpisodeMetrics(
        success=success,
        ne=ne,
        osr=osr,
        spl=spl,
        ndtw=n,
        sdtw=float(success) * n,
        path_length=driven,
        collisions=int(collisions),
    )
