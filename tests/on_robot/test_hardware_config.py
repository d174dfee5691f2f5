"""hardware.yaml: the example loads; every bad file is one FILE:LINE line per problem (exit 2)."""

from __future__ import annotations

from pathlib import Path

import pytest

from testbench.errors import BadInputError
from testbench.runner.on_robot.hardware_config import (
    CanBaseConfig,
    SerialBaseConfig,
    load_hardware_config,
    parse_hardware_config,
)
from tests.conftest import REPO_ROOT

EXAMPLE = REPO_ROOT / "robots" / "hexmove_urdf" / "hardware.yaml"

GOOD = """\
robot: hexmove_trigger_a
base:
  backend: serial
  port: /dev/ttyUSB0
camera:
  backend: orbbec
pose:
  backend: realsense
"""


def test_example_config_loads_with_its_values() -> None:
    config = load_hardware_config(EXAMPLE)
    assert isinstance(config.base, CanBaseConfig)
    assert config.base.options() == {"interface": "socketcan", "channel": "can0", "bitrate": 500000}
    assert (config.camera.width, config.camera.height, config.camera.fps) == (640, 400, 30)
    assert config.pose.backend == "realsense" and config.pose.serial_number is None
    assert config.control.rate_hz == 20.0


def test_serial_base_and_defaults() -> None:
    config = parse_hardware_config(GOOD, "hw.yaml")
    assert isinstance(config.base, SerialBaseConfig)
    assert config.base.options() == {"port": "/dev/ttyUSB0", "baud": 460800}
    assert config.camera.options()["timeout_ms"] == 100
    assert config.control.startup_timeout_s == 5.0


def _errors(text: str) -> list[str]:
    with pytest.raises(BadInputError) as info:
        parse_hardware_config(text, "hw.yaml")
    assert info.value.exit_code == 2
    return str(info.value).splitlines()


@pytest.mark.parametrize(
    ("replace", "by", "expected"),
    [
        ("  port:", "  prot:", "hw.yaml:4: unknown key 'prot' in base (did you mean 'port'?)"),
        (
            "backend: serial",
            "backend: serail",
            "hw.yaml:3: base.backend: unknown base backend"
            " 'serail' (did you mean 'serial'?); known: can, serial",
        ),
        (
            "backend: orbbec",
            "backend: orbec",
            "hw.yaml:6: camera.backend: unknown camera backend"
            " 'orbec' (did you mean 'orbbec'?); known: orbbec",
        ),
        (
            "robot: hexmove_trigger_a",
            "robto: x",
            "hw.yaml:1: unknown key 'robto' (did you mean 'robot'?)",
        ),
        ("  port: /dev/ttyUSB0\n", "", "hw.yaml:2: missing key 'port' in base"),
        (
            "  backend: serial\n",
            "",
            "hw.yaml:2: missing key 'backend' in base (one of can, serial)",
        ),
    ],
)
def test_one_line_per_problem_at_its_line(replace: str, by: str, expected: str) -> None:
    assert replace in GOOD
    assert _errors(GOOD.replace(replace, by)) == [expected]


def test_types_and_several_problems_at_once() -> None:
    text = GOOD + "control:\n  rate_hz: fast\n  startup_timeout_s: -1\n"
    text = text.replace("  port: /dev/ttyUSB0", "  port: /dev/ttyUSB0\n  baud: 4.5")
    lines = _errors(text)
    assert lines[0] == "hw.yaml:5: base.baud: expected a whole number, got 4.5"
    assert lines[1] == "hw.yaml:11: control.rate_hz: expected a number, got 'fast'"
    assert lines[2].startswith("hw.yaml:12: control.startup_timeout_s: must be greater than 0")
    assert len(lines) == 3


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (
            "",
            "hw.yaml:1: a hardware config is a mapping with base, camera, pose (the file is empty)",
        ),
        (
            "- 1\n",
            "hw.yaml:1: a hardware config is a mapping with base, camera, pose (it is not a"
            " mapping)",
        ),
        ("base: [\n", "hw.yaml:2: YAML syntax error"),
        (GOOD + "robot: again\n", "hw.yaml:9: duplicate key 'robot' (first given on line 1)"),
    ],
)
def test_unusable_files(text: str, expected: str) -> None:
    assert _errors(text)[0].startswith(expected)


def test_missing_file_names_it(tmp_path: Path) -> None:
    with pytest.raises(BadInputError, match=r"nope\.yaml: cannot read the hardware config"):
        load_hardware_config(tmp_path / "nope.yaml")
