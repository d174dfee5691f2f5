"""Message types the agent exchanges with the world: frozen dataclasses in SI units, REP-103 axes.

Frames: `map`/`odom` are planar world frames (x forward at start, y left, z up, yaw
counter-clockwise); the body frame `base_link` has x forward, y left; camera images use the
optical convention (x right, y down, z forward).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Twist:
    """Planar velocity command in the body frame: vx, vy in m/s, wz in rad/s."""

    vx: float = 0.0
    vy: float = 0.0
    wz: float = 0.0

    def is_zero(self, tol: float = 1e-9) -> bool:
        return abs(self.vx) <= tol and abs(self.vy) <= tol and abs(self.wz) <= tol


ZERO_TWIST = Twist()


@dataclass(frozen=True)
class Pose2D:
    """Planar pose: x, y in metres, yaw in radians (counter-clockwise from +x)."""

    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0

    @property
    def xy(self) -> FloatArray:
        return np.array([self.x, self.y], dtype=float)

    def compose(self, other: Pose2D) -> Pose2D:
        """self * other: `other` expressed in self's frame, returned in self's parent frame."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return Pose2D(
            self.x + c * other.x - s * other.y,
            self.y + s * other.x + c * other.y,
            wrap_angle(self.yaw + other.yaw),
        )

    def inverse(self) -> Pose2D:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return Pose2D(-c * self.x - s * self.y, s * self.x - c * self.y, wrap_angle(-self.yaw))

    def distance_to(self, other: Pose2D) -> float:
        return math.hypot(other.x - self.x, other.y - self.y)


def wrap_angle(angle_rad: float) -> float:
    """Wrap an angle to [-pi, pi)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class PoseStamped:
    """A pose in the odom frame at a time, with tracker confidence 0 (failed) .. 3 (high)."""

    pose: Pose2D
    stamp_s: float
    confidence: int = 3
    twist: Twist = ZERO_TWIST  # body-frame velocity estimate


@dataclass(frozen=True)
class Pose3D:
    """A rigid transform: translation in metres, rotation as a quaternion (x, y, z, w)."""

    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    orientation: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)

    def rotation_matrix(self) -> FloatArray:
        x, y, z, w = self.orientation
        return np.array(
            [
                [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
            ]
        )

    def matrix(self) -> FloatArray:
        """4x4 homogeneous transform (child to parent)."""
        out = np.eye(4)
        out[:3, :3] = self.rotation_matrix()
        out[:3, 3] = self.position
        return out


@dataclass(frozen=True)
class CameraIntrinsics:
    """Pinhole intrinsics in pixels for an image of width x height (optical frame)."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    @property
    def k_matrix(self) -> FloatArray:
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    @classmethod
    def from_hfov(cls, width: int, height: int, hfov_deg: float) -> CameraIntrinsics:
        """Square pixels, principal point at the image centre."""
        f = (width / 2.0) / math.tan(math.radians(hfov_deg) / 2.0)
        return cls(width, height, f, f, width / 2.0, height / 2.0)

    @property
    def vfov_deg(self) -> float:
        return math.degrees(2.0 * math.atan((self.height / 2.0) / self.fy))


@dataclass(frozen=True, eq=False)
class RgbdFrame:
    """One RGB-D observation.

    rgb: HxWx3 uint8; depth_m: HxW float32 metres along the optical z axis (0 = no return);
    camera_pose: the optical frame's pose in the odom frame (camera-to-odom transform);
    segmentation: HxW int32 instance ids (simulation only, -1 = background) or None.
    """

    rgb: npt.NDArray[np.uint8]
    depth_m: npt.NDArray[np.float32]
    intrinsics: CameraIntrinsics
    camera_pose: Pose3D
    stamp_s: float
    segmentation: npt.NDArray[np.int32] | None = None


@dataclass(frozen=True, eq=False)
class Detection:
    """A detected object in one frame: label, score 0..1, HxW boolean mask."""

    label: str
    score: float
    mask: npt.NDArray[np.bool_]
    instance_id: int | None = None
    box_xyxy: tuple[float, float, float, float] | None = None


@dataclass(frozen=True)
class BaseState:
    """What a base driver reports: measured body twist, odometry pose (odom frame), battery volts,
    chassis mode (0 standby, 1 remote, 2 CAN, 3 free), active error names, and whether the base
    answers."""

    twist: Twist
    odom: Pose2D
    battery_v: float | None
    mode: int
    errors: tuple[str, ...]
    online: bool
    stamp_s: float


@dataclass(frozen=True)
class Stop:
    """The agent's decision to stop where it is; reason is a stop_reason of the evaluation."""

    reason: str = "stopped"


@dataclass(frozen=True)
class RobotSpec:
    """The robot facts the method needs (from robots/*/robot.yaml)."""

    name: str
    footprint_radius_m: float
    full_height_m: float
    camera_height_m: float
    max_linear_speed_m_s: float
    max_angular_speed_rad_s: float
    max_linear_accel_m_s2: float
    max_angular_accel_rad_s2: float
    holonomic: bool = True
    extras: dict[str, float] = field(default_factory=dict)


@dataclass(frozen=True, eq=False)
class Observation:
    """What the runner hands the agent at one control step (any sensor may be silent: None).

    pose: the pose source's newest reading (odom frame); frame: a camera frame that arrived since
    the previous step, if any; base: the base driver's state, if it reports one.
    """

    stamp_s: float
    pose: PoseStamped | None
    frame: RgbdFrame | None = None
    base: BaseState | None = None
