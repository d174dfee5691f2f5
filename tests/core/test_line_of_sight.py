"""Objects in sight of the waypoints they place, candidates ranked by sight, and the search range
measured to an outline (gcvln.solver.line_of_sight, gcvln.solver.objects)."""

from __future__ import annotations

import numpy as np
import pytest

from gcvln.config import AgentConfig
from gcvln.geometry.grid import GridFrame
from gcvln.geometry.outline import Outline
from gcvln.graph import build_graph_constraint
from gcvln.solver import ClearanceField, ObjectCandidate, solve_object
from gcvln.solver.line_of_sight import SightTerm, add_line_of_sight
from tests.core.helpers import GridView, graph, node_solver, stage

# A 6 m x 6 m map (origin -3, -3) with a wall along x = 0 from y = -3 to y = 1.5; above it the
# two sides connect.
FRAME = GridFrame((-3.0, -3.0), 0.05, (120, 120))


def _wall_field() -> ClearanceField:
    occ = np.zeros(FRAME.shape, dtype=bool)
    occ[:90, 59:61] = True  # x in [-0.05, 0.05), y < 1.5
    return ClearanceField.from_obstacles(FRAME, occ)


STAIRS = Outline((-0.6, -1.0), (0.3, 0.2))  # left of the wall, 0.25 m from it


def test_sight_term_sees_past_the_object_but_not_through_the_wall() -> None:
    term = SightTerm(_wall_field(), STAIRS.centre, STAIRS)
    pts = np.array([[-1.0, 0.5], [1.0, -1.0], [0.2, 2.9], [-0.6, 9.0], [0.5, 2.5]])
    assert term.evaluate(pts) == pytest.approx([0.0, -1.0, 0.0, 0.0, -1.0])
    assert term.slack(pts, 0.1) == pytest.approx(np.ones(5))
    assert term.bounds() is None
    # The object's own cells do not hide it: an obstacle within skip_m of its outline is skipped.
    occ = np.zeros(FRAME.shape, dtype=bool)
    cells = FRAME.to_cell(np.array([[-0.6, -1.0], [-0.25, -1.0]]))
    occ[cells[:, 0], cells[:, 1]] = True
    own = SightTerm(ClearanceField.from_obstacles(FRAME, occ), STAIRS.centre, STAIRS)
    assert own.evaluate(np.array([[-2.5, -1.0]]))[0] == 0.0
    assert own.evaluate(np.array([[-2.5, -1.2]]))[0] == 0.0
    # Beyond skip_m it does: (-0.1, -1) is 0.2 m out.
    occ[tuple(FRAME.to_cell(np.array([-0.1, -1.0])))] = True
    near = SightTerm(ClearanceField.from_obstacles(FRAME, occ), STAIRS.centre, STAIRS)
    assert near.evaluate(np.array([[-0.05, -1.0]]))[0] == -1.0


def test_near_waypoint_stays_on_the_objects_side_of_a_wall() -> None:
    """ "Stop by the stairs" from the far side of a wall: the plain type 5 ring takes the point
    1 m from the stairs through the wall; with sight the stop is on the stairs' side."""
    cfg = AgentConfig()
    k = build_graph_constraint(graph(stage("unknown", ("stairs", "near"))), cfg)
    field = _wall_field()
    coords = {"w0": (1.5, -1.0), "o1.1": STAIRS.centre}
    occupied = np.zeros(FRAME.shape, dtype=bool)
    occupied[:90, 59:61] = True  # the wall of _wall_field
    view = GridView(FRAME, occupied)

    def solve(los: bool) -> tuple[float, float]:
        c = AgentConfig().with_params(object_line_of_sight=los)
        solver = node_solver(k, c, view, radius_m=0.2)
        bound = solver.bind_waypoint("w1", coords, {"o1.1": STAIRS})
        got = solver.p1(bound, coords["w0"], 2, False, coords["w0"])
        assert got
        return got[0].xy

    assert solve(False)[0] > 0.0  # through the wall
    x, y = solve(True)
    assert x < 0.0
    bound = add_line_of_sight(k, k.bind("w1", coords, 0.0), coords, field, {"o1.1": STAIRS})
    assert bound[-1].min(np.array([[x, y]]))[0] >= 0.0
    assert bound[-1].min(np.array([[0.6, -1.0]]))[0] < 0.0
    # No field: unchanged.
    assert add_line_of_sight(k, k.bind("w1", coords, 0.0), coords, None) == k.bind(
        "w1", coords, 0.0
    )


def test_rooms_and_type4_constraints_get_no_sight_term() -> None:
    cfg = AgentConfig()
    first = stage("front", ("kitchen", "through"))
    first["connected nodes"][0]["room"] = True
    k = build_graph_constraint(graph(first, stage("left", ("chair", "left"))), cfg)
    coords = {"w0": (0.0, 0.0), "o1.1": (3.0, 0.0)}
    bound = k.bind("w1", coords, 0.0)
    with_sight = add_line_of_sight(k, bound, coords, _wall_field())
    assert [len(c.terms) for c in with_sight] == [len(c.terms) for c in bound]


def test_a_candidate_in_sight_ranks_before_one_behind_a_wall() -> None:
    cfg = AgentConfig()
    field = _wall_field()
    beds = [
        ObjectCandidate(xy, "bed", 1.0, 1, name, Outline(xy, (0.3, 0.3)))
        for xy, name in [((1.2, -1.0), "beyond_wall"), ((-2.0, -1.0), "this_room")]
    ]
    origin = (-0.6, -1.0)
    # Heading +x: the bed beyond the wall agrees with the direction, the other does not.
    plain = solve_object("bed", [], beds, origin, cfg, direction_rad=0.0)
    assert [s.candidate.instance_id for s in plain] == ["beyond_wall", "this_room"]
    seen = solve_object("bed", [], beds, origin, cfg, direction_rad=0.0, sight=field)
    assert [s.candidate.instance_id for s in seen] == ["this_room", "beyond_wall"]


def test_search_range_reaches_a_rooms_near_side() -> None:
    cfg = AgentConfig()  # r_max 6 m
    centre = (7.5, 0.0)
    room = Outline(centre, (1.5, 1.5))  # its near side 6 m off, its rounded edge 6.0 m too
    bare = ObjectCandidate(centre, "bathroom")
    outlined = ObjectCandidate(centre, "bathroom", outline=room)
    assert solve_object("bathroom", [], [bare], (0.0, 0.0), cfg) == []
    assert len(solve_object("bathroom", [], [outlined], (0.0, 0.0), cfg)) == 1
    far = ObjectCandidate((12.0, 0.0), "bathroom", outline=Outline((12.0, 0.0), (1.5, 1.5)))
    assert solve_object("bathroom", [], [far], (0.0, 0.0), cfg) == []


def test_rectangle_distance_has_square_corners() -> None:
    o = Outline((0.0, 0.0), (1.0, 0.4))
    pts = np.array([[1.3, 0.8], [0.0, 0.9], [0.5, 0.1], [-1.5, 0.0]])
    assert o.rectangle_distance(pts) == pytest.approx([0.5, 0.5, 0.0, 0.5])
    assert o.distance(pts[:1])[0] > o.rectangle_distance(pts[:1])[0]
