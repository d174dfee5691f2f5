"""Where the camera looks from: robot.yaml's camera mount composed with the odom pose."""

from __future__ import annotations

import math

import numpy as np

from gcvln.types import FloatArray, Pose2D, Pose3D
from testbench.robot_model import RobotModel


def camera_mount_matrix(robot: RobotModel) -> FloatArray:
    """4x4 base_link -> camera optical frame from robot.yaml's camera mount (REP-103 optical)."""
    from scipy.spatial.transform import Rotation

    cam = robot.sensors.camera
    mount = np.eye(4)
    mount[:3, :3] = Rotation.from_euler("xyz", np.radians(cam.mount_rpy_deg)).as_matrix()
    mount[:3, 3] = cam.mount_xyz_m
    optical = np.eye(4)
    # Link (x forward, y left, z up) -> optical (z forward, x right, y down).
    optical[:3, :3] = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
    return np.asarray(mount @ optical, dtype=float)


def camera_pose(odom: Pose2D, mount: FloatArray) -> Pose3D:
    """The optical frame's pose in odom for the base at `odom` (mount from camera_mount_matrix)."""
    from scipy.spatial.transform import Rotation

    c, s = math.cos(odom.yaw), math.sin(odom.yaw)
    base = np.eye(4)
    base[:2, :2] = [[c, -s], [s, c]]
    base[:2, 3] = [odom.x, odom.y]
    m = base @ mount
    x, y, z, w = Rotation.from_matrix(m[:3, :3]).as_quat()
    return Pose3D(
        (float(m[0, 3]), float(m[1, 3]), float(m[2, 3])), (float(x), float(y), float(z), float(w))
    )


__all__ = ["camera_mount_matrix", "camera_pose"]
