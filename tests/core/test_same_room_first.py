"""The same-room ranking (solver.same_room_first): an instance in the room the stage entered
ranks before one elsewhere (a plant in each room here), even when the search starts in that
room's doorway."""

from __future__ import annotations

from typing import Any

import numpy as np

from gcvln.config import AgentConfig
from gcvln.geometry.grid import GridFrame
from gcvln.geometry.outline import Outline
from gcvln.graph import build_graph_constraint
from gcvln.solver import ObjectCandidate
from gcvln.solver.objects import ObjectSolution
from tests.core.helpers import GridView, graph, node_solver, stage

# Two 5 m x 5 m rooms side by side (x 0-5 the living room, x 5-10 the bedroom), walled round,
# with a 0.9 m doorway in the wall between them at y 2.3-3.2.
FRAME = GridFrame((-0.5, -0.5), 0.05, (120, 220))
START_XY = (4.5, 4.6)  # the robot walked south to the doorway: the living room's plant is ahead
DOORWAY_XY = (4.75, 2.75)  # the drive into the bedroom ended 0.25 m short of it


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
    _candidate((3.0, 0.6), "plant", "plant_living"),  # 2.4 m from the doorway
    _candidate((8.0, 4.4), "plant", "plant_bedroom"),  # 3.6 m from it
]


def _room(name: str, motion: str) -> dict[str, Any]:
    return {"node": name, "object position": "through", "room": True, "motion": motion}


def _first_plant(rooms_of_stage_1: list[dict[str, Any]], **params: Any) -> str:
    """The plant the tree tries first for stage 2 ("... then stop next to the plant"), searched
    from the doorway, with stage 1's rooms solved where the map puts them."""
    cfg = AgentConfig().with_params(params)
    first = {"waypoint position": "unknown", "connected nodes": rooms_of_stage_1}
    k = build_graph_constraint(graph(first, stage("unknown", ("plant", "near"))), cfg)
    solver = node_solver(k, cfg, GridView(FRAME, _walls(), OBJECTS))
    coords = {"w0": START_XY}
    for n in (n for n in k.nodes if n.stage == 1 and n.ref is not None):
        located = solver._rooms(n.ref.name, (), START_XY, n.ref.motion)
        coords[n.name] = located[0] if located else START_XY
    coords["w1"] = DOORWAY_XY
    plant = next(n.name for n in k.nodes if n.stage == 2 and n.ref is not None)
    got = solver._object(plant, 3, coords, DOORWAY_XY, DOORWAY_XY, ())
    best = got.solutions[0]
    assert isinstance(best, ObjectSolution)
    return best.candidate.instance_id


def test_the_room_entered_ranks_its_own_instance_first_from_its_doorway() -> None:
    """The drive into the bedroom ended in its doorway, on the living room's side: the
    bedroom's plant ranks first; without the rule the one ahead, the living room's."""
    into_bedroom = [_room("bedroom", "enter")]
    assert _first_plant(into_bedroom) == "plant_bedroom"
    assert _first_plant(into_bedroom, **{"solver.same_room_first": False}) == "plant_living"


def test_of_two_rooms_the_last_one_entered_counts() -> None:
    """ "Go through the bedroom into the living room, then stop next to the plant": the
    living room's plant, though the bedroom was named first."""
    rooms = [_room("bedroom", "enter"), _room("living room", "enter")]
    assert _first_plant(rooms) == "plant_living"
