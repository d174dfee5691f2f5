"""The virtual T265: odom frame at the start pose, drift that grows with distance as configured."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gcvln.types import Pose2D, Twist
from testbench.scenario.models import PoseConfig
from testbench.sim.faults import FaultSchedule
from testbench.sim.pose_sensor import SimPoseSensor

from .helpers import robot, room_layout, sim

STEP_M = 0.8 / 240  # full speed at 240 Hz


def _drive_straight(
    seed: int, drift_per_m: float, distance_m: float, faults: list | None = None
) -> SimPoseSensor:
    start = Pose2D(1.0, 2.0, 0.3)
    sensor = SimPoseSensor(
        robot().sensors.pose,
        PoseConfig(drift_per_m=drift_per_m),
        start,
        FaultSchedule(faults or [], seed),
    )
    c, s = math.cos(start.yaw), math.sin(start.yaw)
    steps = round(distance_m / STEP_M)
    for i in range(1, steps + 1):
        d = i * STEP_M
        sensor.update(Pose2D(start.x + c * d, start.y + s * d, start.yaw), Twist(0.8), i / 240)
    return sensor


def test_mean_drift_after_10m_matches_drift_per_m() -> None:
    drift_per_m = 0.01
    errors = []
    for seed in range(20):
        sensor = _drive_straight(seed, drift_per_m, 10.0)
        assert sensor.distance_m == pytest.approx(10.0, abs=1e-6)
        reading = sensor.read()
        assert reading is not None
        # Error = odom estimate vs the true pose in the odom frame (start pose).
        true_odom = Pose2D(10.0, 0.0, 0.0)
        errors.append(math.hypot(reading.pose.x - true_odom.x, reading.pose.y - true_odom.y))
    mean = float(np.mean(errors))
    assert mean == pytest.approx(drift_per_m * 10.0, rel=0.3)


def test_drift_grows_linearly_and_faults_add_to_it() -> None:
    near = np.mean([_drive_straight(s, 0.01, 2.0).position_error_m for s in range(30)])
    far = np.mean([_drive_straight(s, 0.01, 8.0).position_error_m for s in range(30)])
    assert far / near == pytest.approx(4.0, rel=0.35)
    extra = [{"type": "odometry_drift", "per_m": 0.03}]
    worse = np.mean([_drive_straight(s, 0.01, 2.0, extra).position_error_m for s in range(30)])
    assert worse / near == pytest.approx(4.0, rel=0.35)


def test_zero_drift_is_exact_and_odom_starts_at_zero() -> None:
    sensor = _drive_straight(0, 0.0, 3.0)
    reading = sensor.read()
    assert reading is not None
    assert (reading.pose.x, reading.pose.y, reading.pose.yaw) == pytest.approx(
        (3.0, 0.0, 0.0), abs=1e-9
    )
    assert reading.confidence in (1, 3)


def test_sensor_stop_silences_the_pose() -> None:
    stop = [{"type": "sensor_stop", "sensor": "pose", "start_s": 0.5, "duration_s": 0.5}]
    with sim(room_layout(), Pose2D(2, 2, 0), faults=stop) as s:
        seen = []
        for _ in range(360):
            s.step()
            seen.append(s.read_pose() is not None)
        assert all(seen[:119]) and not any(seen[120:239]) and all(seen[240:])
        reading = s.read_pose()
        assert reading is not None and reading.stamp_s == pytest.approx(1.5)


def test_camera_pose_uses_the_drifting_odom_estimate() -> None:
    with sim(room_layout(20.0, 8.0), Pose2D(2, 4, 0), drift_per_m=0.05) as s:
        s.send(Twist(0.8))
        s.run_for(5.0)
        frame = s.render()
        pose = s.read_pose()
        assert frame is not None and pose is not None
        cam_xy = np.array(frame.camera_pose.position[:2])
        mount_x = s.robot_model.sensors.camera.mount_xyz_m[0]
        expected = np.array(
            [
                pose.pose.x + math.cos(pose.pose.yaw) * mount_x,
                pose.pose.y + math.sin(pose.pose.yaw) * mount_x,
            ]
        )
        assert np.allclose(cam_xy, expected, atol=1e-9)
        true_odom = Pose2D(2, 4, 0).inverse().compose(s.true_pose())
        assert math.hypot(pose.pose.x - true_odom.x, pose.pose.y - true_odom.y) > 0.0
