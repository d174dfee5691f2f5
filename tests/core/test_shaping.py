"""Project choices in P1 and K: objective shaping (gcvln.solver.shaping) and rooms entered."""

from __future__ import annotations

import math

import numpy as np

from gcvln.config import AgentConfig
from gcvln.graph import BoundConstraint, Constraint, ConstraintType, EdgeRole
from gcvln.solver import RasterSolver, shape_objective, solve_waypoint, waypoint_problem

ORIGIN = (0.0, 0.0)


def _stop_next_to_sofa() -> list[BoundConstraint]:
    """ "turn left and stop next to the sofa": type 1 (left) on w1 and type 5 around the sofa."""
    coords = {"w0": ORIGIN, "o1.1": (0.5, 3.0)}
    heading = Constraint(
        ConstraintType.ANGLE, "w1", ("w0",), 1, EdgeRole.WAYPOINT, heading_offset_deg=90.0
    )
    near = Constraint(
        ConstraintType.DISTANCE, "w1", ("o1.1", "w0"), 1, EdgeRole.OBJECT, distance_m=1.5
    )
    return [heading.bind(coords, 0.0), near.bind(coords, 0.0)]


def _lattice() -> np.ndarray:
    xs = np.arange(-6.0, 6.01, 0.1)
    gx, gy = np.meshgrid(xs, xs)
    return np.stack([gx.ravel(), gy.ravel()], axis=1)


def _feasible(constraints: list[BoundConstraint] | tuple[BoundConstraint, ...]) -> np.ndarray:
    pts = _lattice()
    ok = np.ones(len(pts), dtype=bool)
    for c in constraints:
        ok &= c.min(pts) >= 0.0
    return ok


def test_shaping_keeps_the_feasible_set_exactly() -> None:
    raw = _stop_next_to_sofa()
    shaped = shape_objective(raw, ORIGIN, AgentConfig())
    inside = np.hypot(*_lattice().T) <= AgentConfig().solver.r_max_m
    assert np.array_equal(_feasible(raw) & inside, _feasible(shaped) & inside)
    assert (_feasible(raw) & inside).sum() > 50


def test_shaped_optimum_stays_by_the_object_the_plain_one_runs_to_the_edge() -> None:
    raw = _stop_next_to_sofa()
    sofa = (0.5, 3.0)
    plain = solve_waypoint(
        raw, ORIGIN, AgentConfig().with_params(objective_shaping=False), solver=RasterSolver()
    )
    shaped = solve_waypoint(raw, ORIGIN, AgentConfig(), solver=RasterSolver())
    # Plain P1: the type 1 term grows along the heading and drags the point off the ring's
    # optimum, beyond the sofa; shaped: the ring's own optimum, d = 1.5 m from the sofa.
    assert math.dist(plain[0].xy, sofa) > 1.5 + 0.25
    assert math.hypot(*plain[0].xy) > math.hypot(*sofa)
    assert abs(math.dist(shaped[0].xy, sofa) - 1.5) < 0.15


def test_switch_off_is_the_papers_objective() -> None:
    raw = _stop_next_to_sofa()
    off = AgentConfig().with_params(objective_shaping=False)
    assert shape_objective(raw, ORIGIN, off) == tuple(raw)
    problem = waypoint_problem(raw, ORIGIN, off)
    best = solve_waypoint(raw, ORIGIN, off, solver=RasterSolver())[0]
    assert math.isclose(best.objective, float(problem.objective([best.xy])[0]), abs_tol=1e-9)


def test_bool_switch_from_scenario_params() -> None:
    assert (
        AgentConfig().with_params({"objective_shaping": "false"}).solver.objective_shaping is False
    )
    assert AgentConfig().with_params({"objective_shaping": True}).solver.objective_shaping is True


def test_into_a_room_is_type_5_around_it_unless_switched_off() -> None:
    from gcvln.graph import build_graph_constraint
    from gcvln.instruction import make_decomposer

    g = make_decomposer("rules").decompose("Walk into the kitchen and stop by the fridge.")
    for flag, expected in ((True, ConstraintType.DISTANCE), (False, ConstraintType.THROUGH)):
        k = build_graph_constraint(g, AgentConfig().with_params(room_through_as_near=flag))
        room = [c for c in k.constraints if c.child == "w1" and c.role is EdgeRole.OBJECT]
        assert [c.ctype for c in room] == [expected]
