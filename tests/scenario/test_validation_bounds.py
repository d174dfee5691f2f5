"""Values `run` used to refuse or choke on after `validate` had accepted them: validate now
rejects each at its line with exit 2, and `run` (the same checks) stops at the same message."""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

import pytest

from testbench.cli import main
from testbench.scenario import load_scenario

Case = tuple[str, str, str, str]  # (old, new, marker on the expected line, message pattern)

SENSORS = "sensors:\n  camera: {width: 320, height: 200, rate_hz: 5}\n  pose: {drift_per_m: 0.01}\n"
LONG_INSTRUCTION = "Walk down the hall. " * 101  # 2020 characters; the decomposers take 2000

CASES: dict[str, Case] = {
    "negative_count": (
        "params: {exclusion_radius_m: 1.0}",
        "params: {exclusion_radius_m: 1.0, max_solutions: -5}",
        "params:",
        r"agent parameter 'max_solutions' must be 0 or more, got -5",
    ),
    "nan_parameter": (
        "params: {exclusion_radius_m: 1.0}",
        "params: {exclusion_radius_m: .nan}",
        "params:",
        r"agent parameter 'exclusion_radius_m' must be finite, got nan",
    ),
    "list_for_a_number": (
        "params: {exclusion_radius_m: 1.0}",
        "params: {exclusion_radius_m: [1, 2]}",
        "params:",
        r"agent parameter 'exclusion_radius_m' must be a number, got list \[1, 2\]",
    ),
    "map_cell_too_small": (
        "params: {exclusion_radius_m: 1.0}",
        "params: {map_cell_m: 0.0001}",
        "params:",
        r"agent parameter 'perception\.map_cell_m' must be between 0\.01 and 1, got 0\.0001",
    ),
    "unknown_solver": (
        "params: {exclusion_radius_m: 1.0}",
        "params: {solver: simplex}",
        "params:",
        r"agent parameter 'solver\.method' \(flat: solver\): 'simplex' is not one of slsqp, raster",
    ),
    "instruction_too_long": (
        "instruction: >\n  Walk down the hall and go through the door at the end.\n"
        "  Turn left and stop next to the sofa.\n",
        f"instruction: {LONG_INSTRUCTION}\n",
        "instruction:",
        r"the instruction has 2019 characters, at most 2000 are allowed",
    ),
    "camera_rate_not_dividing": (
        "rate_hz: 5}",
        "rate_hz: 7}",
        "camera:",
        r"sensors\.camera\.rate_hz: camera rate 7 Hz does not divide the physics rate 240 Hz",
    ),
    "camera_rate_huge": (
        "rate_hz: 5}",
        "rate_hz: 1e9}",
        "camera:",
        r"sensors\.camera\.rate_hz: must be less than or equal to 240",
    ),
    "camera_rate_tiny": (
        "rate_hz: 5}",
        "rate_hz: 1e-9}",
        "camera:",
        r"one frame every 1e\+09 s is too slow for the agent's sensor_timeout_s \(10 s\)",
    ),
    "camera_slower_than_sensor_timeout": (
        "params: {exclusion_radius_m: 1.0}",
        "params: {sensor_timeout_s: 0.1}",
        "camera:",
        r"one frame every 0\.2 s is too slow for the agent's sensor_timeout_s \(0\.1 s\)",
    ),
    "camera_too_large": (
        "width: 320, height: 200",
        "width: 20000, height: 12500",
        "camera:",
        r"sensors\.camera\.width: must be less than or equal to 1920",
    ),
    "camera_too_small": (
        "width: 320, height: 200",
        "width: 2, height: 200",
        "camera:",
        r"sensors\.camera\.width: must be greater than or equal to 16",
    ),
    "false_positive_rate": (
        "  - {type: camera_dropout, probability: 0.1}",
        "  - {type: detector_false_positive, rate_per_frame: 1.0e9, label: chair}",
        "detector_false_positive",
        r"faults\.0\.rate_per_frame: must be less than or equal to 10",
    ),
    "depth_noise_huge": (
        "  - {type: camera_dropout, probability: 0.1}",
        "  - {type: depth_noise, sigma_at_2m: 1e300}",
        "depth_noise",
        r"faults\.0\.sigma_at_2m: must be less than or equal to 1",
    ),
    "drift_fault_huge": (
        "  - {type: camera_dropout, probability: 0.1}",
        "  - {type: odometry_drift, per_m: 1e300}",
        "odometry_drift",
        r"faults\.0\.per_m: must be less than or equal to 1",
    ),
    "nominal_drift_huge": (
        "pose: {drift_per_m: 0.01}",
        "pose: {drift_per_m: 1e300}",
        "pose:",
        r"sensors\.pose\.drift_per_m: must be less than or equal to 1",
    ),
    "push_huge": (
        "  - {type: camera_dropout, probability: 0.1}",
        "  - {type: push, force: [1e300, 0, 0]}",
        "type: push",
        r"faults\.0\.force\.0: must be less than or equal to 2000",
    ),
    "latency_huge": (
        "  - {type: camera_dropout, probability: 0.1}",
        "  - {type: command_latency, latency_s: 1e12}",
        "command_latency",
        r"faults\.0\.latency_s: must be less than or equal to 10",
    ),
    "name_too_long": (
        "name: hall",
        "name: " + "h" * 300,
        "name:",
        r"name: 300 characters, at most 100 are allowed",
    ),
    "time_limit_huge": (
        "goal:\n",
        "limits: {time_s: 1e300}\ngoal:\n",
        "limits:",
        r"limits\.time_s: must be less than or equal to 3600",
    ),
    "object_far_away": (
        "{class: chair, at: [6, 1]",
        "{class: chair, at: [1.0e12, 2]",
        "class: chair",
        r"world\.objects\.1\.at: \[1e\+12, 2\] is too far from the origin",
    ),
    "wall_2000_km": (
        "{from: [4, 4], to: [4, 2.5]}",
        "{from: [4, 4], to: [4, 2.0e6]}",
        "from: [4, 4]",
        r"world\.walls\.0\.to: \[4, 2e\+06\] is too far from the origin",
    ),
    "room_200_m": (
        "{name: lounge, min: [12, 0], max: [18, 8]}",
        "{name: lounge, min: [12, 0], max: [212, 200]}",
        "name: lounge",
        r"the world spans 212\.1 x 200\.1 m .*at most 500 m a side and 10000 m\^2",
    ),
    "corridor_600_m": (
        "{name: lounge, min: [12, 0], max: [18, 8]}",
        "{name: lounge, min: [12, 0], max: [612, 8]}",
        "name: lounge",
        r"the world spans 612\.1 x 8\.1 m",
    ),
    "object_outside_rooms": (
        "{class: sofa, at: [16, 6.5], yaw: 180}",
        "{class: sofa, at: [25, 6.5], yaw: 180}",
        "class: sofa",
        r"world\.objects\.0 \(sofa at \[25, 6\.5\]\) is outside every room",
    ),
}


@pytest.fixture
def full_text(valid_text: str) -> str:
    """The valid text with a sensors block, so camera and pose values have a line."""
    return valid_text.replace("agent:\n", SENSORS + "agent:\n")


def validate(path: Path, command: str = "validate") -> tuple[int, list[str]]:
    err = io.StringIO()
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
        code = main([command, str(path)] + (["--no-record"] if command == "run" else []))
    return code, err.getvalue().splitlines()


def write_case(tmp_path: Path, text: str, case: Case) -> tuple[Path, int]:
    old, new, marker, _ = case
    assert old in text, old
    bad = text.replace(old, new, 1)
    path = tmp_path / "bad.yaml"
    path.write_text(bad, encoding="utf-8")
    return path, next(i for i, s in enumerate(bad.splitlines(), 1) if marker in s)


def test_the_full_text_validates(tmp_path: Path, full_text: str) -> None:
    path = tmp_path / "ok.yaml"
    path.write_text(full_text)
    assert validate(path) == (0, [])


@pytest.mark.parametrize("name", sorted(CASES))
def test_validate_rejects_at_the_line(name: str, tmp_path: Path, full_text: str) -> None:
    path, line = write_case(tmp_path, full_text, CASES[name])
    code, lines = validate(path)
    assert code == 2
    assert lines and all(re.match(re.escape(str(path)) + r":\d+: \S", s) for s in lines), lines
    matching = [s for s in lines if re.search(CASES[name][3], s)]
    assert matching, lines
    assert matching[0].startswith(f"{path}:{line}: "), (matching[0], line)


@pytest.mark.parametrize("name", ["camera_rate_tiny", "name_too_long", "object_far_away"])
def test_run_stops_at_the_same_check(name: str, tmp_path: Path, full_text: str) -> None:
    path, line = write_case(tmp_path, full_text, CASES[name])
    code, lines = validate(path, "run")
    assert code == 2
    assert lines[0].startswith(f"testbench run: {path}:{line}: "), lines
    assert re.search(CASES[name][3], lines[0])


def test_numbers_with_an_exponent_are_numbers(tmp_path: Path, full_text: str) -> None:
    text = full_text.replace("goal:\n", "limits: {time_s: 1.2e2, distance_m: 1e3}\ngoal:\n")
    path = tmp_path / "exp.yaml"
    path.write_text(text)
    scenario = load_scenario(path)
    assert (scenario.limits.time_s, scenario.limits.distance_m) == (120.0, 1000.0)
