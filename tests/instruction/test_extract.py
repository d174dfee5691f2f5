"""JSON extraction from LLM replies, and the paper's alternative key spellings."""

from __future__ import annotations

import pytest

from gcvln.errors import InstructionError
from gcvln.instruction import Direction, InstructionGraph, Relation
from gcvln.instruction.extract import extract_json

STAGES = '{"stage 1": {"waypoint position": "front", "connected nodes": []}}'


@pytest.mark.parametrize(
    "reply",
    [
        STAGES,
        f"```json\n{STAGES}\n```",
        f"```\n{STAGES}\n```",
        f"<think>The user wants {{stages}}. Let me think.</think>\n{STAGES}",
        f"reasoning without an opening tag</think>{STAGES}",
        f"Here is the result:\n{STAGES}\nHope this helps!",
        f'{{"stages": {STAGES}}}',
    ],
)
def test_extracts_the_stage_object(reply: str) -> None:
    data = extract_json(reply)
    assert list(data) == ["stage 1"]


def test_braces_inside_strings_do_not_confuse_the_scan() -> None:
    reply = (
        '{"stage 1": {"waypoint position": "front",'
        ' "connected nodes": [{"node": "sign {x}", "object position": "near"}]}}'
    )
    assert extract_json(reply)["stage 1"]["connected nodes"][0]["node"] == "sign {x}"


@pytest.mark.parametrize(
    ("reply", "reason"),
    [
        ("", "empty"),
        ("I cannot help with that.", "no JSON object"),
        ('{"stage 1": {"waypoint position": "front",}', "no JSON object"),
        ('{"stage 1": {"waypoint position": front}}', "invalid JSON"),
        ("<think>still thinking about {stage 1}", "inside its <think> block"),
    ],
)
def test_unusable_replies_say_why(reply: str, reason: str) -> None:
    with pytest.raises(InstructionError, match=reason):
        extract_json(reply)


def test_paper_spellings_are_normalised_on_output() -> None:
    data = {
        "Stage_1": {
            "waypoint_position": "Left",
            "connected_nodes": [
                {"node": "Door", "position": "through", "ordinal": None, "room": None}
            ],
        }
    }
    g = InstructionGraph.from_json(data)
    assert g.stages[0].direction is Direction.LEFT
    assert g.stages[0].nodes[0].relation is Relation.THROUGH
    assert g.to_json() == {
        "stage 1": {
            "waypoint position": "left",
            "connected nodes": [{"node": "door", "object position": "through"}],
        }
    }
