"""The simulator's bench figures: the agent's real-time factor comes from a real flagship run."""

from __future__ import annotations

import pytest

from testbench.bench import figures_sim


@pytest.mark.slow
def test_agent_episode_is_the_flagship_run_to_its_end() -> None:
    agent = figures_sim.agent_episode()
    # the flagship ends at its goal after about 55 simulated seconds (result.json's sim_time_s)
    assert agent["success"] is True
    assert 30.0 < agent["sim_s"] < 120.0
    assert agent["wall_s"] > 0.0
    assert agent["cpu_s"] > 0.0
