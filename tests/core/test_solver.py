"""P1 solvers (raster, SLSQP, random) and object-node solving."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from gcvln.config import Ablation, AgentConfig
from gcvln.graph import BoundConstraint, Constraint, ConstraintType, EdgeRole
from gcvln.solver import (
    ObjectCandidate,
    RandomFeasibleSolver,
    RasterSolver,
    SlsqpSolver,
    make_waypoint_solver,
    solve_object,
    solve_waypoint,
    waypoint_problem,
)

CFG = AgentConfig()
SOLVERS = [RasterSolver(), RasterSolver(coarse_factor=1), SlsqpSolver()]


def _c(
    ctype: ConstraintType, parents: tuple[str, ...], coords: dict, ref: float = 0.0, **kw: object
) -> BoundConstraint:
    spec = Constraint(ctype, "v", parents, 1, EdgeRole.WAYPOINT, **kw)  # type: ignore[arg-type]
    return spec.bind(coords, ref)


def _through_problem() -> list[BoundConstraint]:
    coords = {"w": (0.0, 0.0), "door": (3.0, 0.5)}
    return [
        _c(ConstraintType.ANGLE, ("w",), coords, heading_offset_deg=0.0),
        _c(ConstraintType.THROUGH, ("w", "door"), coords),
    ]


def _check_solutions(
    constraints: list[BoundConstraint],
    sols: list,
    origin=(0.0, 0.0),
    cfg: AgentConfig = CFG,
    ordered: bool = True,
) -> None:
    assert 0 < len(sols) <= cfg.solver.max_solutions
    pts = np.array([s.xy for s in sols])
    for c in constraints:
        assert np.all(c.min(pts) >= -1e-6)
    assert np.all(np.hypot(*(pts - np.array(origin)).T) <= cfg.solver.r_max_m + 1e-6)
    for i in range(len(sols)):
        for j in range(i):
            assert math.dist(sols[i].xy, sols[j].xy) >= cfg.solver.exclusion_radius_m - 1e-6
    objective = [s.objective for s in sols]
    expected = np.sum([c.sum(pts) for c in constraints], axis=0)
    assert objective == pytest.approx(expected.tolist())
    if ordered:
        assert objective == sorted(objective, reverse=True)


@pytest.mark.parametrize("solver", SOLVERS, ids=lambda s: f"{s.name}")
def test_solutions_satisfy_constraints_are_apart_and_ordered(solver: object) -> None:
    cons = _through_problem()
    sols = solver.solve(waypoint_problem(cons, (0.0, 0.0), CFG))  # type: ignore[attr-defined]
    assert len(sols) == 3
    _check_solutions(cons, sols)
    # The optimum of sum(c): on the door's axis about d + dd/... beyond the door.
    best = np.array(sols[0].xy)
    assert np.linalg.norm(best - np.array([5.2, 0.66])) < 0.2


def test_raster_and_slsqp_agree_on_the_optimum() -> None:
    cons = _through_problem()
    p = waypoint_problem(cons, (0.0, 0.0), CFG)
    raster, slsqp = RasterSolver().solve(p)[0], SlsqpSolver().solve(p)[0]
    # The continuous optimum is at least as good as the lattice one and within a cell of it.
    assert slsqp.objective >= raster.objective - 1e-9
    assert math.dist(raster.xy, slsqp.xy) < 2 * CFG.solver.grid_m


@pytest.mark.parametrize("solver", SOLVERS, ids=lambda s: f"{s.name}")
def test_infeasible_returns_no_solution(solver: object) -> None:
    coords = {"w": (0.0, 0.0)}
    cons = [
        _c(ConstraintType.ANGLE, ("w",), coords, heading_offset_deg=0.0),
        _c(ConstraintType.ANGLE, ("w",), coords, heading_offset_deg=180.0),
        _c(ConstraintType.DISTANCE, ("w",), coords, distance_m=3.0, distance_tolerance_m=0.5),
    ]
    assert solver.solve(waypoint_problem(cons, (0.0, 0.0), CFG)) == []  # type: ignore[attr-defined]
    far = [_c(ConstraintType.DISTANCE, ("w",), {"w": (20.0, 0.0)})]
    assert solver.solve(waypoint_problem(far, (0.0, 0.0), CFG)) == []  # type: ignore[attr-defined]


@pytest.mark.parametrize("solver", SOLVERS, ids=lambda s: f"{s.name}")
def test_reachability_predicate_is_respected(solver: object) -> None:
    cons = _through_problem()

    def reachable(p: np.ndarray) -> np.ndarray:  # a wall: nothing beyond y = 0.2 is reachable
        return p[:, 1] <= 0.2

    sols = solver.solve(waypoint_problem(cons, (0.0, 0.0), CFG, reachable))  # type: ignore[attr-defined]
    assert sols and all(s.xy[1] <= 0.2 for s in sols)
    _check_solutions(cons, sols)
    assert (
        solver.solve(  # type: ignore[attr-defined]
            waypoint_problem(cons, (0.0, 0.0), CFG, lambda p: np.zeros(len(p), bool))
        )
        == []
    )


def test_a_thin_feasible_region_is_found_at_the_fine_resolution() -> None:
    # An annulus 6 cm wide (d = 2, dd = 0.03): thinner than the coarse lattice's 20 cm.
    cons = [
        _c(
            ConstraintType.DISTANCE,
            ("w",),
            {"w": (0.0, 0.0)},
            distance_m=2.0,
            distance_tolerance_m=0.03,
        )
    ]
    sols = RasterSolver().solve(waypoint_problem(cons, (0.0, 0.0), CFG))
    assert len(sols) == 3
    _check_solutions(cons, sols)


# Derandomized: the same 25 problems on every run. A random draw found the problem of the
# strict xfail below, which the coarse-to-fine search loses; it stays there until it is fixed.
@settings(max_examples=25, deadline=None, derandomize=True, database=None)
@given(
    st.floats(-3, 3),
    st.floats(-3, 3),
    st.floats(-math.pi, math.pi),
    st.floats(0.5, 3.0),
    st.sampled_from([1, 2, 3, 4]),
)
# A feasible strip thinner than the coarse spacing with one coarse point on it, the optimum
# two windows along the strip.
@example(2.75, 1.5, 2.75, 2.25, 3)
def test_random_problems_raster_solutions_are_valid(
    ox: float, oy: float, ref: float, d: float, n: int
) -> None:
    _check_random_problem(ox, oy, ref, d, n)


@pytest.mark.xfail(
    reason="coarse to fine keeps objective 2.28 where the exhaustive lattice finds 2.56 "
    "(the tolerance allows 2.39)",
    strict=True,
)
def test_coarse_to_fine_loses_against_the_exhaustive_lattice_here() -> None:
    _check_random_problem(2.625, 2.796875, -1.59375, 2.046875, 3)


def _check_random_problem(ox: float, oy: float, ref: float, d: float, n: int) -> None:
    coords = {"w": (0.0, 0.0), "o": (ox, oy)}
    pool = [
        _c(ConstraintType.ANGLE, ("w",), coords, ref, heading_offset_deg=0.0),
        _c(ConstraintType.DISTANCE, ("o",), coords, distance_m=d),
        _c(
            ConstraintType.ANGLE_DISTANCE,
            ("w",),
            coords,
            ref,
            heading_offset_deg=30.0,
            distance_m=d + 1,
        ),
        _c(ConstraintType.ANY, ("w",), coords),
    ][:n]
    problem = waypoint_problem(pool, (0.0, 0.0), CFG)
    sols = RasterSolver().solve(problem)
    exhaustive = RasterSolver(coarse_factor=1).solve(problem)
    assert bool(sols) == bool(exhaustive)
    if sols:
        _check_solutions(pool, sols)
        # Coarse-to-fine loses little against the exhaustive lattice search.
        assert sols[0].objective >= exhaustive[0].objective - 0.05 * (
            1 + abs(exhaustive[0].objective)
        )


def test_random_solver_is_feasible_but_not_the_maximiser() -> None:
    cons = _through_problem()
    best = RasterSolver().solve(waypoint_problem(cons, (0.0, 0.0), CFG))[0]
    draws = []
    for seed in range(8):
        sols = RandomFeasibleSolver().solve(waypoint_problem(cons, (0.0, 0.0), CFG, rng_seed=seed))
        _check_solutions(cons, sols, ordered=False)
        draws.append(sols[0])
    assert len({d.xy for d in draws}) > 4
    assert np.mean([d.objective for d in draws]) < best.objective - 0.5
    cfg = AgentConfig(ablation=Ablation.RANDOM_SOLVER)
    assert isinstance(make_waypoint_solver(cfg), RandomFeasibleSolver)


def test_solver_choice_and_bad_name() -> None:
    from gcvln.errors import ConfigError

    assert isinstance(make_waypoint_solver(AgentConfig().with_params(solver="slsqp")), SlsqpSolver)
    assert isinstance(
        make_waypoint_solver(AgentConfig().with_params(solver="raster")), RasterSolver
    )
    exhaustive = make_waypoint_solver(AgentConfig().with_params(solver_coarse_factor=1))
    assert isinstance(exhaustive, RasterSolver) and exhaustive.coarse_factor == 1
    with pytest.raises(ConfigError, match="not one of"):
        make_waypoint_solver(AgentConfig().with_params(solver="magic"))
    sols = solve_waypoint(
        _through_problem(), (0.0, 0.0), AgentConfig().with_params(max_solutions=2)
    )
    assert len(sols) == 2


# -- object nodes -------------------------------------------------------------------------

DOORS = [
    ObjectCandidate((2.0, 0.2), "door", 0.9, 3, "d1"),
    ObjectCandidate((4.0, -0.5), "door", 0.6, 2, "d2"),
    ObjectCandidate((-2.0, 0.0), "door", 0.99, 5, "behind"),
    ObjectCandidate((3.0, 0.0), "chair", 0.99, 5, "c1"),
    ObjectCandidate((12.0, 0.0), "door", 0.99, 5, "far"),
]


def _search() -> list[BoundConstraint]:
    return [_c(ConstraintType.ANGLE, ("w",), {"w": (0.0, 0.0)}, heading_offset_deg=0.0)]


def test_object_solutions_filter_by_label_constraint_and_range() -> None:
    sols = solve_object("door", _search(), DOORS, (0.0, 0.0), CFG, direction_rad=0.0)
    assert [s.candidate.instance_id for s in sols] == ["d2", "d1"]  # by score: c^a grows with r
    assert sols[0].score > sols[1].score
    for s in sols:
        assert _search()[0].min([s.xy])[0] >= 0


def test_object_ties_break_on_confidence_and_matcher_is_used() -> None:
    twins = [
        ObjectCandidate((2.0, 1.0), "sofa", 0.4, 1, "low"),
        ObjectCandidate((2.0, -1.0), "couch", 0.8, 1, "high"),
    ]
    any_ = [_c(ConstraintType.ANY, ("w",), {"w": (0.0, 0.0)})]
    assert [s.candidate.instance_id for s in solve_object("sofa", any_, twins, (0, 0), CFG)] == [
        "low"
    ]
    sols = solve_object("sofa", any_, twins, (0, 0), CFG, matcher=lambda a, b: True)
    assert [s.candidate.instance_id for s in sols] == ["high", "low"]


def test_ordinal_puts_the_nth_along_the_direction_first() -> None:
    doors = [ObjectCandidate((x, 0.0), "door", 0.5, 1, f"d{x:g}") for x in (3.0, 1.0, 5.0)]
    sols = solve_object("door", _search(), doors, (0.0, 0.0), CFG, direction_rad=0.0, ordinal=2)
    assert sols[0].candidate.instance_id == "d3"
    assert solve_object("door", _search(), doors, (0, 0), CFG, direction_rad=0.0, ordinal=4) == []
    # Counting starts behind the stage's start (the instruction counts from its beginning),
    # but the n-th must still satisfy the constraints to come first.
    behind = [ObjectCandidate((-1.0, 0.0), "door", 0.5, 1, "back"), *doors]
    sols = solve_object("door", _search(), behind, (0, 0), CFG, direction_rad=0.0, ordinal=2)
    assert sols[0].candidate.instance_id == "d1"
    sols = solve_object("door", _search(), behind, (0, 0), CFG, direction_rad=0.0, ordinal=1)
    assert "back" not in [s.candidate.instance_id for s in sols]
    assert sols[0].candidate.instance_id == "d5"  # no promotion: the usual order


def test_no_candidates_gives_no_solution() -> None:
    assert solve_object("globe", _search(), DOORS, (0.0, 0.0), CFG) == []
