"""Problem P1 for one waypoint, and the interface every waypoint solver implements.

P1 (paper): maximise sum over c of sum(c), subject to min(c) >= 0 for every c, |v - x_j| >= L
for the solutions already found, v reachable (a predicate from the caller's map) and
|v - origin| <= r_max (origin: the waypoint's parent). Map frame, metres.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import numpy.typing as npt

from gcvln.config import AgentConfig
from gcvln.graph.library import XY, BoundConstraint, intersect_boxes
from gcvln.graph.terms import Box
from gcvln.types import FloatArray

Reachable = Callable[[FloatArray], npt.NDArray[np.bool_]]
"""(N, 2) points in the map frame -> (N,) bool: free or unknown, connected to the robot."""


@dataclass(frozen=True)
class WaypointSolution:
    """One solution of P1: its point, objective (sum of sum(c)) and margin (min of min(c))."""

    xy: XY
    objective: float
    margin: float

    def to_json(self) -> dict[str, float | list[float]]:
        return {
            "xy": [round(self.xy[0], 4), round(self.xy[1], 4)],
            "objective": round(self.objective, 4),
            "margin": round(self.margin, 4),
        }


@dataclass(frozen=True)
class WaypointProblem:
    """Everything a solver needs; hyperparameters come from AgentConfig (see `from_config`)."""

    constraints: tuple[BoundConstraint, ...]
    origin_xy: XY
    r_max_m: float = 6.0
    max_solutions: int = 3
    exclusion_radius_m: float = 1.0
    reachable: Reachable | None = None
    grid_m: float = 0.05
    seeds: int = 12
    rng_seed: int = 0

    @classmethod
    def from_config(
        cls,
        constraints: Sequence[BoundConstraint],
        origin_xy: XY,
        config: AgentConfig,
        reachable: Reachable | None = None,
        rng_seed: int | None = None,
    ) -> WaypointProblem:
        """P1 with every hyperparameter from the agent's config."""
        return cls(
            constraints=tuple(constraints),
            origin_xy=(float(origin_xy[0]), float(origin_xy[1])),
            r_max_m=config.solver.r_max_m,
            max_solutions=config.solver.max_solutions,
            exclusion_radius_m=config.solver.exclusion_radius_m,
            reachable=reachable,
            grid_m=config.solver.grid_m,
            seeds=config.solver.seeds,
            rng_seed=config.seed if rng_seed is None else rng_seed,
        )

    def score(self, points: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
        """(objective, margin) at each point: the sum of sum(c), and the min of min(c) (0 when
        no constraint has terms); every term is evaluated once."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        total = np.zeros(p.shape[0])
        margin = np.full(p.shape[0], np.inf)
        for c in self.constraints:
            if not c.terms:
                continue
            values = c.values(p)
            total += values.sum(axis=1)
            margin = np.minimum(margin, values.min(axis=1))
        margin[np.isinf(margin)] = 0.0
        return total, margin

    def feasible_scored(
        self, points: npt.ArrayLike, taken: Sequence[XY] = (), tol: float = 1e-9
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The admissible points with their objective and margin, terms evaluated only on the
        points that satisfied the ones before (reachability excluded)."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        dx, dy = p[:, 0] - self.origin_xy[0], p[:, 1] - self.origin_xy[1]
        keep = dx * dx + dy * dy <= (self.r_max_m + tol) ** 2
        for x in taken:
            ex, ey = p[:, 0] - x[0], p[:, 1] - x[1]
            keep &= ex * ex + ey * ey >= (self.exclusion_radius_m - tol) ** 2
        p = p[keep]
        total = np.zeros(p.shape[0])
        margin = np.full(p.shape[0], np.inf)
        terms = [t for c in self.constraints for t in c.terms]
        # Bounded terms first: they discard the most points for the least work.
        terms.sort(key=lambda t: t.bounds() is None)
        for term in terms:
            v = term.evaluate(p)
            ok = v >= -tol
            if not ok.all():
                p, total, margin, v = p[ok], total[ok], margin[ok], v[ok]
            total += v
            np.minimum(margin, v, out=margin)
        margin[np.isinf(margin)] = 0.0
        return p, total, margin

    def may_contain(self, points: npt.ArrayLike, radius_m: float) -> npt.NDArray[np.bool_]:
        """False where no point within radius_m can satisfy the constraints and r_max (an
        exact screen from the terms' slack bounds; reachability and exclusion not used)."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        dx, dy = p[:, 0] - self.origin_xy[0], p[:, 1] - self.origin_xy[1]
        ok = np.hypot(dx, dy) <= self.r_max_m + radius_m
        for c in self.constraints:
            for term in c.terms:
                ok &= term.evaluate(p) + term.slack(p, radius_m) >= 0.0
        return ok

    def objective(self, points: npt.ArrayLike) -> FloatArray:
        return self.score(points)[0]

    def margin(self, points: npt.ArrayLike) -> FloatArray:
        return self.score(points)[1]

    def admissible(
        self,
        points: npt.ArrayLike,
        taken: Sequence[XY] = (),
        tol: float = 1e-9,
        margin: FloatArray | None = None,
    ) -> npt.NDArray[np.bool_]:
        """Constraints, r_max and exclusion from `taken` (reachability is separate: costly)."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        ok = (self.margin(p) if margin is None else margin) >= -tol
        ok &= np.hypot(p[:, 0] - self.origin_xy[0], p[:, 1] - self.origin_xy[1]) <= (
            self.r_max_m + tol
        )
        for x in taken:
            ok &= np.hypot(p[:, 0] - x[0], p[:, 1] - x[1]) >= self.exclusion_radius_m - tol
        return ok

    def is_reachable(self, points: npt.ArrayLike) -> npt.NDArray[np.bool_]:
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        if self.reachable is None or p.shape[0] == 0:
            return np.ones(p.shape[0], dtype=bool)
        return np.asarray(self.reachable(p), dtype=bool).reshape(-1)

    def search_box(self) -> Box | None:
        """The r_max box cut by every constraint's bounds; None when it is empty."""
        ox, oy = self.origin_xy
        box: Box = (ox - self.r_max_m, ox + self.r_max_m, oy - self.r_max_m, oy + self.r_max_m)
        for c in self.constraints:
            b = c.bounds()
            if b is not None:
                box = intersect_boxes(box, b)
        if box[0] > box[1] or box[2] > box[3]:
            return None
        return box

    def lattice(self, spacing_m: float) -> FloatArray:
        """Points of a lattice through the origin with `spacing_m`, inside the search box."""
        box = self.search_box()
        if box is None:
            return np.zeros((0, 2))
        ox, oy = self.origin_xy
        i0, i1 = np.ceil((box[0] - ox) / spacing_m), np.floor((box[1] - ox) / spacing_m)
        j0, j1 = np.ceil((box[2] - oy) / spacing_m), np.floor((box[3] - oy) / spacing_m)
        xs = ox + np.arange(i0, i1 + 1) * spacing_m
        ys = oy + np.arange(j0, j1 + 1) * spacing_m
        gx, gy = np.meshgrid(xs, ys)
        return np.stack([gx.ravel(), gy.ravel()], axis=1)


class WaypointSolver(Protocol):
    """Solves P1 up to max_solutions times: solutions best first, [] when infeasible."""

    def solve(self, problem: WaypointProblem) -> list[WaypointSolution]: ...
