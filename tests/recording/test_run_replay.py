"""End to end: `testbench run` records run.mcap, and replay gives the same metrics."""

from __future__ import annotations

from pathlib import Path

import pytest

from testbench.runner.api import run
from testbench.runner.recording.replay import read_recording, replay

HALL = Path(__file__).resolve().parents[2] / "scenarios" / "hall.yaml"
METRICS = ("success", "ne", "osr", "spl", "ndtw", "sdtw", "path_length", "collisions")
TOPICS = (
    "/camera/color",
    "/camera/depth",
    "/camera/calibration",
    "/tf",
    "/robot/pose",
    "/map",
    "/objects",
    "/plan",
    "/agent/events",
)
SCHEMAS = {
    "/camera/color": "foxglove.CompressedImage",
    "/camera/depth": "foxglove.RawImage",
    "/camera/calibration": "foxglove.CameraCalibration",
    "/map": "foxglove.Grid",
    "/objects": "foxglove.SceneUpdate",
    "/plan": "foxglove.SceneUpdate",
    "/agent/events": "foxglove.Log",
}


@pytest.mark.slow
def test_hall_run_replays_to_the_same_metrics(tmp_path: Path) -> None:
    out_dir = tmp_path / "run"
    result = run(HALL, goal__radius=1.5, out_dir=out_dir)  # the flagship's own GC-VLN agent
    path = out_dir / "run.mcap"
    assert (out_dir / "topdown.png").stat().st_size > 10_000
    recording = read_recording(path)
    assert recording.message_counts["/camera/color"] > 50  # 5 Hz over the drive
    for topic in TOPICS:
        assert recording.message_counts.get(topic, 0) > 0, topic
    for topic, schema in SCHEMAS.items():
        assert recording.schema_names[topic] == schema, topic
    out = replay(path, tmp_path / "replay")
    recorded = result.to_json_dict()
    for key in METRICS:
        assert out.result[key] == pytest.approx(recorded[key], rel=1e-12, abs=1e-12), key
    assert out.result["stop_reason"] == result.stop_reason
    assert out.differences == ()
    assert out.result["goal_radius_m"] == 1.5  # the --set override was replayed
    mb_per_min = path.stat().st_size / 1e6 / (result.sim_time_s / 60.0)
    assert mb_per_min < 50.0
