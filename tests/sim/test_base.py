"""The simulated base: velocity servo within limits, collisions, pushes, latency, determinism."""

from __future__ import annotations

import math
import struct

import pytest

from gcvln.types import Pose2D, Twist
from testbench.errors import BadInputError
from testbench.sim.simulation import Simulation

from .helpers import hall_layout, room_layout, sim


def test_velocity_reaches_command_at_the_acceleration_limit() -> None:
    with sim(room_layout(20.0, 8.0), Pose2D(2, 4, 0)) as s:
        s.send(Twist(0.5, 0.2, 0.3))
        s.run_for(0.25)
        speed = math.hypot(s.base.twist.vx, s.base.twist.vy)
        assert speed == pytest.approx(0.25, abs=0.01)  # 1.0 m/s^2 x 0.25 s
        s.run_for(1.5)
        t = s.base.twist
        assert (t.vx, t.vy, t.wz) == pytest.approx((0.5, 0.2, 0.3), abs=0.01)
        # Faster than the limits: clamped to 0.8 m/s and 1.5 rad/s.
        s.send(Twist(3.0, 0.0, 0.0))
        s.run_for(2.0)
        assert math.hypot(s.base.twist.vx, s.base.twist.vy) == pytest.approx(0.8, abs=0.01)
        s.send(Twist(0.0, 0.0, 5.0))
        s.run_for(2.0)
        assert s.base.twist.wz == pytest.approx(1.5, abs=0.01)
        pose = s.true_pose()
        # Planar: z and tilt stay zero.
        import pybullet as p

        pos, orn = p.getBasePositionAndOrientation(s.base.body, physicsClientId=s.client_id)
        assert abs(pos[2]) < 1e-6
        roll, pitch, _ = p.getEulerFromQuaternion(orn, physicsClientId=s.client_id)
        # Re-levelled before every step: what remains is one step's worth of solver noise.
        assert abs(roll) < 1e-4 and abs(pitch) < 1e-4
        assert s.collisions == 0 and pose.x > 2.0


def test_wheels_turn_with_the_inverse_kinematics() -> None:
    with sim(room_layout(20.0, 8.0), Pose2D(2, 4, 0)) as s:
        s.send(Twist(0.0, 0.0, 0.5))
        s.run_for(1.0)
        s.send(Twist())
        s.run_for(1.0)
        rims = s.base_measurement().wheel_distances_m
        yaw_turned = s.true_pose().yaw
        # Pure rotation: every rim travels L x the angle turned.
        assert rims == pytest.approx([0.327 * yaw_turned] * 3, rel=1e-3)
        angles = s.base.wheel_angles_rad
        expected = math.remainder(0.327 * yaw_turned / 0.103, 2 * math.pi)
        assert angles == pytest.approx([expected] * 3, abs=1e-3)


@pytest.mark.slow
def test_driving_into_a_wall_is_one_collision_and_stops() -> None:
    with sim(room_layout(6.0, 4.0), Pose2D(3.0, 2.0, 0.0)) as s:
        s.send(Twist(0.5, 0.0, 0.0))
        s.run_for(8.0)  # would be ~4 m: the wall face is 2.95 m ahead
        body_radius = s.robot_model.geometry.body_radius_m
        assert s.collisions == 1
        assert s.true_pose().x <= 5.95 - body_radius + 0.01
        assert s.true_pose().x > 5.95 - body_radius - 0.05
        assert abs(s.base.twist.vx) < 0.02  # still commanded forward, held by the wall
        # Back off and hit it again: a second contact episode.
        s.send(Twist(-0.4, 0.0, 0.0))
        s.run_for(2.0)
        assert s.collisions == 1 and not s.base.in_contact
        s.send(Twist(0.5, 0.0, 0.0))
        s.run_for(3.0)
        assert s.collisions == 2


@pytest.mark.slow
def test_a_collision_says_where_and_what_was_hit() -> None:
    cabinet = {"class": "cabinet", "at": [5.0, 2.0], "size": [1.0, 1.0, 1.0], "id": "tall_cabinet"}
    with sim(room_layout(8.0, 4.0, [cabinet]), Pose2D(2.5, 2.0, 0.0)) as s:
        s.send(Twist(0.5, 0.0, 0.0))
        s.run_for(6.0)
        assert s.collisions == 1
        t_s, pose, other = s.collision(0)
        assert other == "tall_cabinet"
        assert 0.0 < t_s < 6.0
        # the contact began where the body met the cabinet's west face (x = 4.5)
        assert pose.x == pytest.approx(4.5 - s.robot_model.geometry.body_radius_m, abs=0.08)
    with sim(room_layout(6.0, 4.0), Pose2D(3.0, 2.0, 0.0)) as s:
        s.send(Twist(0.5, 0.0, 0.0))
        s.run_for(8.0)
        assert s.collision(0)[2] == "wall"


def test_push_moves_the_robot_and_it_recovers() -> None:
    push = {"type": "push", "start_s": 1.0, "duration_s": 0.2, "force": [0, 40, 0]}
    with sim(room_layout(20.0, 8.0), Pose2D(2, 4, 0), faults=[push]) as s:
        s.run_for(1.0)
        assert s.true_pose().y == pytest.approx(4.0, abs=1e-9)
        s.run_for(0.2)
        vy = s.base.twist.vy
        # 40 N on ~23 kg is 1.7 m/s^2; the servo fights back at 1 m/s^2: net ~0.7 m/s^2.
        assert 0.08 < vy < 0.2
        s.run_for(2.0)
        assert abs(s.base.twist.vy) < 1e-3
        assert s.true_pose().y > 4.01


def test_command_latency_delays_the_command() -> None:
    latency = {"type": "command_latency", "latency_s": 0.5}
    with sim(room_layout(20.0, 8.0), Pose2D(2, 4, 0), faults=[latency]) as s:
        s.send(Twist(0.5, 0.0, 0.0))
        s.run_for(0.45)
        assert abs(s.base.twist.vx) < 1e-9
        s.run_for(0.2)
        assert s.base.twist.vx > 0.05


def _trace(seed: int) -> bytes:
    faults = [{"type": "push", "start_s": 1.0, "duration_s": 0.3, "force": [10, -30, 0]}]
    with sim(
        hall_layout(), Pose2D(1, 2, 0), drift_per_m=0.02, noise=True, faults=faults, seed=seed
    ) as s:
        out = bytearray()
        for i in range(240 * 3):
            if i % 12 == 0:
                s.send(Twist(0.6, 0.1 * math.sin(i / 50), 0.4 * math.cos(i / 70)))
            s.step()
            pose = s.read_pose()
            assert pose is not None
            out += struct.pack("<4d", pose.stamp_s, pose.pose.x, pose.pose.y, pose.pose.yaw)
            t = s.true_pose()
            out += struct.pack("<3d", t.x, t.y, t.yaw)
            frame = s.read_camera()
            if frame is not None:
                out += frame.depth_m.tobytes()
        return bytes(out)


@pytest.mark.slow
def test_same_seed_same_trajectory_bytes() -> None:
    first, second, other = _trace(3), _trace(3), _trace(4)
    assert first == second
    assert first != other


def test_two_worlds_in_one_process_do_not_interfere() -> None:
    def drive(s: Simulation, steps: int) -> Pose2D:
        s.send(Twist(0.5, 0.0, 0.2))
        for _ in range(steps):
            s.step()
        return s.true_pose()

    with sim(room_layout(), Pose2D(2, 2, 0)) as alone:
        solo = drive(alone, 480)
    a = sim(room_layout(), Pose2D(2, 2, 0))
    b = sim(hall_layout(), Pose2D(1, 2, math.pi / 2))
    try:
        assert a.client_id != b.client_id
        a.send(Twist(0.5, 0.0, 0.2))
        b.send(Twist(-0.3, 0.3, -0.5))
        for _ in range(480):
            a.step()
            b.step()
        assert a.true_pose() == solo
        assert b.true_pose() != solo
        assert set(a.instances) == set() and len(b.instances) == 4
        frame_b = b.render()
        frame_a = a.render()
        assert frame_a is not None and frame_b is not None
        assert not (frame_a.rgb == frame_b.rgb).all()
    finally:
        a.close()
        b.close()


def test_rates_must_divide_the_physics_rate() -> None:
    with pytest.raises(BadInputError, match="does not divide the physics rate 240"):
        sim(room_layout(), Pose2D(2, 2, 0), rate_hz=7.0)
    from .helpers import robot

    with pytest.raises(BadInputError, match="control rate 50 Hz"):
        Simulation(room_layout(), robot(), Pose2D(2, 2, 0), control_rate_hz=50.0)
    with sim(room_layout(), Pose2D(2, 2, 0), rate_hz=30.0) as s:
        assert s.camera_period_steps == 8


def test_gui_without_a_display_is_a_clear_error(monkeypatch: pytest.MonkeyPatch) -> None:
    from testbench.sim.simulation import Simulation

    from .helpers import robot

    monkeypatch.delenv("DISPLAY", raising=False)
    with pytest.raises(BadInputError, match="needs a display"):
        Simulation(room_layout(), robot(), Pose2D(2, 2, 0), gui=True)


def test_bad_commands_and_violent_pushes_are_safe() -> None:
    shove = {"type": "push", "start_s": 0.0, "duration_s": 1.0, "force": [5000, 0, 0]}
    with sim(room_layout(6.0, 4.0), Pose2D(3.0, 2.0, 0.0), faults=[shove]) as s:
        s.send(Twist(float("nan"), 0.0, 0.0))
        s.step()
        assert s.base.command == Twist()
        s.run_for(1.5)
        # Thrown at the wall at the speed cap: held inside the room, one collision.
        assert s.true_pose().x < 6.0 - 0.05 - s.robot_model.geometry.body_radius_m + 0.02
        assert s.collisions == 1
