"""The simulator's benchmark episode drives the hall with the camera at its rate."""

from __future__ import annotations

import pytest

from testbench.bench.figures_sim import run_episode


def test_short_episode_drives_and_renders_at_5hz() -> None:
    episode = run_episode(2.0)
    assert episode["sim_s"] == pytest.approx(2.0)
    assert episode["frames"] == 10
    assert episode["distance_m"] > 0.5  # 0.6 m/s cruise after a 0.6 s ramp
    assert episode["collisions"] == 0
    assert episode["wall_s"] > 0
