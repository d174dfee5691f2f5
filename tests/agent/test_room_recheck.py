"""A room entered and found to be another room: the agent backs off to the next candidate.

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
