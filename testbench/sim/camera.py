"""The virtual Orbbec Gemini 336L: RGB, metric depth and instance segmentation from PyBullet.

Frames: images in the optical convention (x right, y down, z forward); depth is metres along
the optical z axis, 0 where there is no return (nearer or farther than the sensor's range).
Pixel convention: pixel (u, v) = (column, row) has its centre at integer coordinates, as in
OpenCV, so a point X in the optical frame lands at u = fx X/Z + cx, v = fy Y/Z + cy exactly:
the projection matrix is built from K (not from a field of view) for this reason.
Segmentation: per-pixel instance ids (int32); -1 for background, which includes the floor,
the walls and the robot itself. The instance table maps ids to (class, label, name).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable

import numpy as np
import numpy.typing as npt
import pybullet as p

from gcvln.types import CameraIntrinsics, Pose2D, Pose3D, RgbdFrame
from testbench.robot_model import CameraModel
from testbench.scenario.models import CameraConfig
from testbench.sim.faults import FaultSchedule
from testbench.sim.transforms import planar_matrix, pose3d_from_matrix, rpy_matrix

log = logging.getLogger(__name__)

# Rendering near plane: below the sensor's minimum range, so the range clip decides (m).
RENDER_NEAR_M = 0.05
# Rotation from the camera link (x forward, y left, z up) to its optical frame (rpy -90, 0, -90).
LINK_TO_OPTICAL = rpy_matrix(-math.pi / 2.0, 0.0, -math.pi / 2.0)
# The frame's `rgb` when nothing consumes colour (SimCamera.color False): no pixels at all.
NO_COLOR = np.zeros((0, 0, 3), dtype=np.uint8)


def projection_from_intrinsics(k: CameraIntrinsics, near_m: float, far_m: float) -> list[float]:
    """An OpenGL projection (column-major, as PyBullet takes it) that renders exactly K.

    OpenGL's window coordinates put pixel centres at i + 0.5, hence the half-pixel shift.
    """
    cx_gl, cy_gl = k.cx + 0.5, k.cy + 0.5
    m = np.zeros((4, 4))
    m[0, 0] = 2.0 * k.fx / k.width
    m[0, 2] = 1.0 - 2.0 * cx_gl / k.width
    m[1, 1] = 2.0 * k.fy / k.height
    m[1, 2] = 2.0 * cy_gl / k.height - 1.0
    m[2, 2] = -(far_m + near_m) / (far_m - near_m)
    m[2, 3] = -2.0 * far_m * near_m / (far_m - near_m)
    m[3, 2] = -1.0
    return [float(v) for v in m.T.reshape(-1)]


def depth_from_zbuffer(
    zbuffer: npt.NDArray[np.floating], near_m: float, far_m: float
) -> npt.NDArray[np.float64]:
    """Metric depth along the optical axis from OpenGL's non-linear [0, 1] depth buffer."""
    z = np.asarray(zbuffer, dtype=np.float64)
    return far_m * near_m / (far_m - (far_m - near_m) * z)


def stereo_sigma_m(
    depth_m: npt.NDArray[np.floating], sigma_at_2m_m: float
) -> npt.NDArray[np.float64]:
    """Stereo depth error grows with z^2: sigma(z) = sigma(2 m) * (z / 2)^2."""
    return sigma_at_2m_m * (np.asarray(depth_m, dtype=np.float64) / 2.0) ** 2


class SimCamera:
    """Renders the robot's camera in one physics client.

    `world_base_pose` gives the true base pose (world frame) for rendering; `odom_base_pose`
    gives the pose sensor's estimate (odom frame) from which `RgbdFrame.camera_pose` is built,
    as on the robot, where the camera's pose is only known through the odometry.
    """

    def __init__(
        self,
        client_id: int,
        model: CameraModel,
        config: CameraConfig,
        faults: FaultSchedule,
        world_base_pose: Callable[[], Pose2D],
        odom_base_pose: Callable[[], Pose2D],
        instance_lut: Callable[[npt.NDArray[np.int32]], npt.NDArray[np.int32]],
        before_render: Callable[[], None] | None = None,
        renderer: int = p.ER_TINY_RENDERER,
    ) -> None:
        self._cid = client_id
        self.model = model
        self.config = config
        self.intrinsics = model.intrinsics(config.width, config.height)
        self.min_range_m, self.max_range_m = model.depth_range_m
        self._far_m = self.max_range_m * 1.05
        self._projection = projection_from_intrinsics(self.intrinsics, RENDER_NEAR_M, self._far_m)
        self._faults = faults
        self._rng = faults.rng("camera")
        self._world_base_pose = world_base_pose
        self._odom_base_pose = odom_base_pose
        self._lut = instance_lut
        self._before_render = before_render
        self._renderer = renderer
        self._base_to_optical = (
            planar_matrix(0.0, 0.0, 0.0, model.mount_xyz_m)
            @ rpy_matrix(*(math.radians(a) for a in model.mount_rpy_deg))
            @ LINK_TO_OPTICAL
        )
        self._last_world_T: npt.NDArray[np.float64] | None = None
        self.frames_rendered = 0
        self.frames_dropped = 0
        # False when nothing reads the colour image (no recording, a detector that works from
        # the segmentation): frames then carry NO_COLOR; depth and segmentation are unchanged
        self.color = True

    @property
    def last_world_pose(self) -> Pose3D | None:
        """The optical frame's true world pose at the last rendered frame (computed on demand:
        it costs as much as the rest of a frame's bookkeeping and is rarely asked for)."""
        return None if self._last_world_T is None else pose3d_from_matrix(self._last_world_T)

    def optical_pose_world(self, base: Pose2D | None = None) -> npt.NDArray[np.float64]:
        """4x4 optical-frame-to-world transform at the true base pose (or at `base`, world)."""
        base = base or self._world_base_pose()
        return planar_matrix(base.x, base.y, base.yaw) @ self._base_to_optical

    def render_from(self, world_base_pose: Pose2D, now_s: float) -> RgbdFrame | None:
        """One frame as if the base stood at world_base_pose (world frame), wherever it is:
        for sampling views of a world (the robot's own body stays where it is)."""
        saved = self._world_base_pose
        self._world_base_pose = lambda: world_base_pose
        try:
            return self.render(now_s)
        finally:
            self._world_base_pose = saved

    def render(self, now_s: float) -> RgbdFrame | None:
        """One frame at simulated time now_s, or None when a fault drops or stops it."""
        if self._faults.sensor_stopped("camera", now_s):
            self._faults.note("sensor_stop", now_s, "frames_withheld", sensor="camera")
            return None
        drop_p = self._faults.probability("camera_dropout", now_s)
        if drop_p > 0.0 and self._rng.random() < drop_p:
            self.frames_dropped += 1
            self._faults.note("camera_dropout", now_s, "frames_dropped")
            return None
        if self._before_render is not None:
            self._before_render()
        world_T = self.optical_pose_world()
        eye = world_T[:3, 3]
        forward, down = world_T[:3, 2], world_T[:3, 1]
        view = p.computeViewMatrix(
            eye.tolist(), (eye + forward).tolist(), (-down).tolist(), physicsClientId=self._cid
        )
        k = self.intrinsics
        _, _, rgba, zbuf, seg = p.getCameraImage(
            k.width,
            k.height,
            view,
            self._projection,
            renderer=self._renderer,
            shadow=0,
            physicsClientId=self._cid,
        )
        rgb = (
            np.ascontiguousarray(
                np.asarray(rgba, dtype=np.uint8).reshape(k.height, k.width, 4)[:, :, :3]
            )
            if self.color
            else NO_COLOR
        )
        depth = depth_from_zbuffer(
            np.asarray(zbuf).reshape(k.height, k.width), RENDER_NEAR_M, self._far_m
        )
        sigma_2m = self._sigma_at_2m(now_s)
        if sigma_2m > 0.0:
            depth = depth + self._rng.standard_normal(depth.shape) * stereo_sigma_m(depth, sigma_2m)
            self._faults.note("depth_noise", now_s, "frames_noised")
        valid = (depth >= self.min_range_m) & (depth <= self.max_range_m)
        depth_m = np.where(valid, depth, 0.0).astype(np.float32)
        segmentation = self._lut(np.asarray(seg, dtype=np.int32).reshape(k.height, k.width))
        odom_T = self._odom_matrix()
        self._last_world_T = world_T
        self.frames_rendered += 1
        return RgbdFrame(
            rgb=rgb,
            depth_m=depth_m,
            intrinsics=k,
            camera_pose=pose3d_from_matrix(odom_T),
            stamp_s=now_s,
            segmentation=segmentation,
        )

    def pass_frame(self, now_s: float) -> None:
        """A frame time with no picture: everything `render` does except rendering (the
        before-render hook, the fault and noise draws), so a run that reads no frames stays
        the same as one that renders them."""
        if self._faults.sensor_stopped("camera", now_s):
            self._faults.note("sensor_stop", now_s, "frames_withheld", sensor="camera")
            return
        drop_p = self._faults.probability("camera_dropout", now_s)
        if drop_p > 0.0 and self._rng.random() < drop_p:
            self.frames_dropped += 1
            self._faults.note("camera_dropout", now_s, "frames_dropped")
            return
        if self._before_render is not None:
            self._before_render()
        if self._sigma_at_2m(now_s) > 0.0:
            k = self.intrinsics
            self._rng.standard_normal((k.height, k.width))

    def _odom_matrix(self) -> npt.NDArray[np.float64]:
        odom = self._odom_base_pose()
        return planar_matrix(odom.x, odom.y, odom.yaw) @ self._base_to_optical

    def camera_pose_from_odom(self, odom: Pose2D) -> Pose3D:
        """The optical frame's pose in the odom frame for a base pose estimate (odom frame)."""
        return pose3d_from_matrix(planar_matrix(odom.x, odom.y, odom.yaw) @ self._base_to_optical)

    def _sigma_at_2m(self, now_s: float) -> float:
        nominal = self.model.depth_noise_sigma_at_2m_m if self.config.depth_noise else 0.0
        extra = self._faults.quadrature("depth_noise", now_s, "sigma_at_2m")
        return math.hypot(nominal, extra)
