"""Device adapters of on-robot runs: the pose sensor's mount, the camera reader thread, the
camera mount matrix."""

from __future__ import annotations

import math
import threading
import time

import numpy as np
import pytest

from gcvln.types import CameraIntrinsics, Pose2D, Pose3D, PoseStamped, RgbdFrame, Twist
from testbench.errors import DriverError
from testbench.robot_model import find_robot
from testbench.runner.on_robot import LatestFrameReader, MountedPoseSource, camera_mount_matrix


class Scripted:
    def __init__(self, readings: list[PoseStamped]) -> None:
        self.readings = list(readings)

    def read(self) -> PoseStamped | None:
        return self.readings.pop(0) if self.readings else None


def _sensor_reading(base: Pose2D, mount: Pose2D, first: Pose2D) -> Pose2D:
    """What a sensor at `mount` reports when the base is at `base` (its own start frame)."""
    return first.compose(mount.inverse().compose(base).compose(mount))


@pytest.mark.parametrize("mount", [Pose2D(0.15, 0.0, 0.0), Pose2D(0.1, -0.05, 0.4)])
def test_mounted_pose_recovers_the_base_pose(mount: Pose2D) -> None:
    rng = np.random.default_rng(3)
    first = Pose2D(0.3, -0.2, 0.7)  # the sensor's frame need not start at zero
    bases = [Pose2D()] + [
        Pose2D(float(x), float(y), float(a)) for x, y, a in rng.uniform(-3, 3, (20, 3))
    ]
    source = MountedPoseSource(
        Scripted([PoseStamped(_sensor_reading(b, mount, first), 0.0) for b in bases]), mount
    )
    for base in bases:
        out = source.read()
        assert out is not None
        assert out.pose.distance_to(base) < 1e-9
        assert abs(math.remainder(out.pose.yaw - base.yaw, 2 * math.pi)) < 1e-9
    assert source.read() is None


def test_mounted_pose_twist_of_a_turn_in_place_is_pure_rotation() -> None:
    mount = Pose2D(0.15, 0.0, 0.0)
    # Turning at 1 rad/s about the base centre moves the sensor sideways at 0.15 m/s.
    reading = PoseStamped(Pose2D(), 0.0, 3, Twist(0.0, 0.15, 1.0))
    out = MountedPoseSource(Scripted([reading]), mount).read()
    assert out is not None
    assert abs(out.twist.vx) < 1e-12 and abs(out.twist.vy) < 1e-12 and out.twist.wz == 1.0


class BlockingCamera:
    """read() blocks 20 ms like the SDK's wait_for_frames, then gives a frame."""

    def __init__(self, fail_after: int | None = None) -> None:
        self.count = 0
        self.fail_after = fail_after
        self.closed = threading.Event()
        self.k = CameraIntrinsics.from_hfov(4, 2, 90.0)

    def read(self) -> RgbdFrame | None:
        time.sleep(0.02)
        self.count += 1
        if self.fail_after is not None and self.count > self.fail_after:
            raise RuntimeError("usb transfer failed")
        rgb = np.full((2, 4, 3), self.count % 256, dtype=np.uint8)
        return RgbdFrame(rgb, np.zeros((2, 4), np.float32), self.k, Pose3D(), float(self.count))

    def close(self) -> None:
        self.closed.set()


def test_frame_reader_does_not_block_and_gives_the_newest() -> None:
    camera = BlockingCamera()
    reader = LatestFrameReader(camera)
    try:
        tic = time.perf_counter()
        first = reader.read()
        assert time.perf_counter() - tic < 0.005  # no waiting for the 20 ms read
        assert first is None
        time.sleep(0.15)
        frame = reader.read()
        assert frame is not None and frame.stamp_s >= 5
        assert reader.read() is None  # each frame once
    finally:
        reader.close()
    assert camera.closed.is_set()


def test_frame_reader_hands_the_error_to_the_loop() -> None:
    reader = LatestFrameReader(BlockingCamera(fail_after=1))
    try:
        time.sleep(0.1)
        with pytest.raises(DriverError, match="usb transfer failed"):
            reader.read()
    finally:
        reader.close()


def test_camera_mount_matches_the_simulated_camera() -> None:
    from testbench.sim.camera import LINK_TO_OPTICAL
    from testbench.sim.transforms import planar_matrix, rpy_matrix

    robot = find_robot("hexmove_trigger_a")
    cam = robot.sensors.camera
    sim = (
        planar_matrix(0.0, 0.0, 0.0, cam.mount_xyz_m)
        @ rpy_matrix(*(math.radians(a) for a in cam.mount_rpy_deg))
        @ LINK_TO_OPTICAL
    )
    mine = camera_mount_matrix(robot)
    assert np.allclose(mine, sim, atol=1e-12)
    # The optical z axis looks along base x, from the mount height.
    assert np.allclose(mine[:3, 2], [1.0, 0.0, 0.0]) and mine[2, 3] == cam.mount_xyz_m[2]
