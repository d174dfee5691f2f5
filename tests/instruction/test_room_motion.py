"""Rooms gone into or out of: the decomposer's `motion` and the graph's JSON key."""

from __future__ import annotations

import pytest

from gcvln.errors import InstructionError
from gcvln.instruction import RuleDecomposer
from gcvln.instruction.graph import InstructionGraph, RoomMotion

D = RuleDecomposer()


def motions(text: str) -> list[tuple[str, RoomMotion | None]]:
    return [(n.name, n.motion) for s in D.decompose(text).stages for n in s.nodes if n.room]


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("Exit the study and turn right.", [("study", RoomMotion.LEAVE)]),
        ("Leave the kitchen, then stop by the plant.", [("kitchen", RoomMotion.LEAVE)]),
        ("Get out of the bathroom and stop.", [("bathroom", RoomMotion.LEAVE)]),
        ("Walk into the bedroom and stop by the bed.", [("bedroom", RoomMotion.ENTER)]),
        ("Go to the kitchen, then stand by the table.", [("kitchen", RoomMotion.ENTER)]),
        ("Enter the office and wait.", [("office", RoomMotion.ENTER)]),
        ("Walk through the foyer and stop.", [("foyer", None)]),
        (
            "Leave the foyer into the bedroom.",
            [("foyer", RoomMotion.LEAVE), ("bedroom", RoomMotion.ENTER)],
        ),
        (
            "Exit the study out into the corridor.",
            [("study", RoomMotion.LEAVE), ("corridor", RoomMotion.ENTER)],
        ),
    ],
)
def test_the_words_say_whether_a_room_is_entered_or_left(
    text: str, expected: list[tuple[str, RoomMotion | None]]
) -> None:
    assert motions(text) == expected


def test_an_object_has_no_motion() -> None:
    stages = D.decompose("Walk into the bedroom and stop by the bed.").stages
    assert all(n.motion is None for s in stages for n in s.nodes if not n.room)


def test_motion_round_trips_through_json_and_a_bad_one_is_refused() -> None:
    graph = D.decompose("Exit the study, then walk into the kitchen.")
    again = InstructionGraph.from_json(graph.to_json())
    assert again == graph
    bad = graph.to_json()
    first = next(iter(bad.values()))
    first["connected nodes"][0]["motion"] = "sideways"
    with pytest.raises(InstructionError, match="motion"):
        InstructionGraph.from_json(bad)
