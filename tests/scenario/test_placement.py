"""`testbench validate` on where objects stand: in walls, in each other.

Every case goes through testbench.cli.main(["validate", FILE]) as a user runs it; the world is
conftest's: a hall [0, 12] x [0, 4] (its north wall's face at y = 3.95) and a lounge beside it.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from testbench.cli import main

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
