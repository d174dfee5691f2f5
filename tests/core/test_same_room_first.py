"""The same-room ranking (solver.same_room_first): an instance in the room the stage entered
ranks before one elsewhere, even when the search starts in that room's doorway."""

from __future__ import annotations

import numpy as np

from gcvln.config import AgentConfig
from gcvln.geometry.grid import GridFrame
from gcvln.geometry.outline import Outline
from gcvln.graph import build_graph_constraint
from gcvln.solver import ObjectCandidate
from tests.core.helpers import GridView, graph, node_solver, stage

# Two 5 m x 5 m rooms side by side (x 0-5 the living room, x 5-10 the bedroom), walled round,
# with a 0.9 m doorway in the wall between them at y 2.3-3.2.
FRAME = GridFrame((-0.5, -0.5), 0.05, (120, 220))
DOORWAY_XY = (4.75, 2.75)  # the drive ended 0.25 m short of the bedroom


def _walls() -> np.ndarray:
    occ = np.zeros(FRAME.shape, dtype=bool)
    occ[:, :10] = occ[:, -10:] = occ[:10, :] = occ[-10:, :] = True  # the outer walls
    occ[:, 108:112] = True  # x 4.9-5.1
    occ[56:74, 108:112] = False  # the doorway, y 2.3-3.2
    return occ


def _candidate(xy: tuple[float, float], label: str, key: str) -> ObjectCandidate:
    return ObjectCandidate(xy, label, 0.9, 3, key, Outline(xy, (0.3, 0.3)))


OBJECTS = [
    _candidate((1.0, 4.4), "sofa", "sofa_1"),
    _candidate((8.5, 1.0), "bed", "bed_1"),
    _candidate((3.0, 0.6), "tv", "tv_living"),  # 2.3 m from the doorway
    _candidate((8.0, 4.4), "tv", "tv_bedroom"),  # 3.4 m from it
]


def _into_the_bedroom() -> dict[str, object]:
    return {
        "waypoint position": "unknown",
        "connected nodes": [
            {"node": "bedroom", "object position": "through", "room": True, "motion": "enter"}
        ],
    }


def _ranked(same_room_first: bool, searched_from: tuple[float, float]) -> list[str]:
    cfg = AgentConfig().with_params({"solver.same_room_first": same_room_first})
    k = build_graph_constraint(
        graph(_into_the_bedroom(), stage("unknown", ("tv", "near"))), cfg
    )
    view = GridView(FRAME, _walls(), OBJECTS)
    solver = node_solver(k, cfg, view)
    room_xy = solver._rooms("bedroom", (), (2.0, 2.0))
    assert room_xy, "the bedroom is a region of the map"
    coords = {"w0": (2.0, 2.0), "o1.1": room_xy[0], "w1": searched_from}
    here = solver._entered_room_xy(2, coords) or searched_from
    elsewhere = solver._elsewhere("tv", here)
    tvs = [o for o in OBJECTS if o.label == "tv"]
    if elsewhere is None:
        return [o.instance_id for o in sorted(tvs, key=lambda o: np.hypot(
            o.xy[0] - searched_from[0], o.xy[1] - searched_from[1]))]  # fmt: skip
    return [o.instance_id for o in sorted(tvs, key=lambda o: elsewhere(o.xy))]


def test_the_room_entered_ranks_its_own_instance_first_from_its_doorway() -> None:
    """The drive into the bedroom ended in its doorway: the bedroom's TV still ranks first."""
    assert _ranked(True, DOORWAY_XY)[0] == "tv_bedroom"
    assert _ranked(True, (7.5, 2.75))[0] == "tv_bedroom"
    # Without the rule the nearer TV, the living room's, comes first.
    assert _ranked(False, DOORWAY_XY)[0] == "tv_living"


def test_the_entered_room_is_read_off_the_room_node_not_the_search_start() -> None:
    cfg = AgentConfig()
    k = build_graph_constraint(
        graph(_into_the_bedroom(), stage("unknown", ("tv", "near"))), cfg
    )
    solver = node_solver(k, cfg, GridView(FRAME, _walls(), OBJECTS))
    coords = {"w0": (2.0, 2.0), "o1.1": (7.5, 2.5), "w1": DOORWAY_XY}
    assert solver._entered_room_xy(2, coords) == (7.5, 2.5)
    # A stage that enters no room: the search's own start decides.
    k2 = build_graph_constraint(
        graph(stage("left", ("sofa", "near")), stage("unknown", ("tv", "near"))), cfg
    )
    solver2 = node_solver(k2, cfg, GridView(FRAME, _walls(), OBJECTS))
    assert solver2._entered_room_xy(2, {"w0": (2.0, 2.0), "o1.1": (1.0, 4.4)}) is None
