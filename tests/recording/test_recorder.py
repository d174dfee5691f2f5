"""EpisodeRecorder: topics, schemas, counts, simulated log times, decoded content, size."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import pytest
from mcap.reader import make_reader

from gcvln.types import Pose2D
from testbench.runner.recording.recorder import (
    EpisodeRecorder,
    RecorderConfig,
    depth_to_mm,
    matrix_quaternion,
    occupancy_values,
)
from testbench.runner.recording.replay import read_topic
from tests.recording.synthetic import CAMERA, SyntheticEpisode, record_synthetic

EXPECTED_SCHEMAS = {
    "/camera/color": "foxglove.CompressedImage",
    "/camera/depth": "foxglove.RawImage",
    "/camera/calibration": "foxglove.CameraCalibration",
    "/tf": "foxglove.FrameTransforms",
    "/robot/pose": "foxglove.PoseInFrame",
    "/map": "foxglove.Grid",
    "/objects": "foxglove.SceneUpdate",
    "/plan": "foxglove.SceneUpdate",
    "/agent/events": "foxglove.Log",
    "/base/frames": "testbench.BusFrame",
    "/eval/pose": "testbench.PoseSample",
    "/cmd_vel": "testbench.Twist",
}


def _summary(path: Path) -> Any:
    with path.open("rb") as handle:
        return make_reader(handle).get_summary()


def test_topics_have_the_design_schemas(short_recording: tuple[Path, SyntheticEpisode]) -> None:
    path, _ = short_recording
    summary = _summary(path)
    assert summary is not None
    by_topic = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}
    for topic, schema in EXPECTED_SCHEMAS.items():
        assert by_topic.get(topic) == schema, topic
    encodings = {c.topic: c.message_encoding for c in summary.channels.values()}
    assert encodings["/camera/color"] == "protobuf"
    assert encodings["/base/frames"] == "json"


def test_message_counts_follow_the_rates(short_recording: tuple[Path, SyntheticEpisode]) -> None:
    path, ep = short_recording
    summary = _summary(path)
    assert summary is not None and summary.statistics is not None
    counts = {
        summary.channels[cid].topic: n
        for cid, n in summary.statistics.channel_message_counts.items()
    }
    assert counts["/camera/color"] == ep.color_frames == 61  # 12 s at 5 Hz, both ends
    assert counts["/camera/calibration"] == ep.color_frames
    assert counts["/robot/pose"] == counts["/eval/pose"] == ep.pose_samples == 241
    assert counts["/camera/depth"] == 13  # thinned to 1 Hz: t = 0, 1, ..., 12
    assert counts["/map"] == 7  # 0.5 Hz
    assert counts["/eval/collision"] == 2
    assert counts["/base/frames"] == 50
    assert counts["/cmd_vel"] == ep.pose_samples  # one command per control step
    assert counts["/tf"] == ep.pose_samples + ep.color_frames


def test_log_times_are_simulated_time(short_recording: tuple[Path, SyntheticEpisode]) -> None:
    path, ep = short_recording
    summary = _summary(path)
    assert summary is not None and summary.statistics is not None
    assert summary.statistics.message_start_time == 0
    assert summary.statistics.message_end_time == round(ep.duration_s * 1e9)
    times = [t for t, _ in read_topic(path, "/robot/pose")]
    assert times[1] == pytest.approx(0.05)
    _, first = next(read_topic(path, "/robot/pose"))
    assert first.frame_id == "map"


def test_images_and_calibration_decode(short_recording: tuple[Path, SyntheticEpisode]) -> None:
    path, _ = short_recording
    _, color = next(read_topic(path, "/camera/color"))
    assert color.format == "jpeg" and color.frame_id == "camera"
    image = cv2.imdecode(np.frombuffer(color.data, np.uint8), cv2.IMREAD_COLOR)
    assert image is not None
    assert image.shape == (CAMERA.height, CAMERA.width, 3)
    _, depth = next(read_topic(path, "/camera/depth"))
    assert (depth.encoding, depth.width, depth.height, depth.step) == ("16UC1", 320, 200, 640)
    mm = np.frombuffer(depth.data, "<u2").reshape(200, 320)
    assert 3900 <= int(np.median(mm[:40])) <= 4100  # the synthetic wall at 4 m
    _, calib = next(read_topic(path, "/camera/calibration"))
    assert list(calib.K) == pytest.approx([160.0, 0.0, 160.0, 0.0, 160.0, 100.0, 0.0, 0.0, 1.0])


def test_tf_chain_and_camera_mount(short_recording: tuple[Path, SyntheticEpisode]) -> None:
    path, _ = short_recording
    pairs = set()
    mount = None
    for _, msg in read_topic(path, "/tf"):
        for tf in msg.transforms:
            pairs.add((tf.parent_frame_id, tf.child_frame_id))
            if tf.child_frame_id == "camera":
                mount = tf
    assert pairs == {("map", "odom"), ("odom", "base_link"), ("base_link", "camera")}
    assert mount is not None
    # The synthetic mast: 0.1 m ahead, 0.88 m up, optical axes (z forward = base x).
    assert (mount.translation.x, mount.translation.z) == pytest.approx((0.1, 0.88), abs=1e-9)
    q = (mount.rotation.x, mount.rotation.y, mount.rotation.z, mount.rotation.w)
    assert q == pytest.approx((-0.5, 0.5, -0.5, 0.5), abs=1e-9)


def test_map_grid_and_json_topics(short_recording: tuple[Path, SyntheticEpisode]) -> None:
    path, _ = short_recording
    _, grid = next(read_topic(path, "/map"))
    assert grid.column_count == 400 and grid.cell_size.x == pytest.approx(0.05)
    cells = np.frombuffer(grid.data, np.int8)
    assert cells.size == 200 * 400 and set(np.unique(cells)) <= {-1, 0, 100}
    _, frame = next(read_topic(path, "/base/frames"))
    assert frame == {"stamp_s": 0.0, "direction": "tx", "id": 0x01110112, "data": "00000000"}
    events = [msg for _, msg in read_topic(path, "/agent/events")]
    assert '"event": "waypoint_reached"' in events[0].message


def test_two_recorders_in_one_process_stay_apart(tmp_path: Path) -> None:
    a = EpisodeRecorder(tmp_path / "a.mcap", scenario_name="a", scenario_source="name: a\n")
    b = EpisodeRecorder(tmp_path / "b.mcap", scenario_name="b", scenario_source="name: b\n")
    for i in range(5):
        a.record_pose(i * 0.1, Pose2D(i, 0, 0))
    b.record_pose(0.0, Pose2D(9, 9, 0))
    a.close()
    b.close()
    a_x = [m["x"] for _, m in read_topic(tmp_path / "a.mcap", "/eval/pose")]
    b_x = [m["x"] for _, m in read_topic(tmp_path / "b.mcap", "/eval/pose")]
    assert a_x == [0, 1, 2, 3, 4] and b_x == [9]


def test_rejects_negative_time_and_writes_after_close(tmp_path: Path) -> None:
    rec = EpisodeRecorder(tmp_path / "r.mcap", scenario_name="r", scenario_source="")
    with pytest.raises(ValueError, match="finite and >= 0"):
        rec.record_pose(-1.0, Pose2D())
    rec.close()
    with pytest.raises(RuntimeError, match="closed"):
        rec.record_pose(1.0, Pose2D())


def test_helpers() -> None:
    assert depth_to_mm(np.array([[0.0, 1.2345, np.nan, 70.0]])).tolist() == [[0, 1234, 0, 65535]]
    occ = occupancy_values(np.array([True, False, False]), np.array([True, True, False]))
    assert occ.tolist() == [100, 0, -1]
    yaw = 2.5
    c, s = math.cos(yaw), math.sin(yaw)
    q = matrix_quaternion(np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]))
    assert q == pytest.approx((0, 0, math.sin(yaw / 2), math.cos(yaw / 2)))


@pytest.mark.slow
def test_a_simulated_minute_stays_under_50_mb(tmp_path: Path) -> None:
    path = tmp_path / "minute.mcap"
    ep = record_synthetic(path, 60.0)
    mb_per_min = path.stat().st_size / 1e6 / (ep.duration_s / 60.0)
    assert ep.color_frames == 301
    assert mb_per_min < 50.0
    # Even with depth at the camera rate (no thinning) the budget holds at 320x200.
    full = tmp_path / "full.mcap"
    record_synthetic(full, 20.0, options=RecorderConfig(depth_rate_hz=None, map_rate_hz=None))
    assert full.stat().st_size / 1e6 * 3.0 < 50.0
