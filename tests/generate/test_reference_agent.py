"""The reference agent (the upper bound) reaches the goal of generated scenarios in simulation."""

from __future__ import annotations

from pathlib import Path

import pytest

import testbench
from testbench.generate import GenerateOptions, generate_set


@pytest.mark.slow
@pytest.mark.timeout(300)
def test_the_reference_agent_reaches_every_goal(tmp_path: Path) -> None:
    paths = generate_set(tmp_path / "set", 4, 1000 + 77, GenerateOptions())
    for path in paths:
        result = testbench.run(path, agent__kind="reference", record=False,
                               out_dir=tmp_path / path.stem)
        assert result.success, f"{path.name}: stopped {result.ne:.2f} m from the goal"
        assert result.stop_reason == "stopped"
