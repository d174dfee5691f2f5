"""Every statement of a generated instruction is true of its scenario file, and is in the text.

The checks (tests/generate/truth.py) recompute each claim from the written file's geometry;
the last tests show they reject false claims, so passing means something.
"""

from __future__ import annotations

import dataclasses

import pytest

from testbench.generate import GeneratedScenario
from testbench.generate import claims as c
from testbench.scenario.loader import parse_scenario
from tests.generate.truth import (
    Truth,
    check_claim,
    crossed_doors,
    repeated_turns,
    unidentified_doors,
)


@pytest.fixture(scope="module")
def truths(sample: list[GeneratedScenario]) -> list[tuple[GeneratedScenario, Truth]]:
    return [(g, Truth(parse_scenario(g.text, g.name))) for g in sample]


def test_every_claim_is_true_and_stated(truths: list[tuple[GeneratedScenario, Truth]]) -> None:
    kinds: set[str] = set()
    for g, t in truths:
        text = g.instruction.text.lower()
        for claim in g.claims:
            assert claim.text and claim.text.lower() in text, f"{g.name}: {claim.text!r}"
            check_claim(t, claim)
            kinds.add(type(claim).__name__)
    # The sample exercises the kinds of statement the phrasing makes.
    assert {"Turn", "Side", "Ordinal", "InRoom", "Names", "Stop"} <= kinds, kinds


def test_every_door_on_the_route_is_told_apart(
    truths: list[tuple[GeneratedScenario, Truth]],
) -> None:
    for g, t in truths:
        assert crossed_doors(t), f"{g.name}: the route crosses no doorway"
        assert unidentified_doors(t, g.claims) == [], f"{g.name}: {g.instruction.text}"
        assert repeated_turns(g.claims) == [], f"{g.name}: {g.instruction.text}"


def test_the_instruction_ends_on_the_goal_object(
    truths: list[tuple[GeneratedScenario, Truth]],
) -> None:
    for g, _ in truths:
        stops = [cl for cl in g.claims if isinstance(cl, c.Stop)]
        assert len(stops) == 1, g.name
        names = [cl for cl in g.claims if isinstance(cl, c.Names)]
        assert names[-1].obj == stops[0].obj == g.world.names[g.route.goal.item]
        assert g.instruction.text.lower().rstrip(".!").endswith(stops[0].text.lower())
        assert 1 <= g.instruction.stages <= 6


def _first(truths: list[tuple[GeneratedScenario, Truth]], kind: type[c.Claim]
           ) -> tuple[Truth, c.Claim]:
    for g, t in truths:
        for claim in g.claims:
            if isinstance(claim, kind) and not (
                isinstance(claim, c.Turn) and claim.direction in ("straight", "around")
            ):
                return t, claim
    raise AssertionError(f"no {kind.__name__} claim in the sample")


def test_the_checks_reject_a_wrong_turn(truths: list[tuple[GeneratedScenario, Truth]]) -> None:
    t, claim = _first(truths, c.Turn)
    assert isinstance(claim, c.Turn)
    other = "right" if claim.direction == "left" else "left"
    with pytest.raises(AssertionError):
        check_claim(t, dataclasses.replace(claim, direction=other))


def test_the_checks_reject_a_wrong_count(truths: list[tuple[GeneratedScenario, Truth]]) -> None:
    t, claim = _first(truths, c.Ordinal)
    assert isinstance(claim, c.Ordinal)
    with pytest.raises(AssertionError):
        check_claim(t, dataclasses.replace(claim, n=claim.n + 1))
    other = "right" if claim.side == "left" else "left"
    with pytest.raises(AssertionError):
        check_claim(t, dataclasses.replace(claim, side=other))


def test_the_checks_reject_a_wrong_goal_object(
    truths: list[tuple[GeneratedScenario, Truth]],
) -> None:
    for g, t in truths:
        stop = next(cl for cl in g.claims if isinstance(cl, c.Stop))
        far = max(t.layout.objects, key=lambda o: (o.centre_xy[0] - t.goal[0]) ** 2
                  + (o.centre_xy[1] - t.goal[1]) ** 2)
        with pytest.raises(AssertionError):
            check_claim(t, dataclasses.replace(stop, obj=far.name))
        return


def test_the_checks_reject_a_wrong_word_and_distance(
    truths: list[tuple[GeneratedScenario, Truth]],
) -> None:
    t, names = _first(truths, c.Names)
    assert isinstance(names, c.Names)
    with pytest.raises(AssertionError):
        check_claim(t, dataclasses.replace(names, word="piano" if "piano" not in names.text
                                           else "toilet"))
    for g, t in truths:
        for claim in g.claims:
            if isinstance(claim, c.Distance):
                with pytest.raises(AssertionError):
                    check_claim(t, dataclasses.replace(claim, metres=claim.metres + 3))
                return
    pytest.fail("no distance in the sample")
