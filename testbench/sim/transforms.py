"""Small rigid-transform helpers (4x4 homogeneous matrices, child-to-parent) for the sim."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
from scipy.spatial.transform import Rotation

from gcvln.types import Pose3D

Matrix = npt.NDArray[np.float64]


def rpy_matrix(roll_rad: float, pitch_rad: float, yaw_rad: float) -> Matrix:
    """4x4 rotation of URDF rpy (fixed axes x, y, z: R = Rz(yaw) Ry(pitch) Rx(roll))."""
    out = np.eye(4)
    out[:3, :3] = Rotation.from_euler("xyz", [roll_rad, pitch_rad, yaw_rad]).as_matrix()
    return out


def planar_matrix(
    x: float, y: float, yaw_rad: float, offset_xyz: Sequence[float] = (0.0, 0.0, 0.0)
) -> Matrix:
    """4x4 of a planar pose (x, y, yaw about z) followed by a translation in its frame."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    out = np.eye(4)
    out[:2, :2] = [[c, -s], [s, c]]
    ox, oy, oz = offset_xyz
    out[:3, 3] = [x + c * ox - s * oy, y + s * ox + c * oy, oz]
    return out


def pose3d_from_matrix(matrix: Matrix) -> Pose3D:
    x, y, z, w = Rotation.from_matrix(matrix[:3, :3]).as_quat()
    tx, ty, tz = matrix[:3, 3]
    return Pose3D((float(tx), float(ty), float(tz)), (float(x), float(y), float(z), float(w)))
