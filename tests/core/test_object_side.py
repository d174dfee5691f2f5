"""A stop at an object's own front or foot (gcvln.solver.object_side and the decomposer's
"side"): the face opposite the one against a wall, read off the map."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gcvln.config import AgentConfig
from gcvln.errors import InstructionError
from gcvln.geometry.grid import GridFrame
from gcvln.geometry.outline import Outline
from gcvln.graph import Constraint, ConstraintType, EdgeRole
from gcvln.instruction import RuleDecomposer
from gcvln.instruction.graph import InstructionGraph, ObjectSide
from gcvln.solver import solve_waypoint
from gcvln.solver.object_side import add_side_terms, side_face

# A 6 x 4 m room; a cabinet 1 x 0.45 m with its back to the
# north wall (y = 4), and the robot coming from the east.
CABINET = Outline((3.0, 3.775), (0.5, 0.225), 0.0)
BED = Outline((3.0, 3.0), (1.0, 0.7), math.pi / 2)  # headboard against the north wall
ORIGIN = (5.3, 3.3)


def _room(objects: tuple[Outline, ...]) -> tuple[GridFrame, np.ndarray, np.ndarray]:
    """The room's map: walls 0.15 m thick round it, unseen space beyond them."""
    frame = GridFrame((-0.5, -0.5), 0.05, (100, 140))
    xs, ys = frame.cell_centres()
    inside = (xs > 0.0) & (xs < 6.0) & (ys > 0.0) & (ys < 4.0)
    walls = (xs > -0.15) & (xs < 6.15) & (ys > -0.15) & (ys < 4.15) & ~inside
    pts = np.stack([xs.ravel(), ys.ravel()], 1)
    occupied = walls.copy()
    for o in objects:
        occupied |= (o.rectangle_distance(pts) <= 0.0).reshape(occupied.shape)
    return frame, occupied, ~(inside | walls)


def _decompose(text: str) -> list[dict[str, object]]:
    graph = RuleDecomposer().decompose(text).to_json()
    return [node for stage in graph.values() for node in stage["connected nodes"]]


@pytest.mark.parametrize(
    ("text", "side"),
    [
        ("Make your way to the hall, stand in front of the cabinet.", "front"),
        ("Walk to the bedroom, wait at the foot of the single bed.", "foot"),
        ("Stop right in front of the TV.", "front"),
        ("Go through the door in front of you and stop next to the sofa.", None),
        ("Walk into the kitchen and stop by the fridge.", None),
    ],
)
def test_the_decomposer_names_the_side(text: str, side: str | None) -> None:
    sides = [n.get("side") for n in _decompose(text)]
    assert sides[-1] == side
    assert all(s is None for s in sides[:-1])


def test_side_in_the_json_graph() -> None:
    stage = {"waypoint position": "unknown", "connected nodes": [
        {"node": "tv", "object position": "near", "side": "front"}]}  # fmt: skip
    graph = InstructionGraph.from_json({"stage 1": stage})
    assert graph.stages[0].nodes[0].side is ObjectSide.FRONT
    assert graph.to_json()["stage 1"]["connected nodes"][0]["side"] == "front"
    stage["connected nodes"][0]["side"] = "top"
    with pytest.raises(InstructionError, match="side"):
        InstructionGraph.from_json({"stage 1": stage})


def test_the_front_is_opposite_the_wall() -> None:
    frame, occupied, unknown = _room((CABINET,))
    face = side_face(CABINET, ObjectSide.FRONT, frame, occupied, unknown)
    assert face is not None
    assert face.normal == pytest.approx((0.0, -1.0), abs=1e-9)
    # Out in the open (no wall near any face) nothing tells the front.
    free = Outline((3.0, 2.0), (0.5, 0.225), 0.0)
    frame, occupied, unknown = _room((free,))
    assert side_face(free, ObjectSide.FRONT, frame, occupied, unknown) is None


def test_a_bed_foot_is_the_end_away_from_the_wall() -> None:
    frame, occupied, unknown = _room((BED,))
    face = side_face(BED, ObjectSide.FOOT, frame, occupied, unknown)
    assert face is not None
    assert face.normal == pytest.approx((0.0, -1.0), abs=1e-9)


@pytest.mark.parametrize("on", [True, False])
def test_a_stop_in_front_of_the_cabinet_stands_before_its_front(on: bool) -> None:
    frame, occupied, unknown = _room((CABINET,))
    spec = Constraint(
        ConstraintType.DISTANCE, "w1", ("o1.1", "w0"), 1, EdgeRole.OBJECT,
        distance_m=0.6, distance_tolerance_m=0.6, from_outline=True,
        side=ObjectSide.FRONT if on else None,
    )  # fmt: skip
    bound = (spec.bind({"o1.1": CABINET.centre, "w0": ORIGIN}, math.pi, {"o1.1": CABINET}),)
    bound = add_side_terms(bound, {"o1.1": CABINET}, frame, occupied, unknown)
    clear = ~occupied

    def reachable(points: np.ndarray) -> np.ndarray:
        return np.asarray(frame.sample(clear, points, False), dtype=bool)

    x, y = solve_waypoint(bound, ORIGIN, AgentConfig(), reachable)[0].xy
    if on:
        assert y < 3.55 and abs(x - 3.0) <= 0.75  # south of the front face, before it
    else:
        assert x > 3.5  # the plain near: the cabinet's east end, nearest the robot
