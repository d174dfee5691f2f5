"""The virtual Gemini 336L: intrinsics, metric depth, projection through K, noise, labels."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gcvln.types import Pose2D
from testbench.sim.camera import stereo_sigma_m

from .helpers import room_layout, sim

WALL_HALF_THICKNESS_M = 0.05


def test_intrinsics_follow_the_preset() -> None:
    with sim(room_layout(), Pose2D(2, 2, 0), width=640, height=400) as s:
        k = s.camera.intrinsics
        assert (k.width, k.height) == (640, 400)
        assert (k.fx, k.fy, k.cx, k.cy) == pytest.approx((320, 320, 320, 200))
        assert k.vfov_deg == pytest.approx(2 * math.degrees(math.atan(200 / 320)))
        frame = s.render()
        assert frame is not None
        assert frame.rgb.shape == (400, 640, 3) and frame.rgb.dtype == np.uint8
        assert frame.depth_m.shape == (400, 640) and frame.depth_m.dtype == np.float32


@pytest.mark.parametrize("distance_m", [2.0, 7.0])
def test_wall_depth_within_1cm_without_noise(distance_m: float) -> None:
    model_cam_x = 0.12  # robot.yaml sensors.camera.mount_xyz_m[0]
    x_wall_face = 10.0 - WALL_HALF_THICKNESS_M
    start_x = x_wall_face - model_cam_x - distance_m
    with sim(room_layout(), Pose2D(start_x, 2.0, 0.0)) as s:
        assert s.robot_model.sensors.camera.mount_xyz_m[0] == model_cam_x
        frame = s.render()
        assert frame is not None
        h, w = frame.depth_m.shape
        patch = frame.depth_m[h // 2 - 10 : h // 2 + 10, w // 2 - 10 : w // 2 + 10]
        assert np.max(np.abs(patch - distance_m)) < 0.01
        assert frame.segmentation is not None
        assert np.all(
            frame.segmentation[h // 2 - 10 : h // 2 + 10, w // 2 - 10 : w // 2 + 10] == -1
        )


def test_out_of_range_depth_is_zero() -> None:
    # 30 m long room: the far wall is beyond the 20 m range.
    with sim(room_layout(x_max=30.0), Pose2D(1.0, 2.0, 0.0)) as s:
        frame = s.render()
        assert frame is not None
        h, w = frame.depth_m.shape
        assert np.all(frame.depth_m[h // 2 - 2 : h // 2 + 2, w // 2 - 2 : w // 2 + 2] == 0.0)
        valid = frame.depth_m[frame.depth_m > 0]
        assert valid.min() >= 0.17 and valid.max() <= 20.0


def test_box_corner_projects_through_k_within_2px() -> None:
    # A cabinet (one plain box) ahead and to the left, its top below the camera.
    size = (0.5, 0.6, 0.6)
    centre = (5.0, 2.5)
    lay = room_layout(
        objects=[{"class": "cabinet", "at": list(centre), "size": list(size), "yaw": 0}]
    )
    with sim(lay, Pose2D(2.0, 2.0, 0.0)) as s:
        frame = s.render()
        assert frame is not None and frame.segmentation is not None
        (instance,) = [i for i, info in s.instances.items() if info.class_name == "cabinet"]
        mask = frame.segmentation == instance
        assert mask.sum() > 100
        # Near-top-left corner: nearest x, leftmost (max) y, top z.
        corner_world = np.array([centre[0] - size[0] / 2, centre[1] + size[1] / 2, size[2], 1.0])
        cam_T = frame.camera_pose.matrix()  # optical -> odom; odom is the start pose, no drift
        odom_from_world = np.linalg.inv(_planar(2.0, 2.0, 0.0))
        corner_cam = np.linalg.inv(cam_T) @ odom_from_world @ corner_world
        k = frame.intrinsics
        u = k.fx * corner_cam[0] / corner_cam[2] + k.cx
        v = k.fy * corner_cam[1] / corner_cam[2] + k.cy
        cols = np.nonzero(mask.any(axis=0))[0]
        u_left = cols.min()
        v_top = np.nonzero(mask[:, u_left])[0].min()
        assert abs(u_left - u) <= 2.0 and abs(v_top - v) <= 2.0, (u, v, u_left, v_top)
        # And back: the pixel's depth back-projected through K lands on the corner (3D).
        z = float(frame.depth_m[v_top, u_left])
        back = np.array([(u_left - k.cx) * z / k.fx, (v_top - k.cy) * z / k.fy, z])
        tol_m = 2.0 * z / k.fx
        assert np.linalg.norm(back - corner_cam[:3]) < 2 * tol_m


def _planar(x: float, y: float, yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    out = np.eye(4)
    out[:2, :2] = [[c, -s], [s, c]]
    out[:2, 3] = [x, y]
    return out


def test_depth_noise_matches_the_stereo_model() -> None:
    # Wall at 2 m: sigma 0.016 m (robot.yaml), whatever the resolution.
    start_x = 10.0 - WALL_HALF_THICKNESS_M - 0.12 - 2.0
    for width, height in ((320, 200), (640, 400)):
        with sim(
            room_layout(), Pose2D(start_x, 2.0, 0.0), noise=True, width=width, height=height
        ) as s:
            frame = s.render()
            assert frame is not None
            patch = frame.depth_m[
                height // 2 - 20 : height // 2 + 20, width // 2 - 20 : width // 2 + 20
            ]
            assert np.std(patch) == pytest.approx(0.016, rel=0.15)
            assert np.mean(patch) == pytest.approx(2.0, abs=0.005)
    assert stereo_sigma_m(np.array([4.0]), 0.016)[0] == pytest.approx(0.064)


def test_segmentation_labels_and_background() -> None:
    lay = room_layout(
        objects=[{"class": "sofa", "at": [5, 2], "yaw": 90}, {"class": "plant", "at": [5, 3.3]}]
    )
    with sim(lay, Pose2D(1.5, 2.0, 0.0)) as s:
        frame = s.render()
        assert frame is not None and frame.segmentation is not None
        ids = set(np.unique(frame.segmentation).tolist())
        assert -1 in ids
        labels = {s.label_of(i) for i in ids if i != -1}
        assert labels == {("sofa", "sofa_1"), ("plant", "plant_1")}
        assert s.label_of(-1) is None
        # Floor at the bottom of the image is background with a positive depth.
        assert frame.segmentation[-1, 0] == -1 and frame.depth_m[-1, 0] > 0


def test_frames_come_at_the_configured_rate_with_sim_timestamps() -> None:
    with sim(room_layout(), Pose2D(2, 2, 0), rate_hz=10.0) as s:
        stamps = []
        for _ in range(240):
            s.step()
            frame = s.read_camera()
            if frame is not None:
                stamps.append(frame.stamp_s)
            assert s.read_camera() is None  # each frame is handed out once
        assert stamps == pytest.approx([0.1 * (i + 1) for i in range(10)])


def test_camera_can_be_disabled_for_blind_agents() -> None:
    from testbench.sim.simulation import Simulation

    from .helpers import robot

    with Simulation(room_layout(), robot(), Pose2D(2, 2, 0), camera_enabled=False) as s:
        s.run_for(1.0)
        assert s.read_camera() is None and s.camera.frames_rendered == 0
        assert s.render() is not None and s.camera.frames_rendered == 1


def test_the_floor_drawn_last_gives_the_same_pictures() -> None:
    import pybullet as p

    from .helpers import hall_layout

    views = [Pose2D(1.0, 2.0, 0.0), Pose2D(10.5, 2.2, 0.3), Pose2D(15.0, 4.0, 1.8)]
    with sim(hall_layout(), views[0]) as s:
        floor, picture, cid = s.world.floor_body, s.floor_picture_body, s.client_id
        assert p.getVisualShapeData(floor, physicsClientId=cid)[0][7][3] == 0.0
        assert p.getCollisionShapeData(picture, -1, physicsClientId=cid) == ()
        rgb = list(p.getVisualShapeData(picture, physicsClientId=cid)[0][7][:3])
        drawn_last = [s.camera.render_from(view, 0.0) for view in views]
        # the drawing order before: the floor body's own picture, drawn first
        p.changeVisualShape(floor, -1, rgbaColor=[*rgb, 1.0], physicsClientId=cid)
        p.changeVisualShape(picture, -1, rgbaColor=[*rgb, 0.0], physicsClientId=cid)
        drawn_first = [s.camera.render_from(view, 0.0) for view in views]
    for a, b in zip(drawn_last, drawn_first, strict=True):
        assert a is not None and b is not None
        assert np.array_equal(a.rgb, b.rgb) and np.array_equal(a.depth_m, b.depth_m)
        assert a.segmentation is not None and b.segmentation is not None
        assert np.array_equal(a.segmentation, b.segmentation)
