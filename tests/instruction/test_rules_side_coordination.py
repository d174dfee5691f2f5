"""A side phrase after coordinated objects covers every one of them."""

from __future__ import annotations

from gcvln.instruction.factory import make_decomposer


def _relations(text: str) -> dict[str, str]:
    graph = make_decomposer("rules").decompose(text).to_json()
    return {n["node"]: n["object position"] for n in graph["stage 1"]["connected nodes"]}


def test_both_landmarks_take_the_side() -> None:
    rel = _relations("Walk straight ahead with the counter and the fridge on your left.")
    assert rel["counter"] == "left"
    assert rel["fridge"] == "left"


def test_a_side_phrase_does_not_reach_past_a_preposition() -> None:
    rel = _relations("Walk to the sofa, then keep the lamp on your right.")
    assert rel.get("sofa") != "right"
