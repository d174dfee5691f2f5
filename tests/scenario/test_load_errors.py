"""Every kind of bad scenario the format page names is rejected with FILE:LINE: message."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from testbench.errors import ScenarioError
from testbench.scenario import ScenarioLoadError, load_scenario

Case = tuple[str, str, str, str]  # (old, new, marker on the expected line, message pattern)

CASES: dict[str, Case] = {
    "yaml_syntax": (
        "  at: [16, 5.5]\n  radius",
        "  at: [16, 5.5]\n   radius",
        "   radius: 1.0",
        r"YAML syntax error",
    ),
    "unknown_key": (
        "color: [0.6",
        "colour: [0.6",
        "colour:",
        r"unknown key 'colour' in world\.objects\.2 \(did you mean 'color'\?\)",
    ),
    "unknown_top_key": (
        "goal:\n",
        "gaol:\n",
        "gaol:",
        r"unknown key 'gaol' \(did you mean 'goal'\?\)",
    ),
    "wrong_type": (
        "width: 1.0",
        "width: wide",
        "width: wide",
        r"width: expected a number, got 'wide'",
    ),
    "wrong_type_bool": ("leaf: true", "leaf: 3", "leaf: 3", r"leaf: expected true or false"),
    "unknown_class": (
        "class: sofa",
        "class: sofaa",
        "class: sofaa",
        r"unknown object class 'sofaa' \(did you mean 'sofa'\?\)",
    ),
    "class_by_synonym": ("class: sofa", "class: couch", "class: couch", r"did you mean 'sofa'"),
    "unknown_model": (
        "model: hexmove_trigger_a",
        "model: hexmove_triger_a",
        "model: hexmove_triger_a",
        r"unknown robot model 'hexmove_triger_a' \(did you mean 'hexmove_trigger_a'\?\)",
    ),
    "door_not_on_wall": (
        "at: [12, 2], width",
        "at: [11, 2], width",
        "at: [11, 2]",
        r"door at \[11, 2\].* is not on any wall",
    ),
    "start_on_wall": (
        "start: {at: [1, 2]",
        "start: {at: [0.2, 2]",
        "start: {at",
        r"footprint \(radius 0\.37 m.*overlaps wall",
    ),
    "start_on_object": (
        "start: {at: [1, 2]",
        "start: {at: [6, 1.6]",
        "start: {at",
        r"overlaps chair_left",
    ),
    "goal_outside": (
        "  at: [16, 5.5]",
        "  at: [30, 2]",
        "  at: [30, 2]",
        r"goal \[30, 2\] is outside the world",
    ),
    "goal_in_object": (
        "  at: [16, 5.5]",
        "  at: [16, 6.4]",
        "  at: [16, 6.4]",
        r"goal \[16, 6.4\] is unreachable.*sofa_1",
    ),
    "goal_walled_off": (
        "    - {name: lounge, min: [12, 0], max: [18, 8]}",
        "    - {name: lounge, min: [12, 0], max: [18, 8]}\n"
        "    - {name: closet, min: [18, 0], max: [21, 3]}",
        "  at: [19.5, 1.5]",
        r"unreachable from the start",
    ),
    "empty_instruction": (
        "instruction: >\n  Walk down the hall and go through the door at the end.\n"
        "  Turn left and stop next to the sofa.\n",
        'instruction: "   "\n',
        "instruction:",
        r"the instruction is empty",
    ),
    "missing_key": ("  at: [16, 5.5]\n", "", "goal:", r"missing key 'at' in goal"),
    "unknown_param": (
        "exclusion_radius_m: 1.0",
        "exclusion_radus_m: 1.0",
        "params:",
        r"unknown agent parameter 'exclusion_radus_m' \(did you mean 'exclusion_radius_m'\?\)",
    ),
    "unknown_agent_kind": (
        "kind: reference",
        "kind: referense",
        "kind: referense",
        r"did you mean 'reference'",
    ),
    "unknown_fault": (
        "type: camera_dropout",
        "type: camera_dropuot",
        "camera_dropuot",
        r"unknown fault type 'camera_dropuot' \(did you mean 'camera_dropout'\?\)",
    ),
    "fault_field": (
        "probability: 0.1}",
        "probability: 1.5}",
        "probability: 1.5",
        r"probability: must be less than or equal to 1",
    ),
    "sensor_stop_sensor": (
        "sensor: camera",
        "sensor: lidar",
        "sensor: lidar",
        r"'lidar' is not one of camera, pose",
    ),
    "duplicate_key": (
        "seed: 7\n",
        "seed: 7\nseed: 8\n",
        "seed: 8",
        r"duplicate key 'seed' \(first given on line 3\)",
    ),
    "bad_name": ("name: hall", "name: Hall Way", "name: Hall", r"name: 'Hall Way' does not match"),
    "room_order": (
        "max: [12, 4]",
        "max: [0, 4]",
        "name: hall,",
        r"room max \[0\.0, 4\.0\] must be greater than min",
    ),
}


def write_variant(tmp_path: Path, text: str, case: Case) -> tuple[Path, int]:
    old, new, marker, _ = case
    assert old in text, old
    if case is CASES["goal_walled_off"]:
        text = text.replace("  at: [16, 5.5]", "  at: [19.5, 1.5]")
    bad = text.replace(old, new, 1)
    path = tmp_path / "bad.yaml"
    path.write_text(bad)
    line = next(i for i, s in enumerate(bad.splitlines(), 1) if marker in s)
    return path, line


def test_the_valid_text_loads(tmp_path: Path, valid_text: str) -> None:
    path = tmp_path / "ok.yaml"
    path.write_text(valid_text)
    scenario = load_scenario(path)
    assert scenario.source_path == path
    assert scenario.goal.radius == 1.0 and scenario.limits.time_s == 300.0
    assert scenario.sensors.camera.width == 320 and scenario.agent.decomposer == "rules"
    assert scenario.world is not None and scenario.world.objects[2].size == (1.2, 0.8, 0.75)


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_file_is_rejected_at_its_line(name: str, tmp_path: Path, valid_text: str) -> None:
    path, line = write_variant(tmp_path, valid_text, CASES[name])
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    message = str(err.value)
    assert err.value.exit_code == 2
    first = message.splitlines()[0]
    assert first.startswith(f"{path}:{line}: "), (first, line)
    assert re.search(CASES[name][3], message), message


def test_all_schema_errors_are_reported_together(tmp_path: Path, valid_text: str) -> None:
    bad = valid_text.replace("width: 1.0", "width: wide").replace("yaw: 90", "yaw: left")
    path = tmp_path / "two.yaml"
    path.write_text(bad)
    with pytest.raises(ScenarioLoadError) as err:
        load_scenario(path)
    assert len(err.value.issues) == 2
    assert [i.line for i in err.value.issues] == [9, 14]


def test_missing_file_is_a_scenario_error(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match="cannot read"):
        load_scenario(tmp_path / "nope.yaml")


def test_non_mapping_and_empty_files_are_rejected(tmp_path: Path) -> None:
    for text, pattern in (("- a\n- b\n", "mapping of keys"), ("", "empty"), ("# only\n", "empty")):
        path = tmp_path / "x.yaml"
        path.write_text(text)
        with pytest.raises(ScenarioError, match=pattern):
            load_scenario(path)


def test_unsupported_format_version(tmp_path: Path, valid_text: str) -> None:
    path = tmp_path / "v2.yaml"
    path.write_text(valid_text.replace("testbench/v1", "testbench/v2"))
    with pytest.raises(ScenarioError, match=r":1: format 'testbench/v2' is not supported"):
        load_scenario(path)
