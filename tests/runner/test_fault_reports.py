"""Injected faults leave a trace: result.json's `faults`, the result table, /eval/faults and the
decision log, each saying when a fault was active and what it did."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from testbench.recording import read_messages
from testbench.sim.faults import FaultSchedule

SCENARIO = """\
format: testbench/v1
name: fault_trace
seed: 3
world:
  rooms:
    - {name: room, min: [0, 0], max: [10, 4]}
  objects:
    - {class: sofa, at: [8.5, 3.3], yaw: 180}
robot:
  model: hexmove_trigger_a
  start: {at: [1.0, 2.0], yaw: 0}
instruction: Walk forward and stop near the sofa.
goal: {at: [8.0, 2.2], radius: 1.0}
agent: {kind: reference}
limits: {time_s: 12}
faults:
  - {type: sensor_stop, sensor: camera, start_s: 2, duration_s: 3}
  - {type: camera_dropout, probability: 0.3, start_s: 6}
  - {type: push, start_s: 8, duration_s: 0.2, force: [0, 20, 0]}
  - {type: depth_noise, sigma_at_2m: 0.02, start_s: 500}
"""


def test_the_schedule_counts_effects_in_each_faults_window() -> None:
    schedule = FaultSchedule(
        [
            {"type": "sensor_stop", "sensor": "camera", "start_s": 1.0, "duration_s": 2.0},
            {"type": "sensor_stop", "sensor": "pose", "start_s": 0.0},
        ]
    )
    schedule.note("sensor_stop", 1.5, "frames_withheld", sensor="camera")
    schedule.note("sensor_stop", 3.5, "frames_withheld", sensor="camera")  # after its window
    schedule.note("sensor_stop", 1.5, "samples_withheld", 4, sensor="pose")
    camera, pose = schedule.report(end_s=10.0)
    assert camera == {
        "type": "sensor_stop",
        "start_s": 1.0,
        "end_s": 3.0,
        "params": {"sensor": "camera"},
        "effects": {"frames_withheld": 1},
    }
    assert pose["end_s"] == 10.0 and pose["effects"] == {"samples_withheld": 4}
    assert schedule.report(end_s=0.5)[0]["end_s"] is None  # the run ended before it began


@pytest.mark.slow
def test_a_run_reports_every_fault_and_what_it_did(tmp_path: Path) -> None:
    scenario = tmp_path / "fault_trace.yaml"
    scenario.write_text(SCENARIO)
    out = subprocess.run(
        [sys.executable, "-m", "testbench", "run", str(scenario), "--out", str(tmp_path / "run")],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode in (0, 1), out.stderr[-2000:]
    result = json.loads((tmp_path / "run" / "result.json").read_text())
    faults = result["faults"]
    assert [f["type"] for f in faults] == ["sensor_stop", "camera_dropout", "push", "depth_noise"]
    stop, dropout, push, noise = faults
    # 5 Hz camera: the 3 s stop withholds 15 frames; the push acts for 0.2 s of 240 Hz steps
    assert (stop["start_s"], stop["end_s"], stop["effects"]) == (2.0, 5.0, {"frames_withheld": 15})
    assert dropout["end_s"] == pytest.approx(result["sim_time_s"])  # to the end of the run
    frames_after_6_s = (result["sim_time_s"] - 6.0) * 5
    assert 0 < dropout["effects"]["frames_dropped"] < frames_after_6_s  # p = 0.3
    assert push["effects"] == {"steps_pushed": 48}
    assert noise["end_s"] is None and noise["effects"] == {}
    assert "sensor_stop (camera) 2.0-5.0 s: 15 frames withheld" in out.stdout
    assert "depth_noise from 500.0 s: the run ended before it began" in out.stdout

    recorded = [
        (topic, msg)
        for topic, _, msg in read_messages(
            tmp_path / "run" / "run.mcap", topics=["/eval/faults", "/agent/events"]
        )
    ]
    marks = [(m["event"], m.get("type")) for t, m in recorded if t == "/eval/faults"]
    assert ("start", "sensor_stop") in marks and ("end", "sensor_stop") in marks
    assert marks[-1] == ("summary", None)
    summary = next(m for t, m in recorded if t == "/eval/faults" and m["event"] == "summary")
    assert summary["faults"] == faults
    logged = [json.loads(m.message) for t, m in recorded if t == "/agent/events"]
    camera_stop = {"event": "fault_start", "fault": "sensor_stop", "index": 0, "sensor": "camera"}
    assert camera_stop in logged
