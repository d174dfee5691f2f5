"""Frontiers while a room is sought (rooms.frontier_other_room_penalty): a frontier in a region
whose markers say another room type ranks after one in a region nothing names yet."""

from __future__ import annotations

from typing import Any

import numpy as np

from gcvln.config import AgentConfig
from gcvln.geometry.grid import GridFrame
from gcvln.geometry.outline import Outline
from gcvln.graph import build_graph_constraint
from gcvln.mapping.occupancy import OccupancyGrid
from gcvln.solver import ObjectCandidate
from tests.core.helpers import GridView, graph, node_solver

# A 10 m x 3 m hall (y 0-3) with two rooms north of it (x 0-4.9 and 5.1-10, from y 3.2 to the
# map's edge), each through a 0.9 m doorway; the robot stands in the hall facing east (+x),
# and has seen the first 1.8 m of each room (y 3.2-5): the rest is unknown. A toilet stands in
# the east room.
FRAME = GridFrame((-0.5, -0.5), 0.05, (180, 220))
ROBOT_XY = (5.0, 1.5)
EAST_DOORWAY_X = (7.0, 7.9)
WEST_DOORWAY_X = (2.0, 2.9)


def _cells(lo_m: float, hi_m: float) -> slice:
    return slice(round((lo_m + 0.5) / 0.05), round((hi_m + 0.5) / 0.05))


def _walls() -> np.ndarray:
    occ = np.zeros(FRAME.shape, dtype=bool)
    occ[:10, :] = True  # south wall, y < 0
    occ[:, :10] = occ[:, -10:] = True  # west and east walls
    occ[_cells(3.0, 3.2), :] = True  # the wall between the hall and the rooms
    for lo, hi in (EAST_DOORWAY_X, WEST_DOORWAY_X):
        occ[_cells(3.0, 3.2), _cells(lo, hi)] = False
    occ[_cells(3.0, 8.5), _cells(4.9, 5.1)] = True  # the wall between the two rooms
    return occ


def _seen() -> np.ndarray:
    seen = np.zeros(FRAME.shape, dtype=bool)
    seen[: _cells(0.0, 5.0).stop, :] = True
    return seen


def _object(xy: tuple[float, float], label: str) -> ObjectCandidate:
    return ObjectCandidate(xy, label, 0.9, 3, f"{label}_1", Outline(xy, (0.4, 0.6)))


TOILET = [_object((8.5, 4.0), "toilet")]


def _first_frontier(
    room_name: str,
    objects: list[ObjectCandidate] = TOILET,
    robot_xy: tuple[float, float] = ROBOT_XY,
    **params: Any,
) -> tuple[float, float]:
    """The first frontier the room node of "go into the ROOM_NAME" explores toward, solved
    from robot_xy (the stage's start) with `objects` on the map."""
    cfg = AgentConfig().with_params(params)
    room = {"node": room_name, "object position": "through", "room": True, "motion": "enter"}
    k = build_graph_constraint(
        graph({"waypoint position": "front", "connected nodes": [room]}), cfg
    )
    view = GridView(FRAME, _walls(), objects, fully_known=False)
    view.grid = OccupancyGrid.from_masks(FRAME, _walls(), explored=_seen())
    solver = node_solver(k, cfg, view)
    node = next(n.name for n in k.nodes if n.ref is not None)
    got = solver._object(node, 1, {"w0": robot_xy}, robot_xy, robot_xy, ())
    assert got.frontiers, got
    return got.frontiers[0]


def test_a_frontier_in_a_room_marked_as_another_type_ranks_after_an_unmarked_one() -> None:
    """Ahead (east) is the room with the toilet: the bedroom is sought in the west room first;
    without the rule the stage's direction leads into the bathroom."""
    x, y = _first_frontier("bedroom")
    assert x < 4.9 and y > 3.2, (x, y)
    x_off, y_off = _first_frontier("bedroom", **{"rooms.frontier_other_room_penalty": 0.0})
    assert x_off > 5.1 and y_off > 3.2, (x_off, y_off)


def test_the_sought_rooms_own_markers_are_no_reason_to_rank_lower() -> None:
    """Sought as the bathroom (its own marker), the east room ahead stays first."""
    x, _ = _first_frontier("bathroom")
    assert x > 5.1


def test_markers_that_weigh_less_than_a_defining_one_are_no_reason_either() -> None:
    """A counter and a sink (0.6 + 0.3 for the kitchen) do not yet make the east room a
    kitchen: it stays first for the bedroom."""
    kitchen_hints = [_object((8.5, 4.0), "counter"), _object((6.0, 4.0), "sink")]
    x, _ = _first_frontier("bedroom", kitchen_hints)
    assert x > 5.1


def test_the_room_the_robot_stands_in_keeps_its_frontiers() -> None:
    """Standing in the bathroom, its own frontier (ahead) is the way on and stays first; the
    west room's is behind the robot."""
    x, y = _first_frontier("bedroom", robot_xy=(7.5, 3.7))
    assert x > 5.1 and y > 4.5, (x, y)
