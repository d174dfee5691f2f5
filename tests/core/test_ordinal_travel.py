"""Ordinals counted along the direction of travel, on the named side, ahead of where it began."""

from __future__ import annotations

import math

from gcvln.config import AgentConfig
from gcvln.graph import Constraint, ConstraintType, EdgeRole, build_graph_constraint
from gcvln.instruction.graph import InstructionGraph
from gcvln.solver import ObjectCandidate, solve_object

CFG = AgentConfig()
RIGHT = -math.pi / 2


def _any(origin: tuple[float, float]) -> list:
    spec = Constraint(ConstraintType.ANY, "door", ("w",), 2, EdgeRole.WAYPOINT)
    return [spec.bind({"w": origin}, 0.0)]


# A hallway along +x: doors on the right (y < 0) and on the left (y > 0) of the walk.
HALL = [ObjectCandidate((x, -0.75), "door", 0.9, 1, f"r{x:g}") for x in (2.5, 6.8, 11.1)] + [
    ObjectCandidate((x, 0.75), "door", 0.9, 1, f"l{x:g}") for x in (1.4, 5.2)
]


def _nth(n: int, count_from: tuple[float, float] | None, **kw: object) -> str | None:
    origin = (6.0, 0.0)  # the stage starts past the first right-hand door
    sols = solve_object(
        "door", _any(origin), HALL, origin, CFG, direction_rad=RIGHT, ordinal=n,
        travel_rad=0.0, count_from_xy=count_from, **kw,  # type: ignore[arg-type]
    )  # fmt: skip
    return None if not sols else str(sols[0].candidate.instance_id)


def test_second_door_on_the_right_counts_right_hand_doors_along_the_walk() -> None:
    assert _nth(1, (0.0, 0.0)) == "r2.5"
    assert _nth(2, (0.0, 0.0)) == "r6.8"
    # Counting starts where the walk began: a door behind it is not counted.
    assert _nth(1, (4.0, 0.0)) == "r6.8"


def test_left_side_and_too_few_doors() -> None:
    origin = (6.0, 0.0)
    sols = solve_object(
        "door", _any(origin), HALL, origin, CFG, direction_rad=math.pi / 2, ordinal=2,
        travel_rad=0.0, count_from_xy=(0.0, 0.0),
    )  # fmt: skip
    assert sols[0].candidate.instance_id == "l5.2"
    assert _nth(4, (0.0, 0.0)) is None  # three right-hand doors seen: no fourth yet


def test_unknown_direction_ranks_by_the_direction_of_travel() -> None:
    desks = [
        ObjectCandidate((-1.0, -5.0), "desk", 0.9, 1, "behind"),
        ObjectCandidate((-1.0, 2.5), "desk", 0.5, 1, "ahead"),
    ]
    origin = (0.0, 0.0)
    sols = solve_object(
        "desk", _any(origin), desks, origin, CFG, direction_rad=None, travel_rad=math.pi / 2
    )
    assert [s.candidate.instance_id for s in sols] == ["ahead", "behind"]
    sols = solve_object("desk", _any(origin), desks, origin, CFG, direction_rad=None)
    assert sols[0].candidate.instance_id == "behind"  # no travel given: confidence decides


def test_reference_segment_start_is_where_the_last_move_began() -> None:
    graph = InstructionGraph.from_json(
        {
            "stage 1": {"waypoint position": "front", "connected nodes": []},
            "stage 2": {"waypoint position": "unknown", "connected nodes": []},
            "stage 3": {"waypoint position": "right", "connected nodes": []},
        }
    )
    k = build_graph_constraint(graph, CFG)
    coords = {"w0": (0.0, 0.0), "w1": (4.0, 0.0), "w2": (4.0, 0.0)}
    assert k.reference_segment_start(1, coords) == (0.0, 0.0)
    assert k.reference_segment_start(2, coords) == (0.0, 0.0)
    # w1 -> w2 did not move: the travel into stage 3 is still w0 -> w1.
    assert k.reference_segment_start(3, coords) == (0.0, 0.0)
    coords["w2"] = (4.0, 3.0)
    assert k.reference_segment_start(3, coords) == (4.0, 0.0)
