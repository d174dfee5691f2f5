"""The fault schedule: activity windows, combined parameters, per-consumer seeded streams."""

from __future__ import annotations

import numpy as np
import pytest

from gcvln.types import Pose2D
from testbench.errors import BadInputError
from testbench.scenario.models import Scenario
from testbench.sim.faults import FAULT_TYPES, Fault, FaultSchedule

from .helpers import room_layout, sim


def test_windows_and_queries() -> None:
    schedule = FaultSchedule(
        [
            {"type": "camera_dropout", "probability": 0.5},
            {"type": "camera_dropout", "probability": 0.5, "start_s": 10, "duration_s": 5},
            {"type": "push", "start_s": 20, "duration_s": 0.2, "force": [0, 40, 0]},
            {"type": "sensor_stop", "sensor": "camera", "start_s": 30, "duration_s": 5},
            {"type": "depth_noise", "sigma_at_2m": 0.03},
            {"type": "depth_noise", "sigma_at_2m": 0.04},
        ],
        seed=7,
    )
    assert schedule.probability("camera_dropout", 0.0) == pytest.approx(0.5)
    assert schedule.probability("camera_dropout", 12.0) == pytest.approx(0.75)
    assert schedule.probability("camera_dropout", 15.0) == pytest.approx(0.5)
    assert schedule.push_force_n(20.1) == (0.0, 40.0, 0.0)
    assert schedule.push_force_n(20.2) == (0.0, 0.0, 0.0)
    assert schedule.sensor_stopped("camera", 34.9) and not schedule.sensor_stopped("camera", 35.0)
    assert not schedule.sensor_stopped("pose", 31.0)
    assert schedule.quadrature("depth_noise", 1.0, "sigma_at_2m") == pytest.approx(0.05)
    assert schedule.active("base_silence", 1.0) == []
    with pytest.raises(ValueError):
        schedule.active("no_such_fault", 0.0)


def test_streams_are_seeded_per_consumer() -> None:
    a, b = FaultSchedule([], seed=1), FaultSchedule([], seed=1)
    assert np.array_equal(a.rng("detector").random(5), b.rng("detector").random(5))
    assert not np.array_equal(a.rng("detector").random(5), a.rng("camera").random(5))
    assert not np.array_equal(
        a.rng("detector").random(5), FaultSchedule([], 2).rng("detector").random(5)
    )


def test_every_format_fault_parses_from_the_scenario_models() -> None:
    text = {
        "format": "testbench/v1",
        "name": "f",
        "world": {"rooms": [{"min": [0, 0], "max": [5, 5]}]},
        "robot": {"start": {"at": [1, 1]}},
        "instruction": "go",
        "goal": {"at": [3, 3]},
        "faults": [
            {"type": "camera_dropout", "probability": 0.1},
            {"type": "depth_noise", "sigma_at_2m": 0.03},
            {"type": "odometry_drift", "per_m": 0.03},
            {"type": "detector_miss", "probability": 0.2},
            {"type": "detector_false_positive", "rate_per_frame": 0.05, "label": "chair"},
            {"type": "detector_confusion", "probability": 0.3, "from": "sofa", "to": "armchair"},
            {"type": "command_latency", "latency_s": 0.1},
            {"type": "push", "start_s": 20, "duration_s": 0.2, "force": [0, 40, 0]},
            {"type": "sensor_stop", "sensor": "camera", "start_s": 30, "duration_s": 5},
            {"type": "base_silence", "start_s": 40, "duration_s": 1.0},
            {"type": "can_frame_drop", "probability": 0.05},
        ],
    }
    scenario = Scenario.model_validate(text)
    schedule = FaultSchedule(scenario.faults, seed=scenario.seed)
    assert {f.type for f in schedule.faults} == set(FAULT_TYPES)
    confusion = schedule.active("detector_confusion", 0.0)[0]
    assert (confusion["from"], confusion["to"]) == ("sofa", "armchair")
    assert schedule.active("base_silence", 40.5) and not schedule.active("base_silence", 41.0)


def test_bad_faults_are_clear_errors() -> None:
    with pytest.raises(BadInputError, match="unknown fault type 'camera_drop'"):
        Fault.from_any({"type": "camera_drop"})
    with pytest.raises(BadInputError, match="push needs force"):
        Fault.from_any({"type": "push"})


def test_camera_dropout_and_stop_drop_frames() -> None:
    faults = [
        {"type": "camera_dropout", "probability": 0.5},
        {"type": "sensor_stop", "sensor": "camera", "start_s": 2.0, "duration_s": 1.0},
    ]
    with sim(room_layout(), Pose2D(2, 2, 0), rate_hz=20.0, faults=faults, seed=5) as s:
        got = []
        for _ in range(240 * 4):
            s.step()
            frame = s.read_camera()
            if frame is not None:
                got.append(frame.stamp_s)
        in_stop = [t for t in got if 2.0 <= t < 3.0]
        assert in_stop == []
        outside = 60  # 80 frames, 20 of them in the stop
        assert 0.3 * outside < len(got) < 0.7 * outside
        assert s.camera.frames_dropped + len(got) == outside
