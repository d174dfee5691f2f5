"""A whole fake robot in one process, for the real on-robot code path (open_devices, registry,
Orbbec and T265 drivers): stand-in pyorbbecsdk and pyrealsense2 modules, and the emulated
chassis on a python-can virtual channel, ticked on the wall clock in a thread.

Run as a script it is `testbench` with that robot attached:
    python -m tests.on_robot.fake_robot CHANNEL run SCENARIO --hardware HW.yaml --yes
or, with CHANNEL `--sensors-only`, with only the stand-in camera and T265 (a robot that stands
still), for a base elsewhere (`testbench emulate-chassis --serial-pty`).
"""

from __future__ import annotations

import importlib.machinery
import math
import sys
import threading
import time
import types
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from gcvln.types import Pose2D
from testbench.chassis.emulator import EmulatedChassis
from testbench.chassis.plant import IdealPlant
from testbench.hal.clock import MonotonicClock
from testbench.hal.transport import CanTransport

T265_MOUNT = Pose2D(0.15, 0.0, 0.0)  # robot.yaml sensors.pose.mount_xyz_m (planar)
SENSORS_ONLY = "--sensors-only"


@dataclass
class FakeRobot:
    plant: IdealPlant
    chassis: EmulatedChassis
    base_pose: Pose2D
    stop: Callable[[], None]


@dataclass
class StandingRobot:
    """What the stand-in T265 follows when the base is not in this process: it never moves."""

    base_pose: Pose2D = field(default_factory=Pose2D)


def start_robot(channel: str) -> FakeRobot:
    """The emulated chassis on `channel` and the pose the base really has, both in a thread."""
    import can

    clock = MonotonicClock()
    plant = IdealPlant()
    bus = can.Bus(interface="virtual", channel=channel)
    chassis = EmulatedChassis(
        CanTransport(bus, clock), clock, apply_twist=plant.apply, measured_twist=plant.measured
    )
    robot = FakeRobot(plant, chassis, Pose2D(), lambda: None)
    running = threading.Event()
    running.set()

    def loop() -> None:
        last = clock.now_s()
        while running.is_set():
            now = clock.now_s()
            dt = now - last
            last = now
            plant.step(dt)
            t = plant.measured()
            p = robot.base_pose
            c, s = math.cos(p.yaw), math.sin(p.yaw)
            robot.base_pose = Pose2D(
                p.x + (c * t.vx - s * t.vy) * dt,
                p.y + (s * t.vx + c * t.vy) * dt,
                p.yaw + t.wz * dt,
            )
            chassis.tick()
            time.sleep(0.002)
        chassis.close()

    thread = threading.Thread(target=loop, name="fake-chassis", daemon=True)
    thread.start()

    def stop() -> None:
        running.clear()
        thread.join(timeout=2.0)

    robot.stop = stop
    return robot


def _ns(**kw: Any) -> types.SimpleNamespace:
    return types.SimpleNamespace(**kw)


def _module(name: str) -> types.ModuleType:
    module = types.ModuleType(name)
    module.__spec__ = importlib.machinery.ModuleSpec(name, None)
    return module


def fake_orbbec(width_px: int = 64, height_px: int = 40) -> types.ModuleType:
    """pyorbbecsdk as OrbbecCamera uses it: a pipeline giving 30 fps RGB + Y16 depth (2 m)."""
    ob = _module("pyorbbecsdk")
    ob.OBSensorType = _ns(COLOR_SENSOR="color", DEPTH_SENSOR="depth")  # type: ignore[attr-defined]
    ob.OBFormat = _ns(RGB="OBFormat.RGB", Y16="OBFormat.Y16")  # type: ignore[attr-defined]
    ob.OBStreamType = _ns(COLOR_STREAM="color")  # type: ignore[attr-defined]

    class Config:
        def __init__(self) -> None:
            self.streams: list[tuple[Any, ...]] = []

        def enable_video_stream(self, *args: Any) -> None:
            self.streams.append(args)

    class Frame:
        def __init__(self, data: np.ndarray, fmt: str) -> None:
            self.data, self.fmt = data, fmt

        def get_data(self) -> np.ndarray:
            return self.data

        def get_width(self) -> int:
            return width_px

        def get_height(self) -> int:
            return height_px

        def get_format(self) -> str:
            return self.fmt

        def get_depth_scale(self) -> float:
            return 1.0

        def get_stream_profile(self) -> Any:
            k = _ns(width=width_px, height=height_px, fx=32.0, fy=32.0, cx=32.0, cy=20.0)
            return _ns(as_video_stream_profile=lambda: _ns(get_intrinsic=lambda: k))

    class FrameSet:
        def __init__(self) -> None:
            rgb = np.zeros((height_px, width_px, 3), np.uint8)
            depth = np.full((height_px, width_px), 2000, np.uint16)
            self.color, self.depth = Frame(rgb, "OBFormat.RGB"), Frame(depth, "OBFormat.Y16")

        def get_color_frame(self) -> Frame:
            return self.color

        def get_depth_frame(self) -> Frame:
            return self.depth

        def as_frame_set(self) -> FrameSet:
            return self

    class Pipeline:
        def start(self, config: Config) -> None:
            assert len(config.streams) == 2
            self.next_s = time.monotonic()

        def stop(self) -> None:
            pass

        def wait_for_frames(self, timeout_ms: int) -> FrameSet | None:
            wait = self.next_s - time.monotonic()
            if wait > timeout_ms / 1000.0:
                time.sleep(timeout_ms / 1000.0)
                return None
            time.sleep(max(wait, 0.0))
            self.next_s = max(self.next_s, time.monotonic()) + 1.0 / 30.0
            return FrameSet()

    class AlignFilter:
        def __init__(self, align_to_stream: Any) -> None:
            pass

        def process(self, frames: FrameSet) -> FrameSet:
            return frames

    ob.Config, ob.Pipeline, ob.AlignFilter = Config, Pipeline, AlignFilter  # type: ignore[attr-defined]
    return ob


def fake_realsense(robot: FakeRobot | StandingRobot) -> types.ModuleType:
    """pyrealsense2 2.53.1 as T265PoseSensor uses it: the T265's pose (its own axes) at the
    mount on the robot's true base pose, relative to where it was at start."""
    rs = _module("pyrealsense2")
    rs.__version__ = "2.53.1"  # type: ignore[attr-defined]
    rs.stream = _ns(pose="pose")  # type: ignore[attr-defined]

    class Config:
        def enable_device(self, serial: str) -> None:
            pass

        def enable_stream(self, stream: Any) -> None:
            assert stream == "pose"

    class Pipeline:
        def start(self, config: Config) -> None:
            self.start_inverse = robot.base_pose.compose(T265_MOUNT).inverse()

        def stop(self) -> None:
            pass

        def poll_for_frames(self) -> Any:
            sensor = self.start_inverse.compose(robot.base_pose.compose(T265_MOUNT))
            # REP-103 body (x fwd, y left, z up) -> T265 (x right, y up, z back).
            translation = _ns(x=-sensor.y, y=0.0, z=-sensor.x)
            half = sensor.yaw / 2.0
            rotation = _ns(x=0.0, y=math.sin(half), z=0.0, w=math.cos(half))
            zero = _ns(x=0.0, y=0.0, z=0.0)
            data = _ns(
                translation=translation,
                rotation=rotation,
                velocity=zero,
                angular_velocity=zero,
                tracker_confidence=3,
            )
            pose_frame = _ns(get_pose_data=lambda: data)
            return _ns(get_pose_frame=lambda: pose_frame)

    rs.config, rs.pipeline = Config, Pipeline  # type: ignore[attr-defined]
    return rs


def fake_sdks(robot: FakeRobot | StandingRobot) -> dict[str, types.ModuleType]:
    """The stand-in SDK modules by import name (to put into sys.modules)."""
    return {"pyorbbecsdk": fake_orbbec(), "pyrealsense2": fake_realsense(robot)}


def main(argv: list[str]) -> int:
    from testbench.cli import main as testbench_main

    if argv[0] == SENSORS_ONLY:
        sys.modules.update(fake_sdks(StandingRobot()))
        return testbench_main(argv[1:])
    robot = start_robot(argv[0])
    sys.modules.update(fake_sdks(robot))
    try:
        return testbench_main(argv[1:])
    finally:
        time.sleep(0.05)  # the chassis takes the driver's last frames (zero, standby)
        robot.stop()
        final = robot.chassis.commanded_twist
        print(f"fake robot: chassis commanded {final.vx:.3f} {final.vy:.3f} {final.wz:.3f}")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
