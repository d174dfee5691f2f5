"""Constraint solvers: P1 for waypoints (continuous SLSQP or vectorised raster) and objects."""

from __future__ import annotations

from collections.abc import Callable, Sequence

from gcvln.config import Ablation, AgentConfig
from gcvln.errors import ConfigError
from gcvln.graph.library import XY, BoundConstraint
from gcvln.solver.objects import LabelMatch, ObjectCandidate, ObjectSolution, solve_object
from gcvln.solver.open_space import ClearanceField, OpenSpaceTerm
from gcvln.solver.problem import Reachable, WaypointProblem, WaypointSolution, WaypointSolver
from gcvln.solver.raster import RandomFeasibleSolver, RasterSolver
from gcvln.solver.shaping import TravelMetres, shape_objective
from gcvln.solver.slsqp import SlsqpSolver

SOLVERS: dict[str, Callable[[AgentConfig], WaypointSolver]] = {
    "slsqp": lambda config: SlsqpSolver(),
    "raster": lambda config: RasterSolver(config.solver.coarse_factor),
}
"""config.solver.method -> factory taking the config. A new solver is one entry."""


def make_waypoint_solver(config: AgentConfig) -> WaypointSolver:
    """The solver config.solver.method names; the random_solver ablation overrides it."""
    if config.ablation is Ablation.RANDOM_SOLVER:
        return RandomFeasibleSolver()
    try:
        factory = SOLVERS[config.solver.method]
    except KeyError:
        raise ConfigError(
            f"agent parameter 'solver.method' (flat: solver): '{config.solver.method}' is not "
            f"one of {', '.join(SOLVERS)}"
        ) from None
    return factory(config)


def waypoint_problem(
    constraints: Sequence[BoundConstraint],
    origin_xy: XY,
    config: AgentConfig,
    reachable: Reachable | None = None,
    rng_seed: int | None = None,
) -> WaypointProblem:
    """P1 for one waypoint with every hyperparameter from the config."""
    return WaypointProblem.from_config(constraints, origin_xy, config, reachable, rng_seed)


def solve_waypoint(
    constraints: Sequence[BoundConstraint],
    origin_xy: XY,
    config: AgentConfig,
    reachable: Reachable | None = None,
    solver: WaypointSolver | None = None,
    rng_seed: int | None = None,
    clearance: ClearanceField | None = None,
    travel: TravelMetres | None = None,
) -> list[WaypointSolution]:
    """Up to config.solver.max_solutions solutions of P1, best first; [] when infeasible. The
    objective is shaped as config says (gcvln.solver.shaping), measured from origin_xy; with a
    clearance field, open space counts (the last waypoint)."""
    shaped = shape_objective(constraints, origin_xy, config, clearance, travel)
    problem = waypoint_problem(shaped, origin_xy, config, reachable, rng_seed)
    return (solver or make_waypoint_solver(config)).solve(problem)


__all__ = [
    "SOLVERS",
    "ClearanceField",
    "LabelMatch",
    "ObjectCandidate",
    "ObjectSolution",
    "OpenSpaceTerm",
    "RandomFeasibleSolver",
    "RasterSolver",
    "Reachable",
    "SlsqpSolver",
    "WaypointProblem",
    "WaypointSolution",
    "WaypointSolver",
    "make_waypoint_solver",
    "shape_objective",
    "solve_object",
    "solve_waypoint",
    "waypoint_problem",
]
