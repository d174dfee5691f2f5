"""`testbench run --base can|serial`: the real HEX-STD driver against the emulated chassis."""

from __future__ import annotations

from pathlib import Path

import pytest

from testbench.runner.api import run
from testbench.runner.recording.replay import read_recording, read_topic

HALL = Path(__file__).resolve().parents[2] / "scenarios" / "hall.yaml"
SPEED_SET = 0x12


@pytest.mark.slow
@pytest.mark.parametrize("base", ["can", "serial"])
def test_hall_through_the_bus_driver(base: str, tmp_path: Path) -> None:
    # The flagship as it is (the GC-VLN agent), every command through the real driver.
    result = run(HALL, base=base, out_dir=tmp_path)
    assert result.success and result.base == base and result.collisions == 0
    recording = read_recording(tmp_path / "run.mcap")
    assert recording.message_counts["/base/frames"] > 1000
    frames = [m for _, m in read_topic(tmp_path / "run.mcap", "/base/frames")]
    speed = [f for f in frames if f["direction"] == "tx" and f["id"] & 0xFF == SPEED_SET]
    # The driver streams speed frames at 50 Hz for the whole drive, ending with a zero.
    assert len(speed) >= 45 * result.sim_time_s
    assert set(speed[-1]["data"]) == {"0"}
    assert any(f["direction"] == "rx" for f in frames)
