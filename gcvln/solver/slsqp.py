"""Continuous solver for P1: scipy's SLSQP from several seeds drawn in the feasible region.

Seeds: random points and a coarse lattice of the search box, kept when admissible and
reachable (so a feasible problem is never reported infeasible for want of a starting point
at the lattice's resolution). Each of the k rounds starts SLSQP from the best seed and from
random others, with every sub-constraint, r_max and the exclusion discs as smooth inequality
constraints and analytic gradients. Reachability is not smooth: a local optimum that lands on
an unreachable point is dropped, and the best seed itself is always a fallback candidate.
"""

from __future__ import annotations

import logging
import warnings

import numpy as np
from scipy.optimize import minimize

from gcvln.graph.library import XY
from gcvln.solver.problem import WaypointProblem, WaypointSolution
from gcvln.types import FloatArray

log = logging.getLogger(__name__)

# Accept an optimiser's point when it violates a constraint by less than this (term units).
_ACCEPT_TOL = 1e-7


class SlsqpSolver:
    """P1 by sequential least squares programming; `samples` random seed candidates."""

    name = "slsqp"

    def __init__(self, samples: int = 128, coarse_cells: int = 24, max_iter: int = 60) -> None:
        self.samples = samples
        self.coarse_cells = coarse_cells
        self.max_iter = max_iter

    def _seed_pool(
        self, problem: WaypointProblem, rng: np.random.Generator
    ) -> tuple[FloatArray, FloatArray]:
        box = problem.search_box()
        if box is None:
            return np.zeros((0, 2)), np.zeros(0)
        span = max(box[1] - box[0], box[3] - box[2], problem.grid_m)
        coarse = problem.lattice(max(problem.grid_m, span / self.coarse_cells))
        rand = np.column_stack(
            [rng.uniform(box[0], box[1], self.samples), rng.uniform(box[2], box[3], self.samples)]
        )
        pool = np.concatenate([coarse, rand])
        objective, margin = problem.score(pool)
        ok = problem.admissible(pool, margin=margin)
        pool, objective = pool[ok], objective[ok]
        reach = problem.is_reachable(pool)
        return pool[reach], objective[reach]

    def solve(self, problem: WaypointProblem) -> list[WaypointSolution]:
        rng = np.random.default_rng(problem.rng_seed)
        pool, pool_objective = self._seed_pool(problem, rng)
        terms = [t for c in problem.constraints for t in c.terms]
        out: list[WaypointSolution] = []
        taken: list[XY] = []
        while len(out) < problem.max_solutions and pool.shape[0]:
            alive = problem.admissible(pool, taken=taken)
            if not alive.any():
                break
            idx = np.flatnonzero(alive)
            best = int(idx[np.argmax(pool_objective[idx])])
            others = idx[idx != best]
            extra = rng.choice(others, size=min(len(others), problem.seeds - 1), replace=False)
            candidates: list[FloatArray] = [pool[best]]
            for seed in [best, *extra.tolist()]:
                x = self._local(problem, terms, taken, pool[seed])
                if x is not None:
                    candidates.append(x)
            cand = np.asarray(candidates)
            objective, margin = problem.score(cand)
            ok = problem.admissible(cand, taken=taken, tol=_ACCEPT_TOL, margin=margin)
            ok[0] = True  # the seed is admissible by construction
            ok[1:] &= problem.is_reachable(cand[1:])
            choice = int(np.flatnonzero(ok)[np.argmax(objective[ok])])
            xy = (float(cand[choice, 0]), float(cand[choice, 1]))
            out.append(WaypointSolution(xy, float(objective[choice]), float(margin[choice])))
            taken.append(xy)
        # A local optimum of a later round can beat an earlier round's; pairwise L still holds.
        return sorted(out, key=lambda s: -s.objective)

    def _local(
        self, problem: WaypointProblem, terms: list, taken: list[XY], x0: FloatArray
    ) -> FloatArray | None:
        origin = np.asarray(problem.origin_xy, dtype=float)
        r2 = problem.r_max_m**2
        l2 = problem.exclusion_radius_m**2
        away = np.asarray(taken, dtype=float).reshape(-1, 2)

        def f(x: FloatArray) -> float:
            return -float(sum(t.evaluate(x)[0] for t in terms))

        def df(x: FloatArray) -> FloatArray:
            g = np.zeros(2)
            for t in terms:
                g -= t.gradient(x)
            return g

        def cons(x: FloatArray) -> FloatArray:
            parts = [np.array([t.evaluate(x)[0] for t in terms])]
            parts.append(np.array([r2 - float(np.sum((x - origin) ** 2))]))
            if away.shape[0]:
                parts.append(np.sum((x - away) ** 2, axis=1) - l2)
            return np.concatenate(parts)

        def dcons(x: FloatArray) -> FloatArray:
            rows = [t.gradient(x) for t in terms]
            rows.append(-2.0 * (x - origin))
            rows.extend(2.0 * (x - a) for a in away)
            return np.asarray(rows, dtype=float).reshape(-1, 2)

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            try:
                res = minimize(
                    f,
                    x0,
                    jac=df,
                    method="SLSQP",
                    constraints=[{"type": "ineq", "fun": cons, "jac": dcons}],
                    options={"maxiter": self.max_iter, "ftol": 1e-9},
                )
            except (ValueError, np.linalg.LinAlgError) as exc:
                log.debug("SLSQP failed from %s: %s", x0, exc)
                return None
        x = np.asarray(res.x, dtype=float)
        return x if np.all(np.isfinite(x)) else None
