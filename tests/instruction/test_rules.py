"""The rule decomposer on the project's own sentences: directions, relations, units, connectors."""

from __future__ import annotations

import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gcvln.errors import InstructionError
from gcvln.instruction import (
    Direction,
    InstructionGraph,
    Relation,
    RuleDecomposer,
    make_decomposer,
)
from gcvln.instruction.lexicon import STEP_LENGTH_M

D = RuleDecomposer()


def graph(text: str) -> InstructionGraph:
    return D.decompose(text)


def nodes(text: str) -> list[tuple[str, Relation]]:
    return [(n.name, n.relation) for s in graph(text).stages for n in s.nodes]


def directions(text: str) -> list[Direction]:
    return [s.direction for s in graph(text).stages]


# -- directions and turns ----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("Walk forward to the door.", Direction.FRONT),
        ("Go straight ahead past the piano.", Direction.FRONT),
        ("Go left down the corridor.", Direction.LEFT),
        ("Walk right past the sofa.", Direction.RIGHT),
        ("Go back to the kitchen.", Direction.BACK),
        ("Head to the garage.", Direction.UNKNOWN),
    ],
)
def test_direction_words(text: str, expected: Direction) -> None:
    assert directions(text) == [expected]


@pytest.mark.parametrize(
    ("text", "direction", "turn"),
    [
        ("Turn left and walk down the hall.", Direction.LEFT, None),
        ("Turn right, then walk to the lamp.", Direction.RIGHT, None),
        ("Turn slightly left and walk to the sofa.", Direction.LEFT, 45.0),
        ("Turn slightly right and go through the gate.", Direction.RIGHT, -45.0),
        ("Veer left toward the fountain.", Direction.LEFT, 45.0),
        ("Turn around and walk to the door.", Direction.BACK, None),
        ("Make a U-turn and go past the sofa.", Direction.BACK, None),
        ("Turn all the way around and walk to the door.", Direction.BACK, None),
        ("Turn yourself completely round, walk to the lamp.", Direction.BACK, None),
        ("Turn right around the corner and walk to the lamp.", Direction.RIGHT, None),
        ("Turn 30 degrees to the left and walk forward.", Direction.FRONT, 30.0),
        ("Turn ninety degrees right and walk two meters.", Direction.RIGHT, None),
        ("Take a right and go through the door.", Direction.RIGHT, None),
        ("Make a slight left and walk into the den.", Direction.LEFT, 45.0),
        ("Turn left. Turn left again. Walk forward.", Direction.BACK, None),
        ("Turn left, turn right and walk to the bin.", Direction.FRONT, None),
    ],
)
def test_turns_fold_into_the_next_stage(text: str, direction: Direction, turn: float) -> None:
    g = graph(text)
    assert len(g.stages) == 1  # a rotation alone is never a stage
    assert g.stages[0].direction is direction
    assert g.stages[0].turn_deg == turn


def test_facing_a_round_table_is_no_turn_around() -> None:
    g = graph("Face the round table and walk forward.")
    assert g.stages[0].direction is not Direction.BACK
    assert nodes("Face the round table and walk forward.") == [("round table", Relation.FRONT)]


def test_turn_into_a_place_is_one_moving_stage() -> None:
    g = graph("Turn right into the pantry.")
    assert [s.direction for s in g.stages] == [Direction.RIGHT]
    assert nodes("Turn right into the pantry.") == [("pantry", Relation.THROUGH)]


def test_turn_at_a_landmark_ends_the_previous_stage_there() -> None:
    g = graph("Walk forward and turn left at the statue. Walk to the bench.")
    assert [s.direction for s in g.stages] == [Direction.FRONT, Direction.LEFT]
    assert [(n.name, n.relation) for n in g.stages[0].nodes] == [("statue", Relation.NEAR)]
    assert [(n.name, n.relation) for n in g.stages[1].nodes] == [("bench", Relation.NEAR)]


def test_turn_alone_is_no_stage() -> None:
    with pytest.raises(InstructionError, match="no movement or destination found"):
        graph("Turn right.")


# -- distances ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "metres"),
    [
        ("Walk forward 3 meters.", 3.0),
        ("Walk forward three metres.", 3.0),
        ("Move ahead 1.5 m and stop.", 1.5),
        ("Walk 10 feet toward the desk.", 3.048),
        ("Go one foot forward.", 0.305),
        ("Take four steps forward.", 4 * STEP_LENGTH_M),
        ("Walk a few steps forward.", 3 * STEP_LENGTH_M),
        ("Walk two and a half meters forward.", 2.5),
        ("Walk 2 yards ahead.", 1.829),
    ],
)
def test_distances_in_metres(text: str, metres: float) -> None:
    g = graph(text)
    assert g.stages[0].distance_m == pytest.approx(metres, abs=1e-3)


@pytest.mark.parametrize(
    "text",
    [
        "Walk another 2 metres.",
        "Walk 2 more metres.",
        "Walk two more meters.",
        "Walk a further 2 metres.",
        "Walk an extra 2 metres.",
        "Walk 2 metres more and stop.",
        "Walk 2 additional meters.",
    ],
)
def test_an_amount_on_top_keeps_its_distance(text: str) -> None:
    assert graph(text).stages[0].distance_m == pytest.approx(2.0)


def test_a_second_stage_keeps_its_added_distance() -> None:
    g = graph("walk 3 meters forward, then turn right and walk 2 more metres")
    assert [s.distance_m for s in g.stages] == [pytest.approx(3.0), pytest.approx(2.0)]


def test_further_without_an_amount_is_no_distance() -> None:
    assert graph("Walk further down the hall and stop at the door.").stages[0].distance_m is None


def test_the_steps_are_an_object_not_a_distance() -> None:
    g = graph("Go down the steps and wait.")
    assert g.stages[0].distance_m is None
    assert nodes("Go down the steps and wait.") == [("steps", Relation.THROUGH)]


# -- relations ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "name", "relation"),
    [
        ("Go through the door.", "door", Relation.THROUGH),
        ("Walk into the kitchen.", "kitchen", Relation.THROUGH),
        ("Walk out of the bedroom.", "bedroom", Relation.THROUGH),
        ("Exit the office.", "office", Relation.THROUGH),
        ("Enter the bathroom.", "bathroom", Relation.THROUGH),
        ("Walk down the hall.", "hall", Relation.THROUGH),
        ("Go up the staircase.", "staircase", Relation.THROUGH),
        ("Walk past the table.", "table", Relation.PASS),
        ("Walk by the sofa.", "sofa", Relation.PASS),
        ("Go around the bed.", "bed", Relation.PASS),
        ("Walk toward the sofa.", "sofa", Relation.NEAR),
        ("Stop near the sofa.", "sofa", Relation.NEAR),
        ("Walk forward and stop next to the lamp.", "lamp", Relation.NEAR),
        ("Walk ahead and wait beside the bed.", "bed", Relation.NEAR),
        ("Walk ahead and stop at the door.", "door", Relation.NEAR),
        ("Walk ahead and stop in front of the tv.", "tv", Relation.NEAR),
        ("Walk ahead and stop by the sink.", "sink", Relation.NEAR),
        ("With the window on your left, walk forward.", "window", Relation.LEFT),
        ("Walk forward with the piano on your right.", "piano", Relation.RIGHT),
        ("Walk forward with the fridge behind you.", "fridge", Relation.BACK),
        ("Walk away from the fireplace.", "fireplace", Relation.BACK),
        ("Turn to face the window and walk forward.", "window", Relation.FRONT),
    ],
)
def test_relation_words(text: str, name: str, relation: Relation) -> None:
    assert (name, relation) in nodes(text)


@pytest.mark.parametrize(
    ("text", "pair"),
    [
        ("Walk between the two chairs.", ["chair", "chair"]),
        ("Walk between the chairs.", ["chair", "chair"]),
        ("Walk between the table and the cabinet.", ["table", "cabinet"]),
        ("Go in between the pillars to the door.", ["pillar", "pillar"]),
    ],
)
def test_weave_always_has_two_nodes(text: str, pair: list[str]) -> None:
    g = graph(text)
    weave = [n.name for s in g.stages for n in s.nodes if n.relation is Relation.WEAVE]
    assert weave == pair


def test_single_between_object_degrades_to_near() -> None:
    g = graph("Walk between the sofa.")
    assert [(n.name, n.relation) for n in g.stages[0].nodes] == [("sofa", Relation.NEAR)]


# -- objects -----------------------------------------------------------------------------------


def test_multi_word_names_and_modifiers() -> None:
    found = [n for n, _ in nodes("Walk past the coffee table and go through the double doors.")]
    assert found == ["coffee table", "double doors"]


def test_side_adjective_is_not_part_of_the_name() -> None:
    assert nodes("Go through the left door.") == [("door", Relation.THROUGH)]


@pytest.mark.parametrize(
    ("text", "ordinal"),
    [
        ("Enter the second door on the right.", 2),
        ("Go through the 3rd door.", 3),
        ("Walk to the first chair.", 1),
        ("Walk to the chair.", None),
    ],
)
def test_ordinals(text: str, ordinal: int | None) -> None:
    assert graph(text).stages[0].nodes[0].ordinal == ordinal


@pytest.mark.parametrize(
    ("name", "room"),
    [
        ("bedroom", True),
        ("kitchen", True),
        ("hallway", True),
        ("bathroom", True),
        ("living room", True),
        ("office", True),
        ("laundry room", True),
        ("table", False),
        ("door", False),
    ],
)
def test_rooms_are_nodes_flagged_room(name: str, room: bool) -> None:
    node = graph(f"Walk into the {name}.").stages[0].nodes[0]
    assert node.name == name
    assert node.room is room


def test_part_nouns_name_the_object_they_belong_to() -> None:
    assert nodes("Walk to the top of the stairs.") == [("stairs", Relation.NEAR)]
    assert nodes("Walk to the end of the corridor.") == [("corridor", Relation.NEAR)]


def test_every_object_is_in_exactly_one_stage() -> None:
    text = (
        "Exit the bedroom, walk past the dresser and the mirror, then turn left into the study."
        " Stop beside the globe."
    )
    names = graph(text).object_names
    assert sorted(names) == sorted(["bedroom", "dresser", "mirror", "study", "globe"])


# -- clause connectors and stages --------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "count"),
    [
        ("Walk past the sofa then go into the kitchen.", 2),
        ("Walk past the sofa and then go into the kitchen.", 2),
        ("Exit the bedroom and go into the kitchen.", 2),
        ("Exit the bedroom, go into the kitchen.", 2),
        ("Exit the bedroom. Go into the kitchen.", 2),
        ("Walk past the table and chairs.", 1),
        ("Walk down the hallway until you reach the bathroom.", 1),
        ("Walk into the kitchen and stop.", 1),
        ("Walk into the kitchen and stop by the fridge.", 2),
        ("Walk forward and go through the door.", 1),
    ],
)
def test_clause_connectors(text: str, count: int) -> None:
    assert len(graph(text).stages) == count


def test_until_extends_the_current_stage() -> None:
    g = graph("Walk down the hallway until you reach the bathroom.")
    assert [(n.name, n.relation) for n in g.stages[0].nodes] == [
        ("hallway", Relation.THROUGH),
        ("bathroom", Relation.NEAR),
    ]


def test_once_you_ends_the_open_stage_then_the_turn_applies() -> None:
    g = graph("Walk forward. Once you reach the rug, turn left and walk into the office.")
    assert [s.direction for s in g.stages] == [Direction.FRONT, Direction.LEFT]
    assert [n.name for n in g.stages[0].nodes] == ["rug"]
    assert [n.name for n in g.stages[1].nodes] == ["office"]


def test_final_stop_clause_names_the_last_stage() -> None:
    g = graph("Go through the door and walk past the desk. Wait next to the printer.")
    last = g.stages[-1]
    assert [(n.name, n.relation) for n in last.nodes] == [("printer", Relation.NEAR)]


def test_task_instruction_goes_to_the_object() -> None:
    g = graph("Go to the kitchen and wipe the counter")
    assert [n.name for n in g.stages[-1].nodes] == ["counter"]
    assert g.stages[0].nodes[0].room


# -- garbage and robustness --------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ("", "empty instruction"),
        ("   \n\t", "empty instruction"),
        ("?!.,;", "no English words"),
        ("日本語のテキストです", "no English words"),
        ("Ceci n'est pas une phrase", "no movement or destination found"),
        ("x" * 10_000, "too long"),
        ("The weather is nice today.", "no movement or destination found"),
    ],
)
def test_garbage_gives_a_clear_error(text: str, reason: str) -> None:
    with pytest.raises(InstructionError, match=reason):
        graph(text)


@pytest.mark.parametrize("value", [None, 42, b"walk forward"])
def test_non_text_is_an_instruction_error(value: object) -> None:
    with pytest.raises(InstructionError, match="must be text"):
        D.decompose(value)  # type: ignore[arg-type]


def test_longest_allowed_instruction_is_fast() -> None:
    text = ("Walk past the table and turn left, " * 60)[:1990]
    start = time.perf_counter()
    g = graph(text)
    assert time.perf_counter() - start < 1.0
    assert len(g.stages) >= 30


@settings(max_examples=300, deadline=None)
@given(st.text(max_size=300))
def test_any_text_gives_a_graph_or_an_instruction_error(text: str) -> None:
    try:
        g = D.decompose(text)
    except InstructionError:
        return
    assert g.stages


@settings(max_examples=150, deadline=None)
@given(
    st.lists(
        st.sampled_from(
            [
                "walk",
                "turn",
                "left",
                "right",
                "stop",
                "the",
                "door",
                "between",
                "and",
                ",",
                ".",
                "then",
                "until",
                "you",
                "past",
                "into",
                "3",
                "meters",
                "second",
                "room",
                "kitchen",
                "of",
                "around",
                "back",
                "steps",
                "take",
                "a",
                "slightly",
            ]
        ),
        max_size=40,
    )
)
def test_word_salad_of_grammar_words(words: list[str]) -> None:
    try:
        g = D.decompose(" ".join(words))
    except InstructionError:
        return
    for stage in g.stages:
        weave = [n for n in stage.nodes if n.relation is Relation.WEAVE]
        assert len(weave) in (0, 2)


def test_deterministic_and_round_trips() -> None:
    text = "Turn slightly left, walk 5 feet past the sofa and stop at the second door."
    first, second = graph(text), graph(text)
    assert first.dumps() == second.dumps()
    assert InstructionGraph.from_json(first.dumps()) == first
    assert make_decomposer("rules").decompose(text) == first


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("Exit the bedroom and stand by the tv stand.", ["bedroom", "tv stand"]),
        ("Walk ahead and wait near exit sign.", ["exit sign"]),
        ("Walk into the sitting area.", ["sitting area"]),
        ("Go past the two light switches.", ["light switches"]),
        ("Walk to the end of hall.", ["hall"]),
    ],
)
def test_verb_like_nouns(text: str, expected: list[str]) -> None:
    assert graph(text).object_names == expected


# -- passages named by -ing nouns, sides of passages, far ends ------------------------------------


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("Go through the wide opening.", [("wide opening", Relation.THROUGH)]),
        ("Walk through the opening and stop.", [("opening", Relation.THROUGH)]),
        ("Cross the pedestrian crossing.", [("pedestrian crossing", Relation.THROUGH)]),
        (
            "Go through the wide opening into the dining room.",
            [("wide opening", Relation.THROUGH), ("dining room", Relation.THROUGH)],
        ),
    ],
)
def test_ing_nouns_of_passages_are_objects(text: str, expected: list[tuple[str, Relation]]) -> None:
    assert nodes(text) == expected


@pytest.mark.parametrize(
    ("text", "side"),
    [
        ("Walk through the opening on the left.", Direction.LEFT),
        ("Go through the narrow doorway on your right.", Direction.RIGHT),
    ],
)
def test_a_passage_on_one_side_keeps_the_passage_and_sets_the_direction(
    text: str, side: Direction
) -> None:
    g = graph(text)
    assert len(g.stages) == 1
    assert g.stages[0].direction is side
    assert [n.relation for n in g.stages[0].nodes] == [Relation.THROUGH]


@pytest.mark.parametrize(
    ("text", "name", "relation"),
    [
        ("Stop at the far end of the table.", "table", Relation.PASS),
        ("Stand at the other end of the couch.", "couch", Relation.PASS),
        ("Wait at the far side of the dining table.", "dining table", Relation.PASS),
        ("Stop at the near end of the counter.", "counter", Relation.NEAR),
        ("Go to the end of the table.", "table", Relation.NEAR),
    ],
)
def test_far_end_of_an_object_lies_beyond_it(text: str, name: str, relation: Relation) -> None:
    assert nodes(text) == [(name, relation)]


def test_a_final_turn_without_movement_is_left_out_with_a_warning(
    caplog: pytest.LogCaptureFixture,
) -> None:
    with caplog.at_level("WARNING", logger="gcvln.instruction.rules"):
        g = graph("Walk to the sofa. Then turn around.")
    assert [n.name for s in g.stages for n in s.nodes] == ["sofa"]
    assert "ends with a turn (+180 deg)" in caplog.text
    caplog.clear()
    with caplog.at_level("WARNING", logger="gcvln.instruction.rules"):
        graph("Turn around and walk to the sofa.")
    assert "ends with a turn" not in caplog.text
