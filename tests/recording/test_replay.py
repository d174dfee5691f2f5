"""Replay: the recording read back gives the metrics computed directly from the same episode."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from gcvln.types import Pose2D
from testbench.errors import BadInputError
from testbench.runner.evaluation.metrics import episode_metrics
from testbench.runner.recording.recorder import EpisodeRecorder
from testbench.runner.recording.replay import (
    EpisodeTruth,
    episode_truth,
    metrics_differences,
    read_recording,
    recompute_metrics,
    replay,
)
from testbench.scenario import parse_scenario
from tests.recording.synthetic import SCENARIO_YAML, SyntheticEpisode, record_synthetic


def _euclidean_truth() -> EpisodeTruth:
    goal = np.array([16.0, 5.5])
    return EpisodeTruth(
        goal_distance=lambda p: np.linalg.norm(np.asarray(p).reshape(-1, 2) - goal, axis=1),
        reference_xy=np.array([[1.0, 2.0], [12.0, 2.0], [16.0, 5.5]]),
        shortest_path_m=15.0,
        success_radius_m=1.0,
        goal_xy=(16.0, 5.5),
        start=Pose2D(1.0, 2.0, 0.0),
    )


def test_recording_reads_back_exactly(short_recording: tuple[Path, SyntheticEpisode]) -> None:
    path, ep = short_recording
    rec = read_recording(path)
    assert rec.complete
    assert np.array_equal(rec.path_xy, ep.path_xy)  # JSON floats round-trip bit for bit
    assert rec.scenario_source == SCENARIO_YAML
    assert (rec.seed, rec.overrides, rec.agent) == (3, ("goal.radius=1.0",), "synthetic")
    assert rec.stop_reason == "stopped" and rec.agent_stopped
    assert rec.collision_times_s == (3.0, 7.5)
    assert rec.result is not None and rec.result["collisions"] == 2


def test_plan_is_moved_from_odom_into_map(short_recording: tuple[Path, SyntheticEpisode]) -> None:
    rec = read_recording(short_recording[0])
    plan = rec.final_plan()
    assert plan is not None and plan.frame_id == "map"
    # synthetic odom = map - (1, 2) + drift 0.01 m/s * t along x; the plan is at t = 12 s.
    assert plan.waypoints[0].xy == pytest.approx((11.0 + 1.0 - 0.12, 0.0 + 2.0), abs=1e-9)
    assert plan.backtracks[0].to_xy == plan.waypoints[0].xy


def test_metrics_equal_a_direct_computation(short_recording: tuple[Path, SyntheticEpisode]) -> None:
    path, ep = short_recording
    truth = _euclidean_truth()
    direct = episode_metrics(
        ep.path_xy, truth.reference_xy, truth.goal_distance, 15.0, 1.0, True, ep.collisions
    )
    assert recompute_metrics(read_recording(path), truth) == direct


def test_replay_with_the_embedded_scenario(
    short_recording: tuple[Path, SyntheticEpisode], tmp_path: Path
) -> None:
    path, ep = short_recording
    scenario = parse_scenario(SCENARIO_YAML, "synthetic.yaml", ["goal.radius=1.0"])
    truth = episode_truth(scenario)
    direct = episode_metrics(
        ep.path_xy,
        truth.reference_xy,
        truth.goal_distance,
        truth.shortest_path_m,
        truth.success_radius_m,
        True,
        ep.collisions,
    )
    out = replay(path, tmp_path / "replayed")
    assert out.metrics == direct
    assert 15.0 < truth.shortest_path_m < 18.0  # along the hall, through the door
    written = json.loads((tmp_path / "replayed" / "result.json").read_text())
    assert written["ne"] == pytest.approx(direct.ne)
    assert written["collisions"] == 2 and written["stop_reason"] == "stopped"
    assert written["success"] is direct.success
    assert out.differences == ()  # success and collisions match the recorded result


def test_a_limit_is_not_a_success(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    record_synthetic(path, 4.0, collisions_at_s=(), stop_reason="time_limit")
    rec = read_recording(path)
    truth = _euclidean_truth()
    ended_near_goal = EpisodeTruth(**{**truth.__dict__, "success_radius_m": 100.0})
    metrics = recompute_metrics(rec, ended_near_goal)
    assert metrics.osr and not metrics.success and metrics.spl == 0.0
    assert metrics.collisions == 0


def test_differences_are_reported() -> None:
    assert metrics_differences({"ne": 1.0, "success": True}, {"ne": 1.5, "success": True}) == ["ne"]
    assert metrics_differences({"ne": None}, {"ne": None}) == []


def test_bad_inputs(tmp_path: Path) -> None:
    with pytest.raises(BadInputError, match="no such file"):
        read_recording(tmp_path / "missing.mcap")
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not an mcap at all")
    with pytest.raises(BadInputError, match="not an MCAP file"):
        read_recording(junk)
    import foxglove

    ctx = foxglove.Context()
    plain = tmp_path / "plain.mcap"
    writer = foxglove.open_mcap(plain, context=ctx)
    foxglove.Channel("/x", context=ctx).log({"a": 1}, log_time=0)
    writer.close()
    with pytest.raises(BadInputError, match="without the embedded scenario"):
        read_recording(plain)
    empty = tmp_path / "empty.mcap"
    EpisodeRecorder(empty, scenario_name="e", scenario_source=SCENARIO_YAML).close()
    with pytest.raises(BadInputError, match="no /eval/pose"):
        recompute_metrics(read_recording(empty), _euclidean_truth())


def test_a_truncated_recording_is_read_up_to_its_end(
    short_recording: tuple[Path, SyntheticEpisode], tmp_path: Path
) -> None:
    data = short_recording[0].read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) - 4096])  # summary and footer lost
    rec = read_recording(cut)
    assert not rec.complete
    assert len(rec.poses) > 0 and rec.scenario_source == SCENARIO_YAML


def test_the_runs_own_stop_flag_and_collision_count_win(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    with EpisodeRecorder(path, scenario_name="s", scenario_source=SCENARIO_YAML) as rec:
        rec.record_pose(0.0, Pose2D(15.9, 5.5, 0.0))
        rec.record_collision(0.0)
        rec.record_stop(0.05, "stopped", agent_stopped=False, collisions=4)
    recording = read_recording(path)
    metrics = recompute_metrics(recording, _euclidean_truth())
    assert metrics.collisions == 4
    assert metrics.osr and not metrics.success  # inside the radius, but not the agent's stop
