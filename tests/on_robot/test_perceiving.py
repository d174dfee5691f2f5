"""GC-VLN and landmark agents on the robot with the configured detector: an HTTP detection server
on 127.0.0.1, the emulated CAN chassis, a fake camera and pose; the pre-flight detector check
(server down: exit 3 and nothing moved; a model file that does not load: exit 2)."""

from __future__ import annotations

import argparse
import io
import json
import math
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from gcvln.agent import LandmarkAgent
from gcvln.config import AgentConfig
from gcvln.types import Twist
from testbench.cli.on_robot import run_on_robot
from testbench.errors import BadInputError, DriverError, MissingDependencyError
from testbench.robot_model import find_robot
from testbench.runner.on_robot import (
    ServicedDetector,
    build_on_robot_agent,
    describe_plan,
    open_detector,
    probe_frame,
)
from testbench.runner.on_robot.hardware_config import load_hardware_config, parse_hardware_config
from testbench.scenario import parse_scenario
from tests.conftest import REPO_ROOT
from tests.on_robot.detection_server import ServerState, closed_port_url, detection_server
from tests.on_robot.harness import EmulatedOpener

EXAMPLE = REPO_ROOT / "robots" / "hexmove_urdf" / "hardware.yaml"

SCENARIO = """\
format: testbench/v1
name: lab_sofa
robot:
  model: hexmove_trigger_a
  start: {at: [1, 1], yaw: 0}
instruction: Walk to the sofa and stop next to it.
goal: {at: [4, 1], radius: 0.5}
limits: {time_s: 6, distance_m: 20}
agent: {kind: gcvln}
"""


def _hardware(tmp_path: Path, url: str) -> Path:
    text = EXAMPLE.read_text().replace("http://127.0.0.1:8000", url)
    assert url in text
    path = tmp_path / "hw.yaml"
    path.write_text(text)
    return path


def _args(tmp_path: Path, hardware: Path, scenario: str = SCENARIO) -> argparse.Namespace:
    path = tmp_path / "scenario.yaml"
    path.write_text(scenario)
    return argparse.Namespace(
        scenario=str(path), hardware=str(hardware), yes=True, out=str(tmp_path / "out"),
        overrides=[], seed=None,
    )  # fmt: skip


def _never_opened(*args: Any) -> Any:
    raise AssertionError("must not open devices")


def test_gcvln_on_the_robot_scans_in_place_and_stops_at_the_time_limit(tmp_path: Path) -> None:
    opener = EmulatedOpener()
    robot = opener.robot
    out = io.StringIO()
    with detection_server(ServerState(labels=("sofa",))) as (url, server):
        try:
            code = run_on_robot(
                _args(tmp_path, _hardware(tmp_path, url)), stdin=io.StringIO(""), stdout=out,
                stderr=io.StringIO(), opener=opener, clock=robot.clock, waiter=robot.waiter,
            )  # fmt: skip
        finally:
            opener.close()
    assert code == 0 and opener.calls == 1
    assert f"detector:    http {url} (timeout 5 s, 2 retries)" in out.getvalue()
    data = json.loads((tmp_path / "out" / "result.json").read_text())
    assert data["agent"] == "gcvln" and data["stop_reason"] in ("time_limit", "search_bound")
    # It ends on its own budget (0.8 of the 6 s limit: search_bound) or at the limit.
    assert data["fault"] is None and 4.5 <= data["sim_time_s"] <= 6.2
    # The first request is the pre-flight probe (a tiny image); then one per camera frame
    # (5 Hz on the manual clock), each prompted with the instruction's object.
    assert server.image_shapes[0] == (32, 32, 3)
    frames = server.requests[1:]
    assert abs(len(frames) - data["camera_frames"]) <= 1 and len(frames) >= 20
    assert all("sofa." in r["text_prompt"] for r in frames)
    assert set(server.image_shapes[1:]) == {(10, 16, 3)}
    # Scanning: it turned in place (yaw swept, position within a few cm of the start).
    poses = json.loads((tmp_path / "out" / "trace.json").read_text())["poses"]
    yaw = np.unwrap([p["yaw"] for p in poses])
    assert float(np.ptp(yaw)) > 1.0
    xy = np.array([[p["x"], p["y"]] for p in poses])
    assert float(np.max(np.linalg.norm(xy - [1.0, 1.0], axis=1))) < 0.1
    # Stopped safely: zero at the driver and at the chassis, the base closed, at rest.
    assert robot.rig.driver.commanded == Twist() and not robot.rig.driver.is_open
    assert robot.rig.chassis.commanded_twist == Twist() and robot.plant.measured() == Twist()
    assert robot.camera.closed and robot.pose.closed


def test_landmark_agent_is_built_with_the_configured_detector(tmp_path: Path) -> None:
    scenario = parse_scenario(SCENARIO.replace("kind: gcvln", "kind: landmark"))
    with detection_server() as (url, _):
        config = load_hardware_config(_hardware(tmp_path, url))
        assert config.detector is not None
        detector = open_detector(config.detector, config.config_dir)
    agent = build_on_robot_agent(scenario, find_robot("hexmove_trigger_a"), AgentConfig(), detector)
    assert isinstance(agent, LandmarkAgent) and agent.target == "sofa"
    assert agent.budget.time_s == pytest.approx(0.8 * 6.0)


def test_server_down_exits_3_with_one_line_before_anything_opens(tmp_path: Path) -> None:
    url = closed_port_url()
    with pytest.raises(DriverError) as info:
        run_on_robot(
            _args(tmp_path, _hardware(tmp_path, url)), stdin=io.StringIO(""),
            stdout=io.StringIO(), stderr=io.StringIO(), opener=_never_opened,
        )  # fmt: skip
    message = str(info.value)
    assert info.value.exit_code == 3 and len(message.splitlines()) == 1
    assert message.startswith("detector not answering: detection server at " + url)
    assert "nothing was started" in message and "detector.url in" in message
    assert not (tmp_path / "out").exists()


def test_cli_server_down_on_the_fake_robot_exits_3_and_nothing_moves(tmp_path: Path) -> None:
    """Through the real CLI with the fake robot (stand-in SDKs, emulated chassis on virtual CAN)."""
    hw = _hardware(tmp_path, closed_port_url())
    channel = f"perceiving-{time.monotonic_ns()}"
    hw.write_text(
        hw.read_text()
        .replace("interface: socketcan", "interface: virtual")
        .replace("channel: can0", f"channel: {channel}")
    )
    scenario = tmp_path / "s.yaml"
    scenario.write_text(SCENARIO)
    proc = subprocess.run(
        [sys.executable, "-m", "tests.on_robot.fake_robot", channel, "run", str(scenario),
         "--hardware", str(hw), "--yes", "--out", str(tmp_path / "out")],
        capture_output=True, text=True, cwd=REPO_ROOT, timeout=60, stdin=subprocess.DEVNULL,
    )  # fmt: skip
    assert proc.returncode == 3, proc.stderr
    errors = [ln for ln in proc.stderr.splitlines() if ln.startswith("testbench run:")]
    assert len(errors) == 1 and "detector not answering" in errors[0]
    assert "Traceback" not in proc.stderr and "on-robot run of" not in proc.stdout
    assert "fake robot: chassis commanded 0.000 0.000 0.000" in proc.stdout
    assert not (tmp_path / "out").exists()


def test_perceiving_agent_without_detector_block_is_refused(tmp_path: Path) -> None:
    lines = EXAMPLE.read_text().splitlines()
    hw = tmp_path / "hw.yaml"
    hw.write_text("\n".join(lines[: lines.index("detector:")]) + "\n")
    with pytest.raises(BadInputError, match=r"lab_sofa: on the robot: agent 'gcvln' needs a"):
        run_on_robot(_args(tmp_path, hw), opener=_never_opened)


def test_torchscript_file_missing_is_exit_2(tmp_path: Path) -> None:
    text = EXAMPLE.read_text().replace("  backend: http", "  backend: torchscript\n  path: nope.pt")
    text = text.replace("  url: http://127.0.0.1:8000", "")
    text = "\n".join(
        ln for ln in text.splitlines() if not ln.startswith(("  timeout_s", "  retries"))
    )
    hw = tmp_path / "hw.yaml"
    hw.write_text(text + "\n")
    args = _args(tmp_path, hw)
    with pytest.raises((BadInputError, MissingDependencyError)) as info:
        run_on_robot(args, opener=_never_opened)
    assert info.value.exit_code == 2 and len(str(info.value).splitlines()) == 1
    if not isinstance(info.value, MissingDependencyError):
        assert f"{hw}: detector: TorchScript detector file {tmp_path / 'nope.pt'} does not" in str(
            info.value
        )


def test_torchscript_model_loads_with_names_and_the_matcher(tmp_path: Path) -> None:
    pytest.importorskip("torch")
    from tests.on_robot.tiny_model import save_tiny_model

    save_tiny_model(tmp_path / "tiny.pt")
    config = parse_hardware_config(
        "base: {backend: can}\ncamera: {backend: orbbec}\npose: {backend: realsense}\n"
        "detector: {backend: torchscript, path: tiny.pt}\n",
        str(tmp_path / "hw.yaml"),
    )
    assert config.detector is not None
    detector = open_detector(config.detector, config.config_dir, lambda p, lab: p == "sofa")
    assert detector.class_names == ["couch", "plant"]
    found = detector.detect(probe_frame(), ["sofa"])
    assert [d.label for d in found] == ["couch"]  # the filter decides what answers a prompt
    assert detector.detect(probe_frame(), ["chair"]) == []


def test_serviced_detector_services_the_base_while_a_slow_detection_runs() -> None:
    class Slow:
        def detect(self, frame: Any, labels: Any) -> list[Any]:
            time.sleep(0.1)
            return ["sofa"]

    detector = ServicedDetector(Slow(), period_s=0.005)
    ticks: list[str] = []
    detector.service = lambda: ticks.append(threading.current_thread().name)
    assert detector.detect(probe_frame(), ["sofa"]) == ["sofa"]
    # Serviced on the calling thread, about every 5 ms of the 100 ms detection.
    assert 8 <= len(ticks) <= 21 and set(ticks) == {threading.current_thread().name}
    detector.service = None
    ticks.clear()
    assert detector.detect(probe_frame(), ["sofa"]) == ["sofa"]
    assert ticks == []


def test_serviced_detector_passes_errors_on() -> None:
    class Broken:
        def detect(self, frame: Any, labels: Any) -> list[Any]:
            time.sleep(0.02)
            raise RuntimeError("model failed")

    detector = ServicedDetector(Broken(), period_s=0.005)
    detector.service = lambda: None
    with pytest.raises(RuntimeError, match="model failed"):
        detector.detect(probe_frame(), ["sofa"])

    def faulted() -> None:
        raise DriverError("the base stopped answering")

    detector.service = faulted
    with pytest.raises(DriverError, match="stopped answering"):
        detector.detect(probe_frame(), ["sofa"])


def test_plan_names_the_detector_and_whether_it_is_used(tmp_path: Path) -> None:
    config = load_hardware_config(EXAMPLE)
    robot = find_robot("hexmove_trigger_a")
    gcvln = describe_plan(parse_scenario(SCENARIO), config, robot, "hw.yaml")
    assert "  detector:    http http://127.0.0.1:8000 (timeout 5 s, 2 retries)\n" in gcvln
    reference = parse_scenario(
        SCENARIO.replace("kind: gcvln", "kind: reference") + "reference_path: [[1, 1], [4, 1]]\n"
    )
    plan = describe_plan(reference, config, robot, "hw.yaml")
    assert "; not used (agent reference does not look)" in plan
    bare = config.model_copy(update={"detector": None})
    assert "  detector:    none\n" in describe_plan(reference, bare, robot, "hw.yaml")
    assert math.isfinite(len(plan))


def test_server_that_keeps_failing_is_a_fault_that_ends_with_zero(tmp_path: Path) -> None:
    # One failed frame only costs its detections; failing for longer than the sensor
    # timeout (1 s here) ends the run as a fault.
    opener = EmulatedOpener()
    robot = opener.robot
    scenario = SCENARIO.replace(
        "agent: {kind: gcvln}", "agent: {kind: gcvln, params: {sensor_timeout_s: 1.0}}"
    )
    with detection_server(ServerState(fail_after=6)) as (url, server):
        hw = _hardware(tmp_path, url)
        hw.write_text(hw.read_text().replace("retries: 2 ", "retries: 0 "))
        try:
            code = run_on_robot(
                _args(tmp_path, hw, scenario), stdin=io.StringIO(""), stdout=io.StringIO(),
                stderr=io.StringIO(), opener=opener, clock=robot.clock, waiter=robot.waiter,
            )  # fmt: skip
        finally:
            opener.close()
    assert code == 3 and len(server.requests) > 7  # the probe, 5 good frames, then failures
    data = json.loads((tmp_path / "out" / "result.json").read_text())
    assert data["stop_reason"] == "fault" and "detector failing for" in data["fault"]
    assert "HTTP 500" in data["fault"] and data["camera_frames"] > 6
    assert robot.rig.driver.commanded == Twist() and robot.rig.chassis.commanded_twist == Twist()
    assert not robot.rig.driver.is_open


def test_stop_request_ends_the_wait_for_a_slow_detection() -> None:
    class Slow:
        def detect(self, frame: Any, labels: Any) -> list[Any]:
            time.sleep(0.5)
            return ["sofa"]

    detector = ServicedDetector(Slow(), period_s=0.005)
    calls: list[float] = []

    def service() -> bool:
        calls.append(time.monotonic())
        return len(calls) < 4  # a stop is requested at the fourth call

    detector.service = service
    tic = time.monotonic()
    assert detector.detect(probe_frame(), ["sofa"]) == []
    assert time.monotonic() - tic < 0.2 and len(calls) == 4 and detector.abandoned == 1


@pytest.mark.slow
def test_cli_gcvln_on_the_fake_robot_with_a_slow_server_scans_and_ends_at_rest(
    tmp_path: Path,
) -> None:
    """The real code path on the wall clock (CAN driver on a virtual bus, the stand-in Orbbec and
    T265 SDKs, the camera reader thread) with detections slower than the control period: the
    loop slows to the detector, the robot still scans, ends without a fault and at zero."""
    channel = f"perceiving-slow-{time.monotonic_ns()}"
    with detection_server(ServerState(labels=("sofa",), delay_s=0.15)) as (url, server):
        hw = _hardware(tmp_path, url)
        hw.write_text(
            hw.read_text()
            .replace("interface: socketcan", "interface: virtual")
            .replace("channel: can0", f"channel: {channel}")
            .replace("width: 640", "width: 64")
            .replace("height: 400", "height: 40")
        )
        scenario = tmp_path / "s.yaml"
        scenario.write_text(SCENARIO.replace("time_s: 6", "time_s: 4"))
        proc = subprocess.run(
            [sys.executable, "-m", "tests.on_robot.fake_robot", channel, "run", str(scenario),
             "--hardware", str(hw), "--yes", "--out", str(tmp_path / "out")],
            capture_output=True, text=True, cwd=REPO_ROOT, timeout=90, stdin=subprocess.DEVNULL,
        )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    data = json.loads((tmp_path / "out" / "result.json").read_text())
    assert data["fault"] is None and data["stop_reason"] in ("time_limit", "search_bound")
    # One detection per control step at most, each >= 150 ms: the loop slows, no fault.
    assert len(server.requests) - 1 <= data["control_steps"] + 1 and data["control_steps"] >= 10
    assert data["planning_ms_median"] >= 150.0
    poses = json.loads((tmp_path / "out" / "trace.json").read_text())["poses"]
    assert float(np.ptp(np.unwrap([p["yaw"] for p in poses]))) > 0.5
    assert "fake robot: chassis commanded 0.000 0.000 0.000" in proc.stdout
