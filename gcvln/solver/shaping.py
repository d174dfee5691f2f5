"""P1's objective as solved by default, shaped without changing its feasible set (project choices).

P1 maximises the sum of every term. Two terms of the library behave badly in that sum:
- the waypoint edge's angle term grows without bound along the stage's direction, so when an
  object constrains the waypoint ("turn left and stop next to the sofa") it drags the waypoint
  to the far edge of the object's region; with `waypoint_angle_weight_with_objects` < 1 its
  positive part counts less in the objective (0: not at all), its sign is kept, so the
  feasible set (min(c) >= 0) is exactly the paper's;
- a flat objective (type 5 alone, whose maximum is a whole ring) leaves ties to the lattice
  order; `tie_break_per_m` adds a term that prefers the shorter drive from the parent (also
  between stops that differ a little in the constraints' value: the near side of an object);
- given a clearance field (the caller passes one for the last waypoint), a term that prefers
  open space, `final_open_space_per_m` per metre of clearance up to `open_space_cap_m`: the
  stop in front of a bookshelf rather than wedged beside it (gcvln.solver.open_space).
Both are terms of the graph library's Term protocol (map frame, metres). Every P1 solved through
`solve_waypoint` is shaped so (the node solver's, for the agent and `testbench plan` alike); the
config switch `objective_shaping = False` solves the paper's plain objective.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from gcvln.config import AgentConfig
from gcvln.graph.library import BoundConstraint, EdgeRole
from gcvln.graph.terms import AngleTerm, Box, Term
from gcvln.solver.open_space import ClearanceField, OpenSpaceTerm, central_difference
from gcvln.types import FloatArray


@dataclass(frozen=True)
class ScaledTerm:
    """`inner` with its positive part scaled by `weight` (0 <= weight <= 1); sign kept."""

    inner: Term
    weight: float

    @property
    def kind(self) -> str:
        return self.inner.kind

    def evaluate(self, points: npt.ArrayLike) -> FloatArray:
        v = self.inner.evaluate(points)
        return np.asarray(np.where(v > 0.0, self.weight * v, v), dtype=float)

    def gradient(self, point: npt.ArrayLike) -> FloatArray:
        v = float(self.inner.evaluate(np.asarray(point, dtype=float).reshape(1, 2))[0])
        g = self.inner.gradient(point)
        return np.asarray(self.weight * g if v > 0.0 else g, dtype=float)

    def bounds(self) -> Box | None:
        return self.inner.bounds()

    def slack(self, points: npt.ArrayLike, radius_m: float) -> FloatArray:
        # Slope at most 1 in the inner value: the inner slack still bounds the growth.
        return self.inner.slack(points, radius_m)


TravelMetres = Callable[[npt.ArrayLike], FloatArray]
"""(N, 2) map-frame points -> (N,) metres of travel to them from the drive's start (inf where
the start does not reach)."""


@dataclass(frozen=True)
class ShorterDriveTerm:
    """rate * (reach - drive(v)): >= 0 within `reach` of the origin, larger nearer to it. The
    drive is |v - origin|, or with `travel` the metres travelled to v along the map (a room's
    near side is the one behind its door, not the one behind a wall); points the travel does
    not reach count at `reach` (no preference)."""

    origin: tuple[float, float]
    reach_m: float
    rate_per_m: float
    travel: TravelMetres | None = None
    kind: str = "tie_break"

    def _drive_m(self, p: FloatArray) -> FloatArray:
        straight = np.hypot(p[:, 0] - self.origin[0], p[:, 1] - self.origin[1])
        if self.travel is None:
            return np.asarray(straight, dtype=float)
        along = np.maximum(self.travel(p), straight)  # travel is never shorter than the line
        return np.asarray(np.where(np.isfinite(along), np.minimum(along, self.reach_m),
                                   self.reach_m), dtype=float)  # fmt: skip

    def evaluate(self, points: npt.ArrayLike) -> FloatArray:
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        return np.asarray(self.rate_per_m * (self.reach_m - self._drive_m(p)), dtype=float)

    def gradient(self, point: npt.ArrayLike) -> FloatArray:
        if self.travel is not None:
            return central_difference(self.evaluate, point, 0.05)
        p = np.asarray(point, dtype=float).reshape(2)
        d = p - np.asarray(self.origin)
        r = float(np.hypot(*d))
        if r < 1e-9:
            return np.zeros(2)
        return np.asarray(-self.rate_per_m * d / r, dtype=float)

    def bounds(self) -> Box | None:
        return None

    def slack(self, points: npt.ArrayLike, radius_m: float) -> FloatArray:
        # Travel can jump at a wall: with it, a bound of the whole term's range.
        n = np.asarray(points, dtype=float).reshape(-1, 2).shape[0]
        if self.travel is not None:
            return np.full(n, self.rate_per_m * self.reach_m)
        return np.full(n, self.rate_per_m * radius_m)


def shape_objective(
    constraints: Sequence[BoundConstraint],
    origin_xy: tuple[float, float],
    config: AgentConfig,
    clearance: ClearanceField | None = None,
    travel: TravelMetres | None = None,
) -> tuple[BoundConstraint, ...]:
    """The constraints of one waypoint with the objective shaped as the module says; unchanged
    when config.solver.objective_shaping is off. origin_xy: where the drive starts (map frame);
    clearance: the map's clearance field when open space should count (the last waypoint);
    travel: metres of travel from origin_xy along the map, for the shorter-drive preference
    (config.solver.tie_break_along_map; None: the straight line)."""
    if not config.solver.objective_shaping:
        return tuple(constraints)
    objects_constrain = any(c.spec.role is EdgeRole.OBJECT and c.terms for c in constraints)
    weight = min(max(config.solver.waypoint_angle_weight_with_objects, 0.0), 1.0)
    out = []
    tie_done = False
    for c in constraints:
        terms = list(c.terms)
        if c.spec.role is EdgeRole.WAYPOINT and objects_constrain and weight < 1.0:
            terms = [ScaledTerm(t, weight) if isinstance(t, AngleTerm) else t for t in terms]
        if config.solver.tie_break_per_m > 0.0 and terms and not tie_done:
            reach = config.solver.r_max_m + 1.0  # positive on the whole r_max disc
            along = travel if config.solver.tie_break_along_map else None
            if along is not None:  # P1's domain reaches this far along the map
                reach = max(reach, config.solver.reach_travel_factor * config.solver.r_max_m + 1.0)
            terms.append(ShorterDriveTerm(origin_xy, reach, config.solver.tie_break_per_m, along))
            if clearance is not None and config.solver.final_open_space_per_m > 0.0:
                terms.append(
                    OpenSpaceTerm(
                        clearance,
                        config.solver.final_open_space_per_m,
                        config.solver.open_space_cap_m,
                    )
                )
            tie_done = True
        out.append(BoundConstraint(c.spec, tuple(terms)))
    return tuple(out)


__all__ = ["ScaledTerm", "ShorterDriveTerm", "TravelMetres", "shape_objective"]
