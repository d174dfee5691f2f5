"""The `orbbec` camera backend: Orbbec Gemini 336L through pyorbbecsdk2 (imports as pyorbbecsdk).

Colour and depth streams, depth aligned to colour with AlignFilter, depth uint16 times the
frame's depth scale (mm) converted to metres, intrinsics from the colour stream profile.
Frames are stamped on the Clock port at arrival; camera_pose comes from `camera_pose_fn`
(the runner knows the odom -> camera transform), identity when not given.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import Any

import numpy as np
import numpy.typing as npt

from gcvln.ports import Clock
from gcvln.types import CameraIntrinsics, Pose3D, RgbdFrame
from testbench.errors import DriverError, SensorFault
from testbench.hal.devices import RgbdCamera
from testbench.hal.sdk_pipeline import SdkPipelineDevice

log = logging.getLogger(__name__)


def depth_to_metres(
    raw: npt.NDArray[Any], width: int, height: int, scale_mm: float
) -> npt.NDArray[np.float32]:
    """Raw depth units (uint16) times the SDK's scale in mm, as float32 metres (0 = no return)."""
    values = np.frombuffer(np.ascontiguousarray(raw).tobytes(), dtype=np.uint16)
    if values.size != width * height:
        raise SensorFault(f"depth frame has {values.size} pixels, expected {width}x{height}")
    return values.reshape(height, width).astype(np.float32) * np.float32(scale_mm / 1000.0)


def color_to_rgb(
    raw: npt.NDArray[Any], width: int, height: int, format_name: str
) -> npt.NDArray[np.uint8]:
    """An HxWx3 uint8 RGB image from the SDK's colour data (RGB, BGR or MJPG)."""
    data = np.ascontiguousarray(raw).view(np.uint8).reshape(-1)
    name = format_name.upper()
    if name.endswith("MJPG"):
        import cv2

        bgr = cv2.imdecode(data, cv2.IMREAD_COLOR)
        if bgr is None:
            raise SensorFault("could not decode an MJPG colour frame")
        return np.ascontiguousarray(bgr[:, :, ::-1])
    if data.size != width * height * 3:
        raise SensorFault(f"colour frame has {data.size} bytes, expected {width}x{height}x3")
    image = data.reshape(height, width, 3)
    if name.endswith("BGR"):
        image = image[:, :, ::-1]
    elif not name.endswith("RGB"):
        raise SensorFault(f"unsupported colour format {format_name}: configure RGB or MJPG")
    return np.ascontiguousarray(image)


class OrbbecCamera(SdkPipelineDevice, RgbdCamera):
    """Gemini 336L colour + depth at width x height and fps (SDK stream profiles)."""

    kind = "orbbec"
    device_name = "Orbbec camera"

    def __init__(
        self,
        clock: Clock,
        width: int = 640,
        height: int = 400,
        fps: int = 30,
        timeout_ms: int = 100,
        align: bool = True,
        camera_pose_fn: Callable[[], Pose3D] | None = None,
    ) -> None:
        super().__init__()
        self.clock = clock
        self.width, self.height, self.fps = width, height, fps
        self.timeout_ms = timeout_ms
        self.align = align
        self.camera_pose_fn = camera_pose_fn
        self._ob: Any = None
        self._pipeline: Any = None
        self._align: Any = None
        self._intrinsics: CameraIntrinsics | None = None

    def _open(self) -> None:
        import pyorbbecsdk as ob

        self._ob = ob
        try:
            config = ob.Config()
            config.enable_video_stream(
                ob.OBSensorType.COLOR_SENSOR, self.width, self.height, self.fps, ob.OBFormat.RGB
            )
            config.enable_video_stream(
                ob.OBSensorType.DEPTH_SENSOR, self.width, self.height, self.fps, ob.OBFormat.Y16
            )
            self._pipeline = ob.Pipeline()
            self._pipeline.start(config)
            if self.align:
                self._align = ob.AlignFilter(align_to_stream=ob.OBStreamType.COLOR_STREAM)
        except Exception as exc:  # the SDK raises its own OBError
            raise DriverError(f"cannot start the {self.device_name}: {exc}") from exc

    def read(self) -> RgbdFrame | None:
        frames = self._running_pipeline().wait_for_frames(self.timeout_ms)
        if frames is None:
            return None
        if self._align is not None:
            aligned = self._align.process(frames)
            if aligned is None:
                return None
            frames = aligned.as_frame_set()
        color = frames.get_color_frame()
        depth = frames.get_depth_frame()
        if color is None or depth is None:
            return None
        intrinsics = self._color_intrinsics(color)
        rgb = color_to_rgb(
            color.get_data(), color.get_width(), color.get_height(), str(color.get_format())
        )
        depth_m = depth_to_metres(
            depth.get_data(), depth.get_width(), depth.get_height(), depth.get_depth_scale()
        )
        pose = self.camera_pose_fn() if self.camera_pose_fn is not None else Pose3D()
        return RgbdFrame(rgb, depth_m, intrinsics, pose, self.clock.now_s())

    def _color_intrinsics(self, color: Any) -> CameraIntrinsics:
        if self._intrinsics is None:
            profile = color.get_stream_profile().as_video_stream_profile()
            k = profile.get_intrinsic()
            self._intrinsics = CameraIntrinsics(
                int(k.width), int(k.height), float(k.fx), float(k.fy), float(k.cx), float(k.cy)
            )
        return self._intrinsics
