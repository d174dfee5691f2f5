"""testbench.recording.read_messages: every topic decoded, in log-time order, bad files refused."""

from __future__ import annotations

from pathlib import Path

import pytest

from testbench.errors import BadInputError
from testbench.recording import read_messages
from tests.recording.synthetic import SyntheticEpisode


def test_protobuf_and_json_topics_decode(short_recording: tuple[Path, SyntheticEpisode]) -> None:
    path, ep = short_recording
    poses = list(read_messages(path, ["/robot/pose"]))
    assert len(poses) == ep.pose_samples
    topic, t_ns, first = poses[0]
    assert (topic, t_ns, first.frame_id) == ("/robot/pose", 0, "map")
    assert first.pose.position.x == pytest.approx(ep.path_xy[0, 0])
    assert poses[1][1] == 50_000_000  # 20 Hz on simulated time
    _, _, sample = next(read_messages(path, "/eval/pose"))
    assert isinstance(sample, dict) and sample["x"] == pytest.approx(ep.path_xy[0, 0])


def test_all_topics_in_log_time_order(short_recording: tuple[Path, SyntheticEpisode]) -> None:
    path, ep = short_recording
    messages = list(read_messages(path))
    times = [t for _, t, _ in messages]
    assert times == sorted(times)
    topics = {topic for topic, _, _ in messages}
    assert {"/camera/color", "/tf", "/map", "/plan", "/eval/stop"} <= topics
    colors = [m for topic, _, m in messages if topic == "/camera/color"]
    assert len(colors) == ep.color_frames and colors[0].format == "jpeg"


def test_a_file_that_is_not_mcap_is_bad_input(tmp_path: Path) -> None:
    bad = tmp_path / "run.mcap"
    bad.write_text("not a recording")
    with pytest.raises(BadInputError, match="not an MCAP file"):
        next(read_messages(bad))
    with pytest.raises(BadInputError, match="no such file"):
        next(read_messages(tmp_path / "missing.mcap"))
