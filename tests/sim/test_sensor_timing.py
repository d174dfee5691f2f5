"""Camera frames stamped at capture with the pose sensor's estimate at that time."""

from __future__ import annotations

import numpy as np

from gcvln.types import Pose2D, RgbdFrame, Twist
from testbench.scenario.models import CameraConfig, PoseConfig
from testbench.sim.pose_history import PoseHistory
from testbench.sim.simulation import SensorConfig, Simulation
from tests.sim.helpers import robot, room_layout

START = Pose2D(2.0, 2.0, 0.0)


def _sim(latency_s: float = 0.0, faults: list | None = None) -> Simulation:
    sensors = SensorConfig(
        CameraConfig(depth_noise=False, latency_s=latency_s), PoseConfig(drift_per_m=0.0)
    )
    return Simulation(room_layout(10.0, 4.0), robot(), START, sensors, faults or [])


def _frames_while_turning(sim: Simulation, seconds: float) -> list[RgbdFrame]:
    frames = []
    for _ in range(round(seconds * sim.physics_rate_hz)):
        sim.send(Twist(wz=0.8))
        sim.step()
        frame = sim.read_camera()
        if frame is not None:
            frames.append(frame)
    return frames


def _wall_x_m(frame: RgbdFrame) -> float:
    """Median x (world) of the points the frame places on the east wall's face (x = 10 m)."""
    k = frame.intrinsics
    z = frame.depth_m.astype(float)
    v, u = np.nonzero(z > 0)
    d = z[v, u]
    cam = np.stack([(u - k.cx) / k.fx * d, (v - k.cy) / k.fy * d, d], axis=1)
    m = frame.camera_pose.matrix()
    odom = cam @ m[:3, :3].T + m[:3, 3]
    world_x = odom[:, 0] + START.x  # the odom frame is the start pose (yaw 0)
    world_y = odom[:, 1] + START.y
    on_wall = (world_x > 9.0) & (np.abs(world_y - 2.0) < 1.5) & (odom[:, 2] > 0.3)
    return float(np.median(world_x[on_wall])) if on_wall.sum() > 50 else float("nan")


def test_pose_history_interpolates_and_knows_silence() -> None:
    h = PoseHistory(keep_s=1.0)
    h.add(0.0, Pose2D(0.0, 0.0, 3.0))
    h.add(1.0, Pose2D(1.0, 2.0, -3.0))
    mid = h.at(0.5)
    assert mid is not None and abs(mid.x - 0.5) < 1e-9 and abs(mid.y - 1.0) < 1e-9
    assert abs(abs(mid.yaw) - np.pi) < 1e-6  # the shorter arc through pi
    assert h.at(-0.1) is None and h.at(5.0) == Pose2D(1.0, 2.0, -3.0)
    h.add(2.0, None)
    assert h.at(1.5) is None


def test_with_latency_frames_arrive_late_stamped_at_capture_and_the_map_stays_consistent() -> None:
    sim = _sim(latency_s=0.1)
    frames = _frames_while_turning(sim, 6.0)
    assert frames
    walls = []
    for frame in frames:
        # A frame captured at its stamp reached us 0.1 s later (camera period 1/5 s).
        assert abs((frame.stamp_s * 5.0) - round(frame.stamp_s * 5.0)) < 1e-6
        x = _wall_x_m(frame)
        if np.isfinite(x):
            walls.append(x)
    assert len(walls) >= 4
    # The east wall's inner face is at x = 10 - 0.05: within 5 cm in every frame, while
    # turning at 0.8 rad/s, where the pose 0.1 s later would be 4.6 degrees off.
    assert max(abs(x - 9.95) for x in walls) < 0.05, walls
    sim.close()


def test_frames_carry_no_pose_while_the_pose_sensor_is_silent() -> None:
    for latency in (0.0, 0.1):
        sim = _sim(latency, faults=[{"type": "sensor_stop", "sensor": "pose", "start_s": 1.0}])
        early = _frames_while_turning(sim, 1.0)
        late = _frames_while_turning(sim, 2.0)
        assert early and not late, latency
        assert sim.frames_without_pose >= 9
        sim.close()
