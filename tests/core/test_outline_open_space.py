"""Near measured from an object's outline, the open-space preference of the last waypoint, and
re-placing a waypoint branch (gcvln.geometry.outline, gcvln.solver.open_space, tree)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gcvln.config import AgentConfig
from gcvln.errors import GcvlnError
from gcvln.geometry.grid import GridFrame
from gcvln.geometry.outline import ROUNDED_FRACTION, Outline, fit_outline
from gcvln.graph import Constraint, ConstraintType, EdgeRole
from gcvln.graph.terms import DistanceTerm
from gcvln.solver import ClearanceField, OpenSpaceTerm, solve_waypoint
from gcvln.tree import NavigationTree

SOFA = Outline((0.0, 0.0), (1.0, 0.4), 0.0)  # 2 m along x, 0.8 m deep


def test_outline_distance_against_hand_values() -> None:
    half_segment = (1.0 - 0.4) * ROUNDED_FRACTION
    pts = np.array([[0.0, 1.4], [0.0, -0.9], [2.0, 0.0], [0.0, 0.0], [0.2, 0.3]])
    expected = [1.0, 0.5, 2.0 - half_segment - 0.4, 0.0, 0.0]
    assert SOFA.distance(pts) == pytest.approx(expected, abs=1e-9)
    # The middle of the long side is nearer than a point as far out from a corner.
    corner = np.array([[1.0 + 0.5 / math.sqrt(2), 0.4 + 0.5 / math.sqrt(2)]])
    assert SOFA.distance(corner)[0] > SOFA.distance(np.array([[0.0, 0.9]]))[0]


def test_outline_distance_is_rotation_invariant_and_nearest_agrees() -> None:
    rng = np.random.default_rng(3)
    yaw = 0.7
    turned = Outline((1.0, -2.0), (1.0, 0.4), yaw)
    local = rng.uniform(-3.0, 3.0, size=(300, 2))
    c, s = math.cos(yaw), math.sin(yaw)
    world = np.stack([c * local[:, 0] - s * local[:, 1], s * local[:, 0] + c * local[:, 1]], 1)
    world += np.array([1.0, -2.0])
    assert turned.distance(world) == pytest.approx(SOFA.distance(local), abs=1e-9)
    for p, d in zip(world[:50], turned.distance(world[:50]), strict=True):
        assert math.dist(p, turned.nearest(p)) == pytest.approx(d, abs=1e-9)


def test_fit_outline_recovers_a_turned_rectangle() -> None:
    yaw = math.radians(30.0)
    u, w = np.meshgrid(np.linspace(-0.9, 0.9, 19), np.linspace(-0.3, 0.3, 7))
    c, s = math.cos(yaw), math.sin(yaw)
    pts = np.stack([2 + c * u.ravel() - s * w.ravel(), 1 + s * u.ravel() + c * w.ravel()], 1)
    got = fit_outline(pts)
    assert got is not None
    assert got.centre == pytest.approx((2.0, 1.0), abs=1e-6)
    assert got.half_size_m == pytest.approx((0.9, 0.3), abs=1e-6)
    assert math.cos(2 * (got.yaw_rad - yaw)) == pytest.approx(1.0, abs=1e-6)
    assert fit_outline(np.zeros((0, 2))) is None


def test_type5_from_outline_measures_from_the_edge() -> None:
    spec = Constraint(
        ConstraintType.DISTANCE, "w1", ("o1.1", "w0"), 1, EdgeRole.OBJECT,
        distance_m=0.75, distance_tolerance_m=1.5, from_outline=True,
    )  # fmt: skip
    coords = {"o1.1": (0.0, 0.0), "w0": (0.0, 5.0)}
    with_outline = spec.bind(coords, 0.0, {"o1.1": SOFA})
    term = with_outline.terms[0]
    assert isinstance(term, DistanceTerm) and term.outline == SOFA
    # 0.75 m in front of the long side: the term's maximum dd^2.
    assert with_outline.sum(np.array([[0.0, 1.15]]))[0] == pytest.approx(1.5**2)
    # Without an outline it is the paper's centre distance.
    plain = spec.bind(coords, 0.0)
    assert plain.sum(np.array([[0.0, 0.75]]))[0] == pytest.approx(1.5**2)


def _room_with_wall() -> tuple[GridFrame, np.ndarray]:
    frame = GridFrame((0.0, 0.0), 0.05, (80, 80))  # 4 m x 4 m
    occ = np.zeros((80, 80), dtype=bool)
    occ[:, 70:] = True  # a wall along x >= 3.5
    return frame, occ


def test_clearance_field_and_open_space_term() -> None:
    frame, occ = _room_with_wall()
    field = ClearanceField.from_obstacles(frame, occ)
    got = field(np.array([[3.0, 2.0], [1.0, 2.0], [10.0, 10.0]]))
    assert got[0] == pytest.approx(0.525, abs=0.051)
    assert got[1] == pytest.approx(2.525, abs=0.051)
    assert got[2] == 0.0  # off the map: no evidence of open space
    term = OpenSpaceTerm(field, 0.3, 0.75)
    values = term.evaluate(np.array([[3.0, 2.0], [1.0, 2.0]]))
    assert values == pytest.approx([0.3 * 0.525, 0.3 * 0.75], abs=0.02)
    assert np.all(term.slack(np.zeros((3, 2)), 0.1) >= 0.3 * 0.1)


def test_last_waypoint_prefers_open_space_beside_an_object() -> None:
    """A bookshelf against the wall: with the open-space term the stop is in front of it, not
    squeezed between its end and the wall corner."""
    frame, occ = _room_with_wall()
    shelf = Outline((3.3, 2.0), (0.45, 0.175), math.pi / 2)
    spec = Constraint(
        ConstraintType.DISTANCE, "w1", ("o1.1", "w0"), 1, EdgeRole.OBJECT,
        distance_m=1.0, distance_tolerance_m=1.5,
    )  # fmt: skip
    bound = (spec.bind({"o1.1": shelf.centre, "w0": (3.0, 0.3)}, 0.0),)
    blocked = occ.copy()
    rows, cols = np.nonzero(np.ones_like(occ))
    xy = frame.to_xy(np.stack([rows, cols], 1))
    blocked[rows, cols] |= shelf.distance(xy) < 0.35
    inflated = ClearanceField.from_obstacles(frame, blocked)

    def reachable(points: np.ndarray) -> np.ndarray:
        return inflated(points) > 0.35

    # A bare tie-break toward the shorter drive: the two stops are 1 m apart in drive length.
    cfg = AgentConfig().with_params(tie_break_per_m=0.01)
    plain = solve_waypoint(bound, (3.0, 0.3), cfg, reachable)
    open_space = solve_waypoint(bound, (3.0, 0.3), cfg, reachable, clearance=inflated)
    assert plain and open_space
    # The shelf's face is at x = 3.125, facing -x into the room; the wall is at x = 3.5.
    assert open_space[0].xy[0] <= 2.4  # in front of the shelf, a robot's width off its face
    assert plain[0].xy[0] > 2.6  # the plain objective takes the nearer ring point beside it
    clear = inflated(np.array([open_space[0].xy, plain[0].xy]))
    assert clear[0] > clear[1] + 0.1


def test_move_current_re_places_a_waypoint_branch() -> None:
    order = ["w0", "w1", "w2"]
    tree = NavigationTree(order, lambda n: n.startswith("w"), (0.0, 0.0), AgentConfig())
    tree.add_solutions(1, [(5.0, 0.0), (4.0, 1.0)])
    tree.next_target()
    tree.move_current((3.0, 0.0), "out of reach")
    assert tree.path_coords()["w1"] == (3.0, 0.0)
    assert tree.events[-1].kind == "moved"
    tree.add_solutions(2, [(6.0, 0.0)])
    with pytest.raises(GcvlnError):
        tree.move_current((2.0, 0.0), "too late: w2 was solved from it")


def test_inside_box_term_is_feasibility_only() -> None:
    from gcvln.graph.terms import InsideBoxTerm

    term = InsideBoxTerm((0.0, 4.0, 0.0, 2.0))
    values = term.evaluate(np.array([[1.0, 1.0], [3.9, 1.9], [4.5, 1.0], [1.0, -0.25]]))
    assert values == pytest.approx([0.0, 0.0, -0.5, -0.25])
    assert term.gradient(np.array([4.5, 1.0])) == pytest.approx([-1.0, 0.0])
    assert term.gradient(np.array([1.0, 1.0])) == pytest.approx([0.0, 0.0])
    assert term.bounds() == (0.0, 4.0, 0.0, 2.0)
