"""A room entered and found to be another room: the agent backs off to the next candidate
and to the frontiers found beside it.

Generated dev scenario 11: "Exit the sitting room. Go to the bathroom and stop next to the
washbasin." Two regions show a sink from the hall: the kitchen's (through its doorway, nearer)
and the bathroom's. The kitchen is tried first; once inside, its refrigerator and counter say
kitchen, and the bathroom is tried next. With the recheck off, the robot stops by the kitchen
sink.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import testbench
from testbench.generate import SPLITS, GenerateOptions, generate_scenario


@pytest.mark.slow
@pytest.mark.timeout(300)
def test_a_wrong_room_is_left_for_the_next_candidate(tmp_path: Path) -> None:
    g = generate_scenario(SPLITS["dev"].seed, 11, GenerateOptions())
    assert "bathroom" in g.text and "washbasin" in g.text
    path = tmp_path / f"{g.name}.yaml"
    path.write_text(g.text, encoding="utf-8")
    on = testbench.run(path, record=False, out_dir=tmp_path / "on")
    assert on.success, f"stopped {on.ne:.2f} m from the goal"
    off = testbench.run(path, record=False, out_dir=tmp_path / "off",
                        agent__params__rooms__recheck_entered=False)  # fmt: skip
    assert not off.success


@pytest.mark.slow
@pytest.mark.timeout(300)
def test_the_frontiers_beside_a_wrong_room_are_explored_next(tmp_path: Path) -> None:
    """Generated dev scenario 19: "Go to the kitchen, then stand next to the kitchen table."
    From the hallway's first frontier the bathroom (a sink) is taken for the kitchen and, once
    entered, rejected; the kitchen's door is a frontier found beside it at that frontier. Only
    the bathroom's branch fails, so that frontier is explored next and the kitchen is found
    (when the exploration failed with it, the search went back to the start's other frontier
    and ran out of time in the offices)."""
    g = generate_scenario(SPLITS["dev"].seed, 19, GenerateOptions())
    assert "kitchen" in g.text
    path = tmp_path / f"{g.name}.yaml"
    path.write_text(g.text, encoding="utf-8")
    got = testbench.run(path, record=False, out_dir=tmp_path / "run")
    assert got.success, f"stopped {got.ne:.2f} m from the goal ({got.stop_reason})"
