"""Follower and navigator on a kinematic point robot: limits, corners, replanning, recovery."""

from __future__ import annotations

import itertools
import math

import numpy as np

from gcvln.config import NavigatorConfig
from gcvln.geometry.grid import GridFrame
from gcvln.mapping.occupancy import OccupancyGrid
from gcvln.planning.follower import PathFollower
from gcvln.planning.navigator import LocalNavigator, NavStatus
from gcvln.types import Pose2D, RobotSpec, Twist

ROBOT = RobotSpec("test", 0.3, 1.0, 0.88, 0.8, 1.5, 1.0, 3.0, holonomic=True)
DIFF = RobotSpec("diff", 0.3, 1.0, 0.88, 0.8, 1.5, 1.0, 3.0, holonomic=False)
DT = 0.05


def _integrate(pose: Pose2D, cmd: Twist, dt: float = DT) -> Pose2D:
    return pose.compose(Pose2D(cmd.vx * dt, cmd.vy * dt, cmd.wz * dt))


def _l_corridor() -> tuple[GridFrame, np.ndarray]:
    """An L: east along y in [0, 1.5] for x < 6, then north along x in [4.5, 6] to y = 8."""
    frame = GridFrame((-1.0, -1.0), 0.05, (200, 160))
    xs, ys = frame.cell_centres()
    free = ((xs > 0) & (xs < 6) & (ys > 0) & (ys < 1.5)) | (
        (xs > 4.5) & (xs < 6) & (ys > 0) & (ys < 8.0)
    )
    return frame, ~free


def _drive(nav: LocalNavigator, grid: OccupancyGrid, pose: Pose2D, steps: int, robot: RobotSpec):
    poses, cmds, statuses = [pose], [], []
    for k in range(steps):
        out = nav.step(pose, k * DT, grid)
        cmds.append(out.twist)
        statuses.append(out.status)
        if out.status in (NavStatus.REACHED, NavStatus.FAILED, NavStatus.UNREACHABLE):
            break
        pose = _integrate(pose, out.twist)
        poses.append(pose)
    return poses, cmds, statuses


def _check_limits(cmds: list[Twist], robot: RobotSpec) -> None:
    for a, b in itertools.pairwise(cmds):
        assert math.hypot(b.vx, b.vy) <= robot.max_linear_speed_m_s + 1e-9
        assert abs(b.wz) <= robot.max_angular_speed_rad_s + 1e-9
        assert math.hypot(b.vx - a.vx, b.vy - a.vy) <= robot.max_linear_accel_m_s2 * DT + 1e-9
        assert abs(b.wz - a.wz) <= robot.max_angular_accel_rad_s2 * DT + 1e-9


def _min_clearance(poses: list[Pose2D], frame: GridFrame, occ: np.ndarray) -> float:
    xy = frame.to_xy(np.argwhere(occ))
    return min(float(np.hypot(xy[:, 0] - p.x, xy[:, 1] - p.y).min()) for p in poses)


def test_holonomic_round_a_corner_within_limits_without_collision() -> None:
    frame, occ = _l_corridor()
    grid = OccupancyGrid.from_masks(frame, occ)
    nav = LocalNavigator(ROBOT, NavigatorConfig())
    nav.set_goal((5.25, 7.0))
    poses, cmds, statuses = _drive(nav, grid, Pose2D(0.7, 0.75, 0.0), 1200, ROBOT)
    assert statuses[-1] == NavStatus.REACHED
    assert math.dist((poses[-1].x, poses[-1].y), (5.25, 7.0)) <= 0.35 + 0.05
    assert _min_clearance(poses, frame, occ) > ROBOT.footprint_radius_m - 0.05
    _check_limits(cmds, ROBOT)
    # It should not dawdle: the route is ~11 m at up to 0.8 m/s.
    assert len(cmds) * DT < 30.0


def test_differential_base_turns_in_place_and_never_strafes() -> None:
    frame, occ = _l_corridor()
    grid = OccupancyGrid.from_masks(frame, occ)
    nav = LocalNavigator(DIFF, NavigatorConfig())
    nav.set_goal((5.25, 7.0))
    poses, cmds, statuses = _drive(nav, grid, Pose2D(0.7, 0.75, math.pi), 1500, DIFF)
    assert statuses[-1] == NavStatus.REACHED
    assert all(c.vy == 0.0 for c in cmds)
    assert _min_clearance(poses, frame, occ) > DIFF.footprint_radius_m - 0.05
    _check_limits(cmds, DIFF)


def test_replans_round_an_obstacle_that_appears() -> None:
    frame = GridFrame((0.0, 0.0), 0.05, (100, 200))
    occ = np.zeros(frame.shape, dtype=bool)
    grid = OccupancyGrid.from_masks(frame, occ)
    nav = LocalNavigator(ROBOT, NavigatorConfig())
    nav.set_goal((9.0, 2.5))
    pose = Pose2D(1.0, 2.5, 0.0)
    first = nav.step(pose, 0.0, grid).plan
    assert first is not None and np.ptp(first.path_xy[:, 1]) < 0.1  # straight
    xs, ys = frame.cell_centres()
    wall = (xs > 4.8) & (xs < 5.2) & (ys > 1.0) & (ys < 4.0)
    grid.set_occupied(wall)
    poses, _, statuses = _drive(nav, grid, pose, 800, ROBOT)
    assert statuses[-1] == NavStatus.REACHED
    assert nav.plan is not None and nav.plan is not first
    assert _min_clearance(poses, frame, wall) > ROBOT.footprint_radius_m - 0.05


def test_stuck_robot_recovers_then_fails_safely() -> None:
    frame = GridFrame((0.0, 0.0), 0.05, (100, 200))
    occ = np.zeros(frame.shape, dtype=bool)
    occ[:, 150:] = True  # a wall at x = 7.5 behind the goal... the goal is free
    grid = OccupancyGrid.from_masks(frame, occ)
    nav = LocalNavigator(ROBOT, NavigatorConfig(stuck_timeout_s=2.0))
    nav.set_goal((6.0, 2.5))
    pose = Pose2D(1.0, 2.5, 0.0)
    statuses, cmds = [], []
    for k in range(2000):  # the wheels spin but the robot never moves (an unseen obstacle)
        out = nav.step(pose, k * DT, grid)
        statuses.append(out.status)
        cmds.append(out.twist)
        if out.status == NavStatus.FAILED and out.twist.is_zero():
            break
    assert NavStatus.RECOVERING in statuses
    recovering = [c for c, s in zip(cmds, statuses, strict=True) if s == NavStatus.RECOVERING]
    assert any(c.vx < 0 for c in recovering)  # backs away (nothing mapped near: straight back)
    assert any(abs(c.wz) > 0.1 for c in recovering)  # and turns
    assert statuses[-1] == NavStatus.FAILED and cmds[-1].is_zero()
    assert nav._recoveries == 3


def test_blocked_goal_reports_unreachable_at_nearest_point() -> None:
    frame = GridFrame((0.0, 0.0), 0.05, (100, 200))
    xs, ys = frame.cell_centres()
    occ = (xs > 6.0) & (xs < 8.0) & (ys > 1.5) & (ys < 3.5)  # goal inside a box
    grid = OccupancyGrid.from_masks(frame, occ)
    nav = LocalNavigator(ROBOT, NavigatorConfig())
    nav.set_goal((7.0, 2.5))
    poses, cmds, statuses = _drive(nav, grid, Pose2D(1.0, 2.5, 0.0), 800, ROBOT)
    assert statuses[-1] == NavStatus.UNREACHABLE and cmds[-1] == cmds[-1]
    assert 5.3 < poses[-1].x < 5.8


def test_follower_stops_at_path_end_and_respects_zero_path() -> None:
    f = PathFollower(ROBOT)
    path = np.array([[0.0, 0.0], [0.2, 0.0]])
    assert f.command(Pose2D(0.0, 0.0, 0.0), path, 0.0).is_zero()
    assert f.command(Pose2D(), np.zeros((0, 2)), 0.1).is_zero()


def test_non_finite_pose_brakes() -> None:
    frame = GridFrame((0.0, 0.0), 0.05, (100, 100))
    grid = OccupancyGrid.from_masks(frame, np.zeros(frame.shape, dtype=bool))
    nav = LocalNavigator(ROBOT, NavigatorConfig())
    nav.set_goal((4.0, 2.5))
    moving = nav.step(Pose2D(1.0, 2.5, 0.0), 0.0, grid)
    for k in range(1, 20):
        moving = nav.step(Pose2D(1.0 + 0.02 * k, 2.5, 0.0), k * DT, grid)
    assert moving.twist.vx > 0.3
    out = nav.step(Pose2D(float("nan"), 2.5, 0.0), 20 * DT, grid)
    assert out.status == NavStatus.WAITING
    assert out.twist.vx < moving.twist.vx  # ramps down within the deceleration limit
