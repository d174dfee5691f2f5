"""Fixed-length number lists (points, sizes, colours, forces): one message for a wrong length.

Through testbench.cli.main(["validate", FILE]), as a user runs it.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from testbench.cli import main


@pytest.mark.parametrize(
    ("old", "new", "line", "message"),
    [
        ("  at: [16, 5.5]", "  at: [9.0]", 23, "goal.at: expected [x, y] (2 numbers), got 1 value"),
        (
            "  at: [16, 5.5]",
            "  at: [16, 5.5, 0]",
            23,
            "goal.at: expected [x, y] (2 numbers), got 3 values",
        ),
        ("  at: [16, 5.5]", "  at: 16", 23, "goal.at: expected [x, y] (2 numbers), got 16"),
        (
            "  at: [16, 5.5]",
            "  at: {x: 16, y: 5.5}",
            23,
            "goal.at: expected [x, y] (2 numbers), got a mapping",
        ),
        (
            "  - {type: camera_dropout, probability: 0.1}",
            "  - {type: push, start_s: 20, duration_s: 0.2, force: [0, 40]}",
            29,
            "faults.0.force: expected [x, y, z] (3 numbers), got 2 values",
        ),
        (
            "size: [1.2, 0.8, 0.75]",
            "size: [1.2, 0.8]",
            15,
            "world.objects.2.size: expected [length, depth, height] (3 numbers), got 2 values",
        ),
        (
            "color: [0.6, 0.4, 0.2]",
            "color: [0.6, 0.4, 0.2, 1.0]",
            15,
            "world.objects.2.color: expected [r, g, b] (3 numbers), got 4 values",
        ),
        (
            "{name: hall, min: [0, 0],",
            "{name: hall, min: [0],",
            6,
            "world.rooms.0.min: expected [x, y] (2 numbers), got 1 value",
        ),
        (
            "{from: [4, 4], to: [4, 2.5]}",
            "{from: [4, 4], to: []}",
            11,
            "world.walls.0.to: expected [x, y] (2 numbers), got 0 values",
        ),
        (
            "  radius: 1.0\n",
            "  radius: 1.0\nreference_path: [[1, 2], [16]]\n",
            25,
            "reference_path.1: expected [x, y] (2 numbers), got 1 value",
        ),
    ],
)
def test_a_wrong_length_says_what_was_expected(
    tmp_path: Path,
    valid_text: str,
    capsys: pytest.CaptureFixture[str],
    old: str,
    new: str,
    line: int,
    message: str,
) -> None:
    assert old in valid_text
    path = tmp_path / "scenario.yaml"
    path.write_text(valid_text.replace(old, new, 1))
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:{line}: {message}" in err.splitlines()
    assert "missing key" not in err and "Traceback" not in err


def test_each_number_keeps_its_own_bound(
    tmp_path: Path, valid_text: str, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "scenario.yaml"
    path.write_text(valid_text.replace("color: [0.6, 0.4, 0.2]", "color: [0.6, 1.4, 0.2]"))
    assert main(["validate", str(path)]) == 2
    assert f"{path}:15: world.objects.2.color.1: " in capsys.readouterr().err
