"""End to end: a real episode recorded through the runner's hook replays to the same metrics."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from testbench.runner.recorder import RunRecorder
from testbench.runner.replay import read_recording, replay

HALL = Path(__file__).resolve().parents[2] / "scenarios" / "hall.yaml"
METRICS = ("success", "ne", "osr", "spl", "ndtw", "sdtw", "path_length", "collisions")


@pytest.mark.slow
def test_hall_run_replays_to_the_same_metrics(tmp_path: Path) -> None:
    from testbench.runner.episode import run_episode
    from testbench.scenario import load_scenario

    overrides = ["goal.radius=1.5"]
    scenario = load_scenario(HALL, overrides)
    path = tmp_path / "run.mcap"

    def factory(ctx: Any, sim: Any) -> RunRecorder:
        return RunRecorder.open(
            path,
            scenario_name=scenario.name,
            scenario_source=HALL.read_text(),
            overrides=overrides,
            seed=ctx.seed,
            agent=scenario.agent.kind,
            start=ctx.start,
            scenario_file=HALL.name,
        )

    result, trace, _ = run_episode(scenario, recorder_factory=factory)
    recording = read_recording(path)
    assert recording.path_xy.tolist() == [list(p) for p in trace.path_xy]
    assert recording.message_counts["/camera/color"] > 50  # 5 Hz over the drive
    out = replay(path, tmp_path / "replay")
    run = result.to_json_dict()
    for key in METRICS:
        assert out.result[key] == pytest.approx(run[key], rel=1e-12, abs=1e-12), key
    assert out.result["stop_reason"] == result.stop_reason
    assert out.differences == ()
    assert out.result["goal_radius_m"] == 1.5  # the --set override was replayed
    mb_per_min = path.stat().st_size / 1e6 / (result.sim_time_s / 60.0)
    assert mb_per_min < 50.0
