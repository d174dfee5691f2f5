"""Orbbec and T265 drivers against stand-in SDK modules: start, read, stop, errors by name."""

from __future__ import annotations

import math
import sys
import types
from typing import Any

import numpy as np
import pytest

from testbench.errors import DriverError
from testbench.hal.clock import ManualClock
from testbench.hal.orbbec_camera import OrbbecCamera
from testbench.hal.realsense_pose import T265PoseSensor


class _Pipeline:
    def __init__(self, frames: Any = None, fail: bool = False) -> None:
        self.frames, self.fail = frames, fail
        self.started = self.stopped = 0

    def start(self, config: Any) -> None:
        if self.fail:
            raise RuntimeError("no device connected")
        self.started += 1

    def stop(self) -> None:
        self.stopped += 1

    def wait_for_frames(self, timeout_ms: int) -> Any:
        return self.frames

    def poll_for_frames(self) -> Any:
        return self.frames


def _ns(**kw: Any) -> types.SimpleNamespace:
    return types.SimpleNamespace(**kw)


def _orbbec_module(pipeline: _Pipeline) -> types.ModuleType:
    ob = types.ModuleType("pyorbbecsdk")
    ob.Config = lambda: _ns(enable_video_stream=lambda *a: None)  # type: ignore[attr-defined]
    ob.Pipeline = lambda: pipeline  # type: ignore[attr-defined]
    ob.OBSensorType = _ns(COLOR_SENSOR=1, DEPTH_SENSOR=2)  # type: ignore[attr-defined]
    ob.OBFormat = _ns(RGB="RGB", Y16="Y16")  # type: ignore[attr-defined]
    return ob


def _orbbec_frames() -> Any:
    k = _ns(width=2, height=1, fx=1.5, fy=1.5, cx=1.0, cy=0.5)
    profile = _ns(as_video_stream_profile=lambda: _ns(get_intrinsic=lambda: k))
    rgb = np.array([[[10, 20, 30], [40, 50, 60]]], dtype=np.uint8)
    color = _ns(
        get_data=lambda: rgb,
        get_width=lambda: 2,
        get_height=lambda: 1,
        get_format=lambda: "OBFormat.RGB",
        get_stream_profile=lambda: profile,
    )
    depth = _ns(
        get_data=lambda: np.array([[1000, 2500]], dtype=np.uint16),
        get_width=lambda: 2,
        get_height=lambda: 1,
        get_depth_scale=lambda: 1.0,
    )
    return _ns(get_color_frame=lambda: color, get_depth_frame=lambda: depth)


def test_orbbec_reads_a_frame_and_stops_its_pipeline_once(monkeypatch: pytest.MonkeyPatch) -> None:
    pipeline = _Pipeline(_orbbec_frames())
    monkeypatch.setitem(sys.modules, "pyorbbecsdk", _orbbec_module(pipeline))
    clock = ManualClock()
    camera = OrbbecCamera(clock, width=2, height=1, align=False)
    with pytest.raises(DriverError, match="the Orbbec camera is not open"):
        camera.read()
    with camera:
        clock.advance(0.25)
        frame = camera.read()
        assert frame is not None
        assert frame.rgb.tolist() == [[[10, 20, 30], [40, 50, 60]]]
        assert frame.depth_m.ravel().tolist() == pytest.approx([1.0, 2.5])
        assert (frame.intrinsics.width, frame.intrinsics.fx) == (2, 1.5)
        assert frame.stamp_s == pytest.approx(0.25)
    assert (pipeline.started, pipeline.stopped) == (1, 1)
    camera.close()
    assert pipeline.stopped == 1
    with pytest.raises(DriverError, match="the Orbbec camera is not open"):
        camera.read()


def test_orbbec_start_failure_is_a_driver_error(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "pyorbbecsdk", _orbbec_module(_Pipeline(fail=True)))
    with pytest.raises(DriverError, match="cannot start the Orbbec camera: no device connected"):
        OrbbecCamera(ManualClock(), align=False).open()


def _realsense_module(pipeline: _Pipeline, version: str = "2.53.1") -> types.ModuleType:
    rs = types.ModuleType("pyrealsense2")
    rs.__version__ = version  # type: ignore[attr-defined]
    rs.config = lambda: _ns(enable_device=lambda s: None, enable_stream=lambda s: None)  # type: ignore[attr-defined]
    rs.pipeline = lambda: pipeline  # type: ignore[attr-defined]
    rs.stream = _ns(pose="pose")  # type: ignore[attr-defined]
    return rs


def _pose_frames() -> Any:
    v = _ns
    data = _ns(
        translation=v(x=0.0, y=0.0, z=-1.0),
        rotation=v(x=0.0, y=0.0, z=0.0, w=1.0),
        velocity=v(x=0.0, y=0.0, z=0.0),
        angular_velocity=v(x=0.0, y=0.0, z=0.0),
        tracker_confidence=3,
    )
    return _ns(get_pose_frame=lambda: _ns(get_pose_data=lambda: data))


def test_t265_reads_a_pose_and_stops_its_pipeline_once(monkeypatch: pytest.MonkeyPatch) -> None:
    pipeline = _Pipeline(_pose_frames())
    monkeypatch.setitem(sys.modules, "pyrealsense2", _realsense_module(pipeline))
    sensor = T265PoseSensor(ManualClock())
    with pytest.raises(DriverError, match="the T265 is not open"):
        sensor.read()
    with sensor:
        stamped = sensor.read()
        assert stamped is not None
        assert (stamped.pose.x, stamped.pose.y) == pytest.approx((1.0, 0.0))
        assert math.isclose(stamped.pose.yaw, 0.0, abs_tol=1e-12)
        assert stamped.confidence == 3
    assert (pipeline.started, pipeline.stopped) == (1, 1)
    with pytest.raises(DriverError, match="the T265 is not open"):
        sensor.read()


def test_t265_start_failure_is_a_driver_error(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "pyrealsense2", _realsense_module(_Pipeline(fail=True)))
    with pytest.raises(DriverError, match="cannot start the T265: no device connected"):
        T265PoseSensor(ManualClock()).open()
