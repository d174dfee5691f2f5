"""Sub-constraint terms (the paper's c^a, c^d and the project's extra terms), vectorised.

Every term is a scalar function of a candidate point v in the map frame (metres): >= 0 means
satisfied. `evaluate` takes points of shape (N, 2) and returns (N,); `gradient` takes one
point (2,) and returns d term / d v (2,), for the continuous solver; `bounds` is an axis-aligned
box (x_min, x_max, y_min, y_max) that contains the whole satisfied set, or None if unbounded;
`slack(points, radius_m)` bounds how much the term can grow within radius_m of each point (a
point whose value + slack < 0 has no satisfied point within radius_m: the raster solver's
exact screening).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import numpy.typing as npt

from gcvln.geometry.outline import Outline
from gcvln.types import FloatArray

Box = tuple[float, float, float, float]

# Below this radius (m) the direction of v - u is undefined; gradients use the baseline then.
_EPS_M = 1e-9


class Term(Protocol):
    """One sub-constraint: a function of v that is >= 0 where satisfied."""

    @property
    def kind(self) -> str: ...

    def evaluate(self, points: npt.ArrayLike) -> FloatArray: ...

    def gradient(self, point: npt.ArrayLike) -> FloatArray: ...

    def bounds(self) -> Box | None: ...

    def slack(self, points: npt.ArrayLike, radius_m: float) -> FloatArray: ...


def _offsets(points: npt.ArrayLike, centre: tuple[float, float]) -> tuple[FloatArray, FloatArray]:
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    dx = p[:, 0] - centre[0]
    dy = p[:, 1] - centre[1]
    return dx, dy


@dataclass(frozen=True)
class AngleTerm:
    """c^a(v|u) = cos(dphi) r - (r - (v - u) . (cos phi, sin phi)), r = |v - u| (paper).

    Satisfied where the angle theta between v - u and phi has cos(theta) >= 1 - cos(dphi):
    the effective half-angle of the cone is arccos(1 - cos dphi) (73 deg for dphi = 45 deg).
    """

    centre: tuple[float, float]
    phi_rad: float
    dphi_rad: float
    kind: str = "angle"

    def evaluate(self, points: npt.ArrayLike) -> FloatArray:
        dx, dy = _offsets(points, self.centre)
        r = np.hypot(dx, dy)
        along = dx * math.cos(self.phi_rad) + dy * math.sin(self.phi_rad)
        return np.asarray(math.cos(self.dphi_rad) * r - (r - along), dtype=float)

    def gradient(self, point: npt.ArrayLike) -> FloatArray:
        dx, dy = _offsets(point, self.centre)
        r = float(np.hypot(dx[0], dy[0]))
        e = np.array([math.cos(self.phi_rad), math.sin(self.phi_rad)])
        unit = np.array([dx[0], dy[0]]) / r if r > _EPS_M else e
        return np.asarray((math.cos(self.dphi_rad) - 1.0) * unit + e, dtype=float)

    def bounds(self) -> Box | None:
        return None

    def slack(self, points: npt.ArrayLike, radius_m: float) -> FloatArray:
        # |gradient| <= |cos dphi - 1| + 1 everywhere.
        n = np.asarray(points).reshape(-1, 2).shape[0]
        return np.full(n, (2.0 - math.cos(self.dphi_rad)) * radius_m)

    @property
    def effective_half_angle_rad(self) -> float:
        """Half-angle of the satisfied cone: arccos(1 - cos dphi), clipped to [0, pi]."""
        return math.acos(max(-1.0, min(1.0, 1.0 - math.cos(self.dphi_rad))))


@dataclass(frozen=True)
class DistanceTerm:
    """c^d(v|u) = dd^2 - (r - d)^2 (paper): satisfied on the annulus d - dd <= r <= d + dd.

    r = |v - u|; with an `outline` (project choice for "near", docs/method-notes.md) r is the
    distance from v to the object's outline instead, so d is measured from its edge.
    """

    centre: tuple[float, float]
    d_m: float
    dd_m: float
    kind: str = "distance"
    outline: Outline | None = None

    def _radius(self, points: npt.ArrayLike) -> FloatArray:
        if self.outline is not None:
            return self.outline.distance(points)
        dx, dy = _offsets(points, self.centre)
        return np.asarray(np.hypot(dx, dy), dtype=float)

    def evaluate(self, points: npt.ArrayLike) -> FloatArray:
        r = self._radius(points)
        return np.asarray(self.dd_m**2 - (r - self.d_m) ** 2, dtype=float)

    def gradient(self, point: npt.ArrayLike) -> FloatArray:
        p = np.asarray(point, dtype=float).reshape(2)
        base = self.outline.nearest(p) if self.outline is not None else np.asarray(self.centre)
        d = p - base
        r = float(np.hypot(*d))
        if r <= _EPS_M:
            return np.zeros(2)
        return np.asarray(-2.0 * (r - self.d_m) * d / r, dtype=float)

    def bounds(self) -> Box | None:
        reach = self.d_m + self.dd_m + (self.outline.radius_m if self.outline else 0.0)
        cx, cy = self.outline.centre if self.outline is not None else self.centre
        return (cx - reach, cx + reach, cy - reach, cy + reach)

    def slack(self, points: npt.ArrayLike, radius_m: float) -> FloatArray:
        # r (a distance to a point or a convex set) moves by at most radius_m, so (r - d)^2
        # shrinks by at most 2|r - d| h + h^2.
        gap = np.abs(self._radius(points) - self.d_m)
        return np.asarray(2.0 * gap * radius_m + radius_m**2, dtype=float)


@dataclass(frozen=True)
class UpperDistanceTerm:
    """r <= d + dd written as (d + dd) - r: the relax_constraints ablation's distance term."""

    centre: tuple[float, float]
    limit_m: float
    kind: str = "upper_distance"

    def evaluate(self, points: npt.ArrayLike) -> FloatArray:
        dx, dy = _offsets(points, self.centre)
        return np.asarray(self.limit_m - np.hypot(dx, dy), dtype=float)

    def gradient(self, point: npt.ArrayLike) -> FloatArray:
        dx, dy = _offsets(point, self.centre)
        r = float(np.hypot(dx[0], dy[0]))
        if r <= _EPS_M:
            return np.zeros(2)
        return np.asarray(-np.array([dx[0], dy[0]]) / r, dtype=float)

    def bounds(self) -> Box | None:
        cx, cy = self.centre
        return (cx - self.limit_m, cx + self.limit_m, cy - self.limit_m, cy + self.limit_m)

    def slack(self, points: npt.ArrayLike, radius_m: float) -> FloatArray:
        return np.full(np.asarray(points).reshape(-1, 2).shape[0], radius_m)


@dataclass(frozen=True)
class HalfPlaneTerm:
    """(v - o) . (cos phi, sin phi) >= 0: v lies beyond o along phi (project choice for "pass")."""

    centre: tuple[float, float]
    phi_rad: float
    kind: str = "halfplane"

    def evaluate(self, points: npt.ArrayLike) -> FloatArray:
        dx, dy = _offsets(points, self.centre)
        return np.asarray(dx * math.cos(self.phi_rad) + dy * math.sin(self.phi_rad), dtype=float)

    def gradient(self, point: npt.ArrayLike) -> FloatArray:
        return np.array([math.cos(self.phi_rad), math.sin(self.phi_rad)])

    def bounds(self) -> Box | None:
        return None

    def slack(self, points: npt.ArrayLike, radius_m: float) -> FloatArray:
        return np.full(np.asarray(points).reshape(-1, 2).shape[0], radius_m)


@dataclass(frozen=True)
class InsideBoxTerm:
    """min(0, distance of v inside the box's nearest side): 0 inside, negative outside.

    A pure feasibility term (it adds nothing to the objective inside the box): the waypoint of
    a stage that starts inside a room stays in the room's extent (project choice).
    """

    box: Box
    kind: str = "inside_box"

    def _margin(self, points: npt.ArrayLike) -> FloatArray:
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        x0, x1, y0, y1 = self.box
        m = np.minimum(
            np.minimum(p[:, 0] - x0, x1 - p[:, 0]), np.minimum(p[:, 1] - y0, y1 - p[:, 1])
        )
        return np.asarray(m, dtype=float)

    def evaluate(self, points: npt.ArrayLike) -> FloatArray:
        return np.asarray(np.minimum(self._margin(points), 0.0), dtype=float)

    def gradient(self, point: npt.ArrayLike) -> FloatArray:
        p = np.asarray(point, dtype=float).reshape(2)
        x0, x1, y0, y1 = self.box
        sides = [(p[0] - x0, (1.0, 0.0)), (x1 - p[0], (-1.0, 0.0)), (p[1] - y0, (0.0, 1.0)),
                 (y1 - p[1], (0.0, -1.0))]  # fmt: skip
        margin, direction = min(sides, key=lambda s: s[0])
        return np.zeros(2) if margin >= 0.0 else np.asarray(direction, dtype=float)

    def bounds(self) -> Box | None:
        return self.box

    def slack(self, points: npt.ArrayLike, radius_m: float) -> FloatArray:
        return np.full(np.asarray(points).reshape(-1, 2).shape[0], radius_m)
