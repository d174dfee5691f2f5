"""`testbench bench --only`: an unknown group is bad input (exit 2) and nothing is measured."""

from __future__ import annotations

import pytest

from testbench.bench import group_names, measure_all
from testbench.cli import main
from testbench.errors import BadInputError


def test_unknown_group_is_exit_2_with_the_known_names(capsys: pytest.CaptureFixture[str]) -> None:
    known = group_names()
    assert len(known) >= 3
    assert main(["bench", "--quick", "--only", "solverr"]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1
    assert "unknown bench group 'solverr'" in lines[0]
    assert lines[0].endswith("known: " + ", ".join(known))
    assert captured.out == "" and "measuring" not in captured.err


def test_unknown_group_beside_a_known_one_measures_nothing() -> None:
    measured: list[str] = []
    with pytest.raises(BadInputError, match=r"unknown bench groups 'x', 'y'; known: "):
        measure_all(quick=True, only=[group_names()[0], "x", "y"], progress=measured.append)
    assert measured == []
