"""Raster solvers for P1: lattice points of the search box evaluated at once (vectorised).

The lattice runs through the waypoint's parent with spacing `grid_m` (5 cm by default) and is
cut to r_max and to the constraints' bounding boxes. Coarse to fine: the lattice with spacing
`coarse_factor * grid_m` is scored first; each of the k rounds takes its best admissible
point (at least L from the solutions already taken) and refines it on the fine lattice in a
window of +-`coarse_factor` fine cells; while the window's best lies on its edge (the
objective still rising outward, as along a feasible strip thinner than the coarse spacing)
the window moves to it, at most `MAX_CLIMB_STEPS` times. When the coarse lattice holds no
admissible point (a feasible region thinner than its spacing, or one that reachability cuts
away), the fine lattice is scored around the coarse points that an exact slack bound cannot
rule out, so "infeasible" is always decided at the fine resolution, and cheaply when the
constraints themselves have no common point. coarse_factor=1 is the exhaustive search (P1
exact on the fine lattice). `RandomFeasibleSolver` (random_solver ablation) draws
uniformly among the fine lattice's admissible points.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from gcvln.graph.library import XY
from gcvln.solver.problem import WaypointProblem, WaypointSolution
from gcvln.types import FloatArray

Scored = tuple[FloatArray, FloatArray, FloatArray]
MAX_CLIMB_STEPS = 12


def _feasible(problem: WaypointProblem, pts: FloatArray, taken: list[XY]) -> Scored:
    """Admissible, reachable points among `pts`, with objective and margin."""
    pts, objective, margin = problem.feasible_scored(pts, taken)
    reach = problem.is_reachable(pts)
    if not reach.all():
        pts, objective, margin = pts[reach], objective[reach], margin[reach]
    return pts, objective, margin


def _window(problem: WaypointProblem, centre: FloatArray, half_cells: int) -> FloatArray:
    offsets = np.arange(-half_cells, half_cells + 1) * problem.grid_m
    gx, gy = np.meshgrid(centre[0] + offsets, centre[1] + offsets)
    return np.stack([gx.ravel(), gy.ravel()], axis=1)


def _solution(scored: Scored, i: int) -> WaypointSolution:
    pts, objective, margin = scored
    return WaypointSolution(
        (float(pts[i, 0]), float(pts[i, 1])), float(objective[i]), float(margin[i])
    )


def _far_from(pts: FloatArray, xy: XY, radius_m: float) -> np.ndarray:
    dx, dy = pts[:, 0] - xy[0], pts[:, 1] - xy[1]
    return np.asarray(dx * dx + dy * dy >= radius_m * radius_m)


class RasterSolver:
    """P1 on the lattice, best first, each next solution at least L from the earlier ones."""

    name = "raster"

    def __init__(self, coarse_factor: int = 4) -> None:
        self.coarse_factor = max(1, int(coarse_factor))

    def solve(self, problem: WaypointProblem) -> list[WaypointSolution]:
        if self.coarse_factor > 1:
            coarse = _feasible(problem, problem.lattice(problem.grid_m * self.coarse_factor), [])
            if coarse[0].shape[0]:
                return self._refine(problem, coarse)
            return self._exhaustive(problem, _feasible(problem, self._screened(problem), []))
        return self._exhaustive(problem, _feasible(problem, problem.lattice(problem.grid_m), []))

    def _screened(self, problem: WaypointProblem) -> FloatArray:
        """Fine lattice points within one coarse spacing of a coarse point that the exact
        slack screen keeps (coarse points are the fine ones whose indices divide by the
        factor, so every fine point has one within a coarse spacing, Chebyshev)."""
        box = problem.search_box()
        if box is None:
            return np.zeros((0, 2))
        g, cf = problem.grid_m, self.coarse_factor
        ox, oy = problem.origin_xy
        ii = np.arange(np.ceil((box[0] - ox) / g), np.floor((box[1] - ox) / g) + 1)
        jj = np.arange(np.ceil((box[2] - oy) / g), np.floor((box[3] - oy) / g) + 1)
        xs, ys = ox + ii * g, oy + jj * g
        ci, cj = np.flatnonzero(ii % cf == 0), np.flatnonzero(jj % cf == 0)
        if ci.size == 0 or cj.size == 0:
            return problem.lattice(g)
        cx, cy = np.meshgrid(xs[ci], ys[cj])
        coarse = np.stack([cx.ravel(), cy.ravel()], axis=1)
        keep = problem.may_contain(coarse, cf * g * np.sqrt(2.0)).reshape(cj.size, ci.size)
        if not keep.any():
            return np.zeros((0, 2))
        mask = np.zeros((jj.size, ii.size), dtype=np.uint8)
        mask[np.ix_(cj, ci)] = keep
        # A square dilation, separable: two 1-D running maxima.
        mask = ndimage.maximum_filter1d(mask, 2 * cf + 1, axis=0)
        mask = ndimage.maximum_filter1d(mask, 2 * cf + 1, axis=1)
        rows, cols = np.nonzero(mask)
        return np.stack([xs[cols], ys[rows]], axis=1)

    def _exhaustive(self, problem: WaypointProblem, scored: Scored) -> list[WaypointSolution]:
        pts, objective, _ = scored
        alive = np.ones(pts.shape[0], dtype=bool)
        out: list[WaypointSolution] = []
        while len(out) < problem.max_solutions and alive.any():
            idx = np.flatnonzero(alive)
            i = int(idx[np.argmax(objective[idx])])
            out.append(_solution(scored, i))
            alive &= _far_from(pts, out[-1].xy, problem.exclusion_radius_m)
        return out

    def _refine(self, problem: WaypointProblem, coarse: Scored) -> list[WaypointSolution]:
        pts, objective, _ = coarse
        alive = np.ones(pts.shape[0], dtype=bool)
        taken: list[XY] = []
        out: list[WaypointSolution] = []
        while len(out) < problem.max_solutions and alive.any():
            idx = np.flatnonzero(alive)
            i = int(idx[np.argmax(objective[idx])])
            best = self._climb(problem, pts[i], taken)
            if best is None:  # cannot happen unless reachability is not a pure map
                alive[i] = False
                continue
            out.append(best)
            taken.append(best.xy)
            alive &= _far_from(pts, best.xy, problem.exclusion_radius_m)
        # Refinement can lift a later round above an earlier one; pairwise L still holds.
        return sorted(out, key=lambda s: -s.objective)

    def _climb(
        self, problem: WaypointProblem, centre: FloatArray, taken: list[XY]
    ) -> WaypointSolution | None:
        """The best admissible fine point in the window around `centre` (a lattice point);
        while it lies on the window's edge and improves, the window is recentred on it."""
        half_m = self.coarse_factor * problem.grid_m
        best: WaypointSolution | None = None
        for _ in range(MAX_CLIMB_STEPS):
            fine = _feasible(problem, _window(problem, centre, self.coarse_factor), taken)
            if fine[0].shape[0] == 0:
                break
            i = int(np.argmax(fine[1]))
            if best is not None and fine[1][i] <= best.objective:
                break
            best = _solution(fine, i)
            if np.max(np.abs(fine[0][i] - centre)) < half_m - 1e-9:
                break  # an interior maximum of the window
            centre = fine[0][i]
        return best


class RandomFeasibleSolver:
    """random_solver ablation: uniform random admissible points instead of the maximiser."""

    name = "random"

    def solve(self, problem: WaypointProblem) -> list[WaypointSolution]:
        scored = _feasible(problem, problem.lattice(problem.grid_m), [])
        pts = scored[0]
        rng = np.random.default_rng(problem.rng_seed)
        alive = np.ones(pts.shape[0], dtype=bool)
        out: list[WaypointSolution] = []
        while len(out) < problem.max_solutions and alive.any():
            i = int(rng.choice(np.flatnonzero(alive)))
            out.append(_solution(scored, i))
            alive &= _far_from(pts, out[-1].xy, problem.exclusion_radius_m)
        return out
