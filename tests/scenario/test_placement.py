"""`testbench validate` on where objects stand: in walls, in each other, fronts facing walls.

Every case goes through testbench.cli.main(["validate", FILE]) as a user runs it; the world is
conftest's: a hall [0, 12] x [0, 4] (its north wall's face at y = 3.95) and a lounge beside it.
"""

from __future__ import annotations

import logging
from pathlib import Path

import pytest

from testbench.cli import main
from testbench.scenario import parse_scenario
from testbench.scenario.models import World
from testbench.scenario.placement import FRONT_CLASSES, front_warnings
from testbench.world.assets import default_catalogue
from testbench.world.layout import build_layout

TABLE_LINE = "    - {class: table, at: [15, 2], size: [1.2, 0.8, 0.75], color: [0.6, 0.4, 0.2]}\n"
FIRST_ADDED_LINE = 16  # objects added after the table start here


def with_objects(text: str, *objects: str) -> str:
    """The scenario with more objects (flow mappings) after its table, from line 16 on."""
    assert TABLE_LINE in text
    added = "".join(f"    - {o}\n" for o in objects)
    return text.replace(TABLE_LINE, TABLE_LINE + added)


def validate(tmp_path: Path, text: str, capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    """(exit status, stdout, stderr) of `testbench validate` on the text; stderr keeps only the
    lines about the file."""
    path = tmp_path / "scenario.yaml"
    path.write_text(text)
    status = main(["validate", str(path)])
    out, err = capsys.readouterr()
    ours = "\n".join(line for line in err.splitlines() if line.startswith(str(path)))
    return status, out, ours


def test_the_base_scenario_is_clean(
    tmp_path: Path, valid_text: str, capsys: pytest.CaptureFixture[str]
) -> None:
    status, out, err = validate(tmp_path, valid_text, capsys)
    assert (status, err) == (0, "")
    assert out == f"{tmp_path / 'scenario.yaml'}: ok\n"


def test_an_object_in_a_wall_corner_is_rejected(
    tmp_path: Path, valid_text: str, capsys: pytest.CaptureFixture[str]
) -> None:
    # 0.7 m square: 0.2 m into the west wall (face x = 0.05) and the north wall (face y = 3.95)
    text = with_objects(valid_text, "{class: refrigerator, at: [0.2, 3.8]}")
    status, out, err = validate(tmp_path, text, capsys)
    assert status == 2 and out == ""
    path = tmp_path / "scenario.yaml"
    assert err.startswith(f"{path}:{FIRST_ADDED_LINE}: world.objects.3 (refrigerator_1 at ")
    assert "the wall [0, -0.05]-[0, 4.05] by 0.20 m (move it east)" in err
    assert "the wall [-0.05, 4]-[12.05, 4] by 0.20 m (move it south)" in err
    assert len(err.splitlines()) == 1


def test_two_overlapping_tables_are_rejected_with_both_names_and_the_overlap(
    tmp_path: Path, valid_text: str, capsys: pytest.CaptureFixture[str]
) -> None:
    text = with_objects(valid_text, "{class: table, at: [8, 2]}", "{class: table, at: [9, 2.5]}")
    status, _, err = validate(tmp_path, text, capsys)
    assert status == 2
    assert err == (
        f"{tmp_path / 'scenario.yaml'}:{FIRST_ADDED_LINE + 1}: world.objects.4: table_2 and "
        "table_3 overlap by 0.40 m x 0.30 m (table_2 at [8, 2], table_3 at [9, 2.5]): move "
        "table_3 0.30 m north or make one smaller"
    )


def test_an_object_in_an_open_door_leaf_is_rejected(
    tmp_path: Path, valid_text: str, capsys: pytest.CaptureFixture[str]
) -> None:
    # the door at [12, 2] opens into the hall: its leaf stands at x 11.90-11.94, y 0.5-1.5
    text = with_objects(valid_text, "{class: cabinet, at: [11.7, 1.0], yaw: 90}")
    status, _, err = validate(tmp_path, text, capsys)
    assert status == 2
    assert f":{FIRST_ADDED_LINE}: world.objects.3 (cabinet_1 at [11.7, 1]) overlaps " in err
    assert "the open door leaf of door_1 by 0.025 m (move it west)" in err


@pytest.mark.parametrize(
    "objects",
    [
        # a picture hangs on the wall, even centred in it; a rug lies under a table
        ["{class: picture, at: [6, 3.97]}", "{class: picture, at: [8, 4.0], yaw: 0}"],
        ["{class: rug, at: [15, 2]}"],
        # a sofa with its back flush against the north wall's face (y = 3.95), and one pressed
        # 1.5 cm into it: a placement measured to the centimetre
        ["{class: sofa, at: [6, 3.5], yaw: 180}", "{class: sofa, at: [9, 3.515], yaw: 180}"],
        # a chair touching the table's north edge (y = 2.4)
        ["{class: chair, at: [15, 2.65], yaw: 180}"],
    ],
    ids=["pictures-on-a-wall", "rug-under-a-table", "flush-against-a-wall", "touching"],
)
def test_what_may_touch_or_overlap_stays_valid(
    tmp_path: Path, valid_text: str, capsys: pytest.CaptureFixture[str], objects: list[str]
) -> None:
    status, _, err = validate(tmp_path, with_objects(valid_text, *objects), capsys)
    assert (status, err) == (0, "")


def test_pressed_past_the_tolerance_is_rejected(
    tmp_path: Path, valid_text: str, capsys: pytest.CaptureFixture[str]
) -> None:
    text = with_objects(valid_text, "{class: sofa, at: [6, 3.53], yaw: 180}")  # 3 cm in
    status, _, err = validate(tmp_path, text, capsys)
    assert status == 2
    assert "(sofa_2 at [6, 3.53]) overlaps the wall [-0.05, 4]-[12.05, 4] by 0.030 m" in err


def test_a_front_facing_a_wall_is_a_warning_with_the_yaw_that_turns_it(
    tmp_path: Path, valid_text: str, capsys: pytest.CaptureFixture[str]
) -> None:
    # yaw 0: the front faces north, onto the wall 5 cm away
    text = with_objects(valid_text, "{class: refrigerator, at: [8, 3.55]}")
    status, out, err = validate(tmp_path, text, capsys)
    path = tmp_path / "scenario.yaml"
    assert status == 0
    assert out == f"{path}: ok\n"
    assert err == (
        f"{path}:{FIRST_ADDED_LINE}: warning: world.objects.3 (refrigerator_1 at [8, 3.55], "
        "yaw 0) faces a wall 0.05 m in front of it: its front faces yaw + 90 degrees (north); "
        "yaw 180 turns it to face south"
    )


@pytest.mark.parametrize(
    "obj",
    [
        "{class: refrigerator, at: [8, 3.55], yaw: 180}",  # its back to the wall
        "{class: table, at: [8, 3.55]}",  # no front
        "{class: refrigerator, at: [8, 3.2]}",  # 0.40 m of floor in front of it
    ],
)
def test_no_warning_when_the_front_is_free(
    tmp_path: Path, valid_text: str, capsys: pytest.CaptureFixture[str], obj: str
) -> None:
    status, _, err = validate(tmp_path, with_objects(valid_text, obj), capsys)
    assert (status, err) == (0, "")


def test_no_turn_is_suggested_when_the_back_faces_a_wall_too() -> None:
    # a cabinet 0.45 m deep in an alcove 0.55 m deep between the walls' faces
    world = World.model_validate(
        {
            "rooms": [{"min": [0, 0], "max": [3, 0.65]}],
            "objects": [{"class": "cabinet", "at": [1.5, 0.325]}],
        }
    )
    warnings: list[str] = []
    front_warnings(build_layout(world), lambda path, message: warnings.append(message))
    assert warnings == [
        "world.objects.0 (cabinet_1 at [1.5, 0.325], yaw 0) faces a wall 0.05 m in front of it: "
        "its front faces yaw + 90 degrees (north)"
    ]


def test_front_classes_are_asset_classes() -> None:
    assert set(default_catalogue().names) >= FRONT_CLASSES


def test_run_logs_the_warnings_once_before_the_episode(
    tmp_path: Path,
    valid_text: str,
    monkeypatch: pytest.MonkeyPatch,
    caplog: pytest.LogCaptureFixture,
) -> None:
    import testbench.runner.api as api
    import testbench.runner.one_run as one_run

    class Started(Exception):
        pass

    def episode(*args: object, **kwargs: object) -> None:
        raise Started

    monkeypatch.setattr(one_run, "run_episode", episode)
    text = with_objects(valid_text, "{class: refrigerator, at: [8, 3.55]}")
    scenario = parse_scenario(text, "fridge.yaml")
    assert len(scenario.warnings) == 1
    with caplog.at_level(logging.WARNING), pytest.raises(Started):
        api.run_scenario(scenario, out_dir=tmp_path / "run", record=False)
    logged = [r.getMessage() for r in caplog.records if "faces a wall" in r.getMessage()]
    assert logged == [scenario.warnings[0]]
    assert logged[0].startswith(f"fridge.yaml:{FIRST_ADDED_LINE}: warning: world.objects.3 ")
