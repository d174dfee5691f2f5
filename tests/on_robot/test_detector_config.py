"""hardware.yaml's `detector` block: the example and its commented alternative load; each bad
block is one FILE:LINE line with a did-you-mean (exit 2)."""

from __future__ import annotations

from pathlib import Path

import pytest

from testbench.errors import BadInputError
from testbench.runner.on_robot.hardware_config import (
    HttpDetectorConfig,
    TorchScriptDetectorConfig,
    load_hardware_config,
    parse_hardware_config,
)
from tests.conftest import REPO_ROOT

EXAMPLE = REPO_ROOT / "robots" / "hexmove_urdf" / "hardware.yaml"

DEVICES = """\
base: {backend: can}
camera: {backend: orbbec}
pose: {backend: realsense}
"""


def test_example_has_an_http_detector() -> None:
    config = load_hardware_config(EXAMPLE)
    assert isinstance(config.detector, HttpDetectorConfig)
    assert (config.detector.url, config.detector.timeout_s, config.detector.retries) == (
        "http://127.0.0.1:8000",
        5.0,
        2,
    )
    assert config.config_dir == EXAMPLE.parent


def test_example_commented_torchscript_alternative_loads(tmp_path: Path) -> None:
    lines = EXAMPLE.read_text().splitlines()
    start = lines.index("detector:")
    alternative = lines.index("# detector:")
    uncommented = [ln[2:] for ln in lines[alternative:] if ln.startswith("# ")]
    text = "\n".join(lines[:start] + uncommented) + "\n"
    path = tmp_path / "hw.yaml"
    path.write_text(text)
    config = load_hardware_config(path)
    detector = config.detector
    assert isinstance(detector, TorchScriptDetectorConfig)
    assert detector.class_names == ["sofa", "chair", "table", "door"]
    assert (detector.device, detector.score_threshold) == ("cpu", 0.3)
    # A relative path starts at the config file's folder, an absolute one stays.
    assert detector.resolved_path(config.config_dir) == tmp_path / "models" / "detector.pt"
    assert detector.model_copy(update={"path": "/m.pt"}).resolved_path(tmp_path) == Path("/m.pt")


def test_detector_is_optional() -> None:
    assert parse_hardware_config(DEVICES, "hw.yaml").detector is None


@pytest.mark.parametrize(
    ("block", "expected"),
    [
        (
            "detector: {backend: htp, url: 'http://x'}",
            "hw.yaml:4: detector.backend: unknown detector backend 'htp' (did you mean"
            " 'http'?); known: http, torchscript",
        ),
        (
            "detector: {url: 'http://x'}",
            "hw.yaml:4: missing key 'backend' in detector (one of http, torchscript)",
        ),
        (
            "detector:\n  backend: http\n  url: http://x\n  retry: 2",
            "hw.yaml:7: unknown key 'retry' in detector (did you mean 'retries'?)",
        ),
        (
            "detector: {backend: http, url: 'ftp://x'}",
            "hw.yaml:4: detector.url: must start with http:// or https://, got 'ftp://x'",
        ),
        ("detector: {backend: http}", "hw.yaml:4: missing key 'url' in detector"),
        (
            "detector:\n  backend: http\n  url: http://x\n  timeout_s: soon",
            "hw.yaml:7: detector.timeout_s: expected a number, got 'soon'",
        ),
        (
            "detector: {backend: torchscript, path: m.pt, class_names: sofa}",
            "hw.yaml:4: detector.class_names: expected a list, got 'sofa'",
        ),
        (
            "detector:\n  backend: torchscript\n  path: m.pt\n  score_treshold: 0.5",
            "hw.yaml:7: unknown key 'score_treshold' in detector (did you mean 'score_threshold'?)",
        ),
    ],
)
def test_bad_detector_block_is_one_line(block: str, expected: str) -> None:
    with pytest.raises(BadInputError) as info:
        parse_hardware_config(DEVICES + block + "\n", "hw.yaml")
    assert info.value.exit_code == 2
    assert str(info.value).splitlines() == [expected]


def test_score_threshold_outside_0_1_and_negative_retries() -> None:
    text = (
        DEVICES
        + "detector:\n  backend: torchscript\n  path: m.pt\n  score_threshold: 1.5\n"
        + "control: {rate_hz: 10}\n"
    )
    with pytest.raises(BadInputError, match=r"hw.yaml:7: detector.score_threshold: must be less"):
        parse_hardware_config(text, "hw.yaml")
    text = DEVICES + "detector: {backend: http, url: 'http://x', retries: -1}\n"
    with pytest.raises(BadInputError, match=r"hw.yaml:4: detector.retries: must be greater"):
        parse_hardware_config(text, "hw.yaml")
