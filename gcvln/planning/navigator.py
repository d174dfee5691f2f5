"""Local navigation to a goal point: plan on the live map, follow, replan, detect stuck, recover.

Odom frame, metres, seconds. The navigator never moves the robot other than by commands: when it
is stuck it backs away from the nearest obstacle and turns, then replans; after too many fruitless
recoveries it reports FAILED and commands zero.
"""

from __future__ import annotations

import enum
import logging
import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from gcvln.config import NavigatorConfig
from gcvln.mapping.occupancy import OccupancyGrid
from gcvln.planning.fmm import BoolArray, FmmPlanner, Plan
from gcvln.planning.follower import FollowerConfig, PathFollower
from gcvln.planning.trail import DrivenTrail
from gcvln.types import Pose2D, RobotSpec, Twist

log = logging.getLogger(__name__)

# The fallback map is planned on only when it brings the plan's end this much nearer the goal.
_FALLBACK_GAIN_M = 0.25


class NavStatus(str, enum.Enum):
    IDLE = "idle"
    DRIVING = "driving"
    REACHED = "reached"
    RECOVERING = "recovering"
    UNREACHABLE = "unreachable"  # arrived at the reachable point nearest a blocked goal
    FAILED = "failed"  # stuck after every recovery, or no passable cell near the robot
    WAITING = "waiting"  # the pose is not usable (not finite): braking until it is


@dataclass(frozen=True)
class NavStep:
    """One control step's output: the command, the navigator's state and the current plan."""

    twist: Twist
    status: NavStatus
    plan: Plan | None


class LocalNavigator:
    """Drives to one goal at a time over an `OccupancyGrid` that keeps changing."""

    def __init__(
        self,
        robot: RobotSpec,
        config: NavigatorConfig | None = None,
        follower: FollowerConfig | None = None,
    ) -> None:
        """config: the agent's navigator group; follower: the path follower's tuning (default:
        goal tolerance and speed cap from the config)."""
        self.robot = robot
        self.params = config or NavigatorConfig()
        fp = follower or FollowerConfig(
            goal_tolerance_m=self.params.waypoint_tolerance_m,
            max_linear_speed_m_s=self.params.max_linear_speed_m_s,
        )
        self.follower = PathFollower(robot, fp)
        self.planner = FmmPlanner(
            unknown_cell_cost=self.params.unknown_cell_cost, clearance_m=self.params.clearance_m
        )
        self.goal_xy: tuple[float, float] | None = None
        self.plan: Plan | None = None
        self._plan_version = -1
        self._plan_stamp_s = -math.inf
        self._history: deque[tuple[float, Pose2D]] = deque()
        self._recovery: list[tuple[float, Twist]] = []  # (end time, command) phases
        self._recoveries = 0
        self._failed = False
        self.trail = DrivenTrail()  # kept across goals: the whole run's driven ground
        self._blocked_cache: tuple[int, int, BoolArray] | None = None
        self._on_fallback = False  # the current plan was made on the fallback map

    def set_goal(self, goal_xy: tuple[float, float]) -> None:
        self.goal_xy = (float(goal_xy[0]), float(goal_xy[1]))
        self.plan = None
        self._history.clear()
        self._recovery = []
        self._recoveries = 0
        self._failed = False
        self.follower.reset()

    def cancel(self) -> None:
        self.goal_xy = None
        self.plan = None
        self._recovery = []

    # ------------------------------------------------------------------------------------------
    def _blocked(self, grid: OccupancyGrid, fallback: bool = False) -> BoolArray:
        """Cells the robot's centre must not enter: the obstacles inflated by the footprint
        radius; the fallback's (`fallback`) inflated by `squeeze_m` less, with the driven
        trail's cells open when `trail_passable` (occupied ones too: gcvln.planning.trail)."""
        radius = self.robot.footprint_radius_m
        if not fallback:
            return grid.inflated(radius)
        cache = self._blocked_cache
        if cache is not None and cache[0] == grid.version and cache[1] == len(self.trail):
            return cache[2]
        out = grid.inflated(max(radius - self.params.squeeze_m, 0.0))
        if self.params.trail_passable:
            out = self.trail.open_cells(out, grid.frame)
        self._blocked_cache = (grid.version, len(self.trail), out)
        return out

    def _replan(self, pose: Pose2D, grid: OccupancyGrid, stamp_s: float) -> None:
        """Plan on the inflated map; when that leaves the goal out of reach and the fallback
        map (a squeeze, the driven trail) brings the robot nearer it, plan on that instead."""
        assert self.goal_xy is not None
        start = (pose.x, pose.y)
        self.plan = self.planner.plan(
            grid.frame, self._blocked(grid), grid.unknown, start, self.goal_xy
        )
        self._on_fallback = False
        p = self.params
        if (p.trail_passable or p.squeeze_m > 0.0) and (self.plan is None or self.plan.snapped):
            other = self.planner.plan(
                grid.frame, self._blocked(grid, True), grid.unknown, start, self.goal_xy
            )
            if other is not None and (
                self.plan is None
                or math.dist(other.goal_xy, self.goal_xy)
                < math.dist(self.plan.goal_xy, self.goal_xy) - _FALLBACK_GAIN_M
            ):
                self.plan, self._on_fallback = other, True
                log.debug("planning on the fallback map (squeeze, driven trail)")
        self._plan_version = grid.version
        self._plan_stamp_s = stamp_s
        self.follower.reset()
        if self.plan is not None:
            log.debug("planned %.2f m to %s", self.plan.length_m, self.plan.goal_xy)

    def _path_blocked(self, pose: Pose2D, grid: OccupancyGrid) -> bool:
        if self.plan is None:
            return True
        path = self.plan.path_xy
        d = np.hypot(path[:, 0] - pose.x, path[:, 1] - pose.y)
        ahead = path[(d <= self.params.blocked_lookahead_m) & (d > self.robot.footprint_radius_m)]
        if ahead.size == 0:
            return False
        cells = grid.frame.to_cell(ahead)
        cells = cells[grid.frame.inside(cells)]
        return bool(self._blocked(grid, self._on_fallback)[cells[:, 0], cells[:, 1]].any())

    def _deviation_m(self, pose: Pose2D) -> float:
        if self.plan is None:
            return math.inf
        path = self.plan.path_xy
        return float(np.hypot(path[:, 0] - pose.x, path[:, 1] - pose.y).min())

    def _stuck(self, pose: Pose2D, stamp_s: float) -> bool:
        p = self.params
        self._history.append((stamp_s, pose))
        while self._history and stamp_s - self._history[0][0] > p.stuck_timeout_s:
            self._history.popleft()
        first_s = self._history[0][0]
        if stamp_s - first_s < 0.95 * p.stuck_timeout_s:
            return False
        moved = max(pose.distance_to(q) for _, q in self._history)
        turned = max(abs(math.remainder(pose.yaw - q.yaw, 2 * math.pi)) for _, q in self._history)
        return moved < p.stuck_distance_m and turned < p.stuck_rotation_rad

    def _start_recovery(self, pose: Pose2D, grid: OccupancyGrid, stamp_s: float) -> None:
        """Back away from the nearest obstacle (body frame), then turn toward the goal side."""
        p = self.params
        self._recoveries += 1
        away = self._away_from_obstacles(pose, grid)
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        bx, by = c * away[0] + s * away[1], -s * away[0] + c * away[1]
        if not self.robot.holonomic:
            bx, by = (-1.0 if bx < 0.5 else 1.0), 0.0  # reverse unless the way out is ahead
        back = Twist(p.backoff_speed_m_s * bx, p.backoff_speed_m_s * by, 0.0)
        turn_sign = 1.0 if self._recoveries % 2 else -1.0
        turn = Twist(0.0, 0.0, turn_sign * 0.5 * self.robot.max_angular_speed_rad_s)
        self._recovery = [(stamp_s + p.backoff_s, back), (stamp_s + p.backoff_s + p.rotate_s, turn)]
        self._history.clear()
        log.info("stuck at (%.2f, %.2f): recovery %d", pose.x, pose.y, self._recoveries)

    def _away_from_obstacles(self, pose: Pose2D, grid: OccupancyGrid) -> tuple[float, float]:
        occ = grid.occupied
        f = grid.frame
        r = math.ceil(1.0 / f.cell_m)
        cell = f.to_cell(np.array([pose.x, pose.y]))
        r0, c0 = max(int(cell[0]) - r, 0), max(int(cell[1]) - r, 0)
        rows, cols = np.nonzero(occ[r0 : int(cell[0]) + r + 1, c0 : int(cell[1]) + r + 1])
        if rows.size == 0:
            return (-math.cos(pose.yaw), -math.sin(pose.yaw))  # nothing seen: straight back
        xy = f.to_xy(np.stack([rows + r0, cols + c0], axis=-1))
        d = xy - np.array([pose.x, pose.y])
        w = 1.0 / np.maximum(np.hypot(d[:, 0], d[:, 1]), f.cell_m) ** 2
        v = -(d * w[:, None]).sum(axis=0)
        n = float(np.hypot(*v))
        return (
            (float(v[0] / n), float(v[1] / n))
            if n > 1e-9
            else (-math.cos(pose.yaw), -math.sin(pose.yaw))
        )

    # ------------------------------------------------------------------------------------------
    def step(self, pose: Pose2D, stamp_s: float, grid: OccupancyGrid) -> NavStep:
        """One control step: the command to send now and the navigator's status."""
        p = self.params
        if self.goal_xy is None:
            return NavStep(self.follower.brake(stamp_s), NavStatus.IDLE, None)
        if self._failed:
            return NavStep(self.follower.brake(stamp_s), NavStatus.FAILED, self.plan)
        if not all(math.isfinite(v) for v in (pose.x, pose.y, pose.yaw)):
            log.warning("pose %s is not finite: braking", pose)
            return NavStep(self.follower.brake(stamp_s), NavStatus.WAITING, self.plan)
        if self.params.clear_footprint_fraction > 0:
            grid.mark_free_disc(
                (pose.x, pose.y), p.clear_footprint_fraction * self.robot.footprint_radius_m
            )
        if p.trail_passable:
            self.trail.add((pose.x, pose.y))

        while self._recovery and stamp_s >= self._recovery[0][0]:
            self._recovery.pop(0)
            if not self._recovery:
                self._replan(pose, grid, stamp_s)
        if self._recovery:
            return NavStep(
                self.follower.drive(self._recovery[0][1], stamp_s), NavStatus.RECOVERING, self.plan
            )

        due = stamp_s - self._plan_stamp_s >= p.replan_period_s
        if (
            self.plan is None
            or (grid.version != self._plan_version and due)
            or self._deviation_m(pose) > p.deviation_replan_m
            or (due and self._path_blocked(pose, grid))
        ):
            self._replan(pose, grid, stamp_s)
        if self.plan is None:
            self._failed = True
            log.warning("no passable cell near the robot at (%.2f, %.2f)", pose.x, pose.y)
            return NavStep(self.follower.brake(stamp_s), NavStatus.FAILED, None)

        end = self.plan.goal_xy
        tol = self.follower.params.goal_tolerance_m
        if math.dist((pose.x, pose.y), end) <= tol:
            status = NavStatus.REACHED
            if self.plan.snapped and math.dist(end, self.goal_xy) > tol:
                status = NavStatus.UNREACHABLE
            self._history.clear()
            return NavStep(self.follower.brake(stamp_s), status, self.plan)

        if self._stuck(pose, stamp_s):
            if self._recoveries >= p.max_recoveries:
                self._failed = True
                log.warning("still stuck after %d recoveries: giving up", self._recoveries)
                return NavStep(self.follower.brake(stamp_s), NavStatus.FAILED, self.plan)
            self._start_recovery(pose, grid, stamp_s)
            return NavStep(
                self.follower.drive(self._recovery[0][1], stamp_s), NavStatus.RECOVERING, self.plan
            )

        blocked = self._blocked(grid, self._on_fallback)
        twist = self.follower.command(
            pose, self.plan.path_xy, stamp_s, lambda a, b: _segment_clear(grid, blocked, a, b)
        )
        return NavStep(twist, NavStatus.DRIVING, self.plan)


def _segment_clear(
    grid: OccupancyGrid, blocked: np.ndarray, a: tuple[float, float], b: tuple[float, float]
) -> bool:
    """Whether every half-cell sample of the segment lies on a non-blocked cell. The start cell
    is skipped: the robot may stand in an inflated cell after being pushed there."""
    f = grid.frame
    n = max(2, math.ceil(math.dist(a, b) / (0.5 * f.cell_m)) + 1)
    t = np.linspace(0.0, 1.0, n)[1:, None]
    pts = np.asarray(a) + t * (np.asarray(b) - np.asarray(a))
    cells = f.to_cell(pts)
    inside = f.inside(cells)
    if not inside.all():
        return False
    return not bool(blocked[cells[:, 0], cells[:, 1]].any())
