"""The reference agent on a kinematic point robot: it must follow the path and stop at its end."""

from __future__ import annotations

import math

import numpy as np

from gcvln.types import Observation, Pose2D, PoseStamped, RobotSpec, Stop, Twist
from testbench.agents.reference import ReferenceAgent

ROBOT = RobotSpec("test", 0.37, 1.0, 0.88, 0.8, 1.5, 1.0, 2.0)


def integrate(pose: Pose2D, twist: Twist, dt: float) -> Pose2D:
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    return Pose2D(
        pose.x + (c * twist.vx - s * twist.vy) * dt,
        pose.y + (s * twist.vx + c * twist.vy) * dt,
        pose.yaw + twist.wz * dt,
    )


def drive(path: list[list[float]], start: Pose2D, steps: int = 2000) -> tuple[list[Pose2D], bool]:
    agent = ReferenceAgent(path, ROBOT)
    pose, trace = start, [start]
    for k in range(steps):
        action = agent.step(Observation(k * 0.05, PoseStamped(pose, k * 0.05)))
        if isinstance(action, Stop):
            return trace, True
        assert math.hypot(action.vx, action.vy) <= ROBOT.max_linear_speed_m_s + 1e-9
        assert abs(action.wz) <= ROBOT.max_angular_speed_rad_s + 1e-9
        pose = integrate(pose, action, 0.05)
        trace.append(pose)
    return trace, False


def test_follows_an_l_path_and_stops_at_the_end() -> None:
    path = [[0.0, 0.0], [4.0, 0.0], [4.0, 3.0]]
    trace, stopped = drive(path, Pose2D(0, 0, 0))
    assert stopped
    end = trace[-1]
    assert math.hypot(end.x - 4.0, end.y - 3.0) <= 0.15
    pts = np.array([[p.x, p.y] for p in trace])
    # Never far from the L: distance to the nearer leg stays small (corner cut by the lookahead).
    off = np.minimum(np.abs(pts[:, 1]) + np.maximum(pts[:, 0] - 4.0, 0), np.abs(pts[:, 0] - 4.0))
    assert off.max() < 0.5
    driven = np.linalg.norm(np.diff(pts, axis=0), axis=1).sum()
    assert driven < 7.0 * 1.05


def test_holds_still_without_pose() -> None:
    agent = ReferenceAgent([[0, 0], [1, 0]], ROBOT)
    assert agent.step(Observation(0.0, None)) == Twist()
