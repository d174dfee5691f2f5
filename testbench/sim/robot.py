"""The simulated holonomic base: a dynamic PyBullet body whose velocity is servoed to the command.

World frame: x east, y north, z up; body frame REP-103. Each physics step the base's velocity is
moved from its *measured* value toward the (latency-delayed, clamped) command by at most the
robot's acceleration limits, so contacts and pushes act on it and it recovers at the rate a
real drive would. The body is kept planar (z = 0, roll = pitch = 0) and does not touch the
floor (no friction; the omni wheels are modelled by the servo, their joints turn only for show).
"""

from __future__ import annotations

import collections
import logging
import math
from dataclasses import dataclass
from typing import Any

import pybullet as p

from gcvln.types import Pose2D, Twist, wrap_angle
from testbench.hal.constants import DeltaOmniGeometry
from testbench.hal.kinematics import inverse as wheel_rim_speeds
from testbench.robot_model import RobotModel
from testbench.sim.faults import FaultSchedule

log = logging.getLogger(__name__)

# Contact points closer than this (m) count as touching; Bullet reports slightly separated
# points within its contact margin too.
CONTACT_DISTANCE_M = 1e-3
# A contact episode ends only after this long without contact, so scraping along a wall or
# solver jitter is one collision, not one per step.
CONTACT_RELEASE_S = 0.25
# Hard cap on the body's speed (m/s), whatever pushes it: at 240 Hz it moves at most 12.5 mm a
# step, well under a wall's thickness (0.1 m), so a violent push cannot tunnel through a wall.
TUNNEL_SAFE_SPEED_M_S = 3.0


@dataclass(frozen=True)
class BaseMeasurement:
    """What the simulated drive measures: body twist, wheel odometry (odom = start pose),
    cumulative rim distances of the wheels at 60, 180, -60 degrees (m), stamp in sim seconds."""

    twist: Twist
    odom: Pose2D
    wheel_distances_m: tuple[float, float, float]
    stamp_s: float


def yaw_quaternion(yaw_rad: float) -> tuple[float, float, float, float]:
    return (0.0, 0.0, math.sin(yaw_rad / 2.0), math.cos(yaw_rad / 2.0))


def quaternion_yaw(q: tuple[float, ...]) -> float:
    x, y, z, w = q
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


class SimBase:
    """The TRIGGER-A body in one physics client; driven by `Simulation`, not stepped by itself."""

    def __init__(
        self,
        client_id: int,
        robot: RobotModel,
        start: Pose2D,
        physics_dt_s: float,
        faults: FaultSchedule,
        floor_body: int | None = None,
    ) -> None:
        self._cid = client_id
        self.robot = robot
        self._geometry = DeltaOmniGeometry(
            wheel_distance_m=robot.kinematics.wheel_distance_m,
            wheel_radius_m=robot.kinematics.wheel_radius_m,
            odom_width_m=robot.kinematics.odometry_width_m,
        )
        self._dt = physics_dt_s
        self._faults = faults
        self.body = p.loadURDF(
            str(robot.urdf_path),
            basePosition=(start.x, start.y, 0.0),
            baseOrientation=yaw_quaternion(start.yaw),
            useFixedBase=False,
            physicsClientId=client_id,
        )
        n_joints = p.getNumJoints(self.body, physicsClientId=client_id)
        self.link_index: dict[str, int] = {}
        self.wheel_joints: list[int] = []
        for j in range(n_joints):
            info = p.getJointInfo(self.body, j, physicsClientId=client_id)
            self.link_index[info[12].decode()] = j
            if info[2] == p.JOINT_REVOLUTE and info[1].decode().startswith("wheel_"):
                self.wheel_joints.append(j)
        for j in self.wheel_joints:
            # Free-spinning wheels: their angle is set from the kinematics, not by motors.
            p.setJointMotorControl2(
                self.body, j, p.VELOCITY_CONTROL, force=0.0, physicsClientId=client_id
            )
        if floor_body is not None:
            for link in range(-1, n_joints):
                p.setCollisionFilterPair(
                    self.body, floor_body, link, -1, 0, physicsClientId=client_id
                )
        self._start = start
        self._cmd_queue: collections.deque[tuple[float, Twist]] = collections.deque()
        self._command = Twist()
        self._wheel_angles = [0.0] * len(self.wheel_joints)
        self._wheel_dist = [0.0, 0.0, 0.0]
        self._odom = Pose2D()
        self._twist = Twist()
        self._stamp_s = 0.0
        self._pose = start
        # the base's (position, linear and angular velocity, yaw) as after_step read them, for
        # the next before_step: only this class moves the body, and not in between
        self._measured: tuple[Any, Any, Any, float] | None = None
        self._contact_bodies: frozenset[int] = frozenset()
        self._last_contact_s = -math.inf
        self._collisions = 0
        # one entry per counted collision: (time s, world pose, bodies touched)
        self.collision_log: list[tuple[float, Pose2D, frozenset[int]]] = []
        self.obstacle_bodies: frozenset[int] | None = None  # None: anything but the floor

    # -- commands -------------------------------------------------------------------------
    def set_command(self, twist: Twist, now_s: float) -> None:
        """Command a body-frame twist; it takes effect after any command_latency fault."""
        latency = self._faults.total("command_latency", now_s, "latency_s")
        if latency > 0.0:
            self._faults.note("command_latency", now_s, "commands_delayed")
        self._cmd_queue.append((now_s + max(0.0, latency), self._clamp(twist)))

    def _clamp(self, twist: Twist) -> Twist:
        lim = self.robot.limits
        speed = math.hypot(twist.vx, twist.vy)
        scale = lim.max_linear_speed_m_s / speed if speed > lim.max_linear_speed_m_s else 1.0
        if not all(math.isfinite(v) for v in (twist.vx, twist.vy, twist.wz)):
            log.warning("non-finite velocity command %s replaced by zero", twist)
            return Twist()
        wz = max(-lim.max_angular_speed_rad_s, min(lim.max_angular_speed_rad_s, twist.wz))
        return Twist(twist.vx * scale, twist.vy * scale, wz)

    @property
    def command(self) -> Twist:
        """The command currently acting on the base (after latency)."""
        return self._command

    # -- physics step ---------------------------------------------------------------------
    def before_step(self, now_s: float) -> None:
        """Servo the velocity, keep the body planar, apply pushes. Call before stepSimulation."""
        while self._cmd_queue and self._cmd_queue[0][0] <= now_s + 1e-12:
            self._command = self._cmd_queue.popleft()[1]
        cid = self._cid
        if self._measured is None:
            pos, orn = p.getBasePositionAndOrientation(self.body, physicsClientId=cid)
            lin, ang = p.getBaseVelocity(self.body, physicsClientId=cid)
            yaw = quaternion_yaw(orn)
        else:  # nothing moved the base since after_step read it
            pos, lin, ang, yaw = self._measured
        self._measured = None
        c, s = math.cos(yaw), math.sin(yaw)
        cmd = self._command
        target_x = c * cmd.vx - s * cmd.vy
        target_y = s * cmd.vx + c * cmd.vy
        dvx, dvy = target_x - lin[0], target_y - lin[1]
        dv = math.hypot(dvx, dvy)
        dv_max = self.robot.limits.max_linear_accel_m_s2 * self._dt
        if dv > dv_max:
            dvx, dvy = dvx * dv_max / dv, dvy * dv_max / dv
        dw_max = self.robot.limits.max_angular_accel_rad_s2 * self._dt
        wz = ang[2] + max(-dw_max, min(dw_max, cmd.wz - ang[2]))
        vx_new, vy_new = lin[0] + dvx, lin[1] + dvy
        speed = math.hypot(vx_new, vy_new)
        if speed > TUNNEL_SAFE_SPEED_M_S:
            vx_new *= TUNNEL_SAFE_SPEED_M_S / speed
            vy_new *= TUNNEL_SAFE_SPEED_M_S / speed
        p.resetBasePositionAndOrientation(
            self.body, (pos[0], pos[1], 0.0), yaw_quaternion(yaw), physicsClientId=cid
        )
        p.resetBaseVelocity(self.body, (vx_new, vy_new, 0.0), (0.0, 0.0, wz), physicsClientId=cid)
        fx, fy, fz = self._faults.push_force_n(now_s)
        if fx or fy or fz:
            self._faults.note("push", now_s, "steps_pushed")
            com = (pos[0], pos[1], self.robot.mass.body_com_z_m)
            p.applyExternalForce(
                self.body, -1, (fx, fy, fz), com, p.WORLD_FRAME, physicsClientId=cid
            )

    def after_step(self, now_s: float) -> None:
        """Measure the motion, integrate wheel odometry, count collisions. Call after stepping."""
        cid = self._cid
        pos, orn = p.getBasePositionAndOrientation(self.body, physicsClientId=cid)
        lin, ang = p.getBaseVelocity(self.body, physicsClientId=cid)
        yaw = quaternion_yaw(orn)
        self._measured = (pos, lin, ang, yaw)
        c, s = math.cos(yaw), math.sin(yaw)
        twist = Twist(c * lin[0] + s * lin[1], -s * lin[0] + c * lin[1], ang[2])
        self._twist = twist
        self._pose = Pose2D(pos[0], pos[1], yaw)
        dt = self._dt
        self._odom = self._odom.compose(Pose2D(twist.vx * dt, twist.vy * dt, twist.wz * dt))
        rims = wheel_rim_speeds(twist, self._geometry)
        radius = self.robot.kinematics.wheel_radius_m
        for i, rim in enumerate(rims):
            self._wheel_dist[i] += rim * dt
            if i < len(self._wheel_angles):
                self._wheel_angles[i] = wrap_angle(self._wheel_angles[i] + rim / radius * dt)
        self._stamp_s = now_s
        self._update_contacts(now_s)

    def _update_contacts(self, now_s: float) -> None:
        touching = set()
        for point in p.getContactPoints(bodyA=self.body, physicsClientId=self._cid):
            other = point[2]
            if point[8] <= CONTACT_DISTANCE_M and (
                self.obstacle_bodies is None or other in self.obstacle_bodies
            ):
                touching.add(other)
        if touching:
            if now_s - self._last_contact_s > CONTACT_RELEASE_S:
                self._collisions += 1
                self.collision_log.append((now_s, self._pose, frozenset(touching)))
                log.info(
                    "collision %d at t=%.3f s with bodies %s",
                    self._collisions,
                    now_s,
                    sorted(touching),
                )
            self._last_contact_s = now_s
        self._contact_bodies = frozenset(touching)

    def sync_visuals(self) -> None:
        """Turn the wheel joints to their kinematic angles (before rendering)."""
        for joint, angle in zip(self.wheel_joints, self._wheel_angles, strict=False):
            p.resetJointState(self.body, joint, angle, 0.0, physicsClientId=self._cid)

    # -- readings -------------------------------------------------------------------------
    @property
    def pose(self) -> Pose2D:
        """Ground-truth base_link pose in the world frame."""
        return self._pose

    @property
    def twist(self) -> Twist:
        """Measured body-frame twist."""
        return self._twist

    @property
    def collisions(self) -> int:
        return self._collisions

    @property
    def in_contact(self) -> bool:
        return bool(self._contact_bodies)

    @property
    def contact_bodies(self) -> frozenset[int]:
        return self._contact_bodies

    @property
    def wheel_angles_rad(self) -> tuple[float, ...]:
        return tuple(self._wheel_angles)

    def measurement(self) -> BaseMeasurement:
        return BaseMeasurement(
            self._twist,
            self._odom,
            (self._wheel_dist[0], self._wheel_dist[1], self._wheel_dist[2]),
            self._stamp_s,
        )
