"""Path follower: body-frame velocity commands along a path, within the robot's limits.

Poses and paths are in the odom frame (metres, radians); commands are `Twist` in the body frame
(x forward, y left). A holonomic base moves straight at the lookahead point while turning to face
it (the camera looks where the robot goes); a differential base turns in place first when the
heading error is large.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from gcvln.types import FloatArray, Pose2D, RobotSpec, Twist, wrap_angle


@dataclass(frozen=True)
class FollowerConfig:
    """Tuning of the follower (metres, seconds, radians)."""

    lookahead_m: float = 0.6
    goal_tolerance_m: float = 0.35
    heading_gain: float = 2.0
    rotate_in_place_rad: float = 0.9  # differential base: turn first above this heading error
    max_strafe_error_rad: float = 1.2  # holonomic: above this error, slow to a crawl while turning
    speed_fraction: float = 1.0  # of the top speed
    max_linear_speed_m_s: float | None = None  # a top speed below the robot's (None: the robot's)
    max_dt_s: float = 0.25


SegmentCheck = Callable[[tuple[float, float], tuple[float, float]], bool]


def _limit(value: float, previous: float, max_delta: float) -> float:
    return min(max(value, previous - max_delta), previous + max_delta)


class PathFollower:
    """Pure-pursuit follower with speed, acceleration and goal-approach limits."""

    def __init__(self, robot: RobotSpec, params: FollowerConfig | None = None) -> None:
        self.robot = robot
        self.params = params or FollowerConfig()
        self._last = Twist()
        self._last_stamp_s: float | None = None
        self._progress = 0

    def reset(self) -> None:
        """Forget the path progress (call when the path changes)."""
        self._progress = 0

    def stop(self) -> None:
        """Forget the previous command too (the base has stopped)."""
        self._last = Twist()
        self._last_stamp_s = None
        self._progress = 0

    @property
    def top_speed_m_s(self) -> float:
        """The linear speed limit: the robot's, or the config's cap when lower."""
        cap = self.params.max_linear_speed_m_s
        limit = self.robot.max_linear_speed_m_s
        return limit if cap is None else min(limit, cap)

    @property
    def last_command(self) -> Twist:
        return self._last

    def remaining_m(self, pose: Pose2D, path_xy: FloatArray) -> float:
        """Distance along the path from the point nearest the robot to the end."""
        i = self._nearest(pose, path_xy)
        seg = np.diff(path_xy[i:], axis=0)
        return float(math.dist(pose.xy, path_xy[i]) + np.hypot(seg[:, 0], seg[:, 1]).sum())

    def _nearest(self, pose: Pose2D, path_xy: FloatArray) -> int:
        # Search forward from the last progress only, so a looping path is not short-cut.
        lo = min(self._progress, len(path_xy) - 1)
        hi = min(len(path_xy), lo + 200)
        d = np.hypot(path_xy[lo:hi, 0] - pose.x, path_xy[lo:hi, 1] - pose.y)
        i = lo + int(np.argmin(d))
        self._progress = i
        return i

    def _lookahead(
        self, pose: Pose2D, path_xy: FloatArray, i: int, clear: SegmentCheck | None
    ) -> FloatArray:
        need = self.params.lookahead_m
        j_end = len(path_xy) - 1
        for j in range(i, len(path_xy)):
            if math.dist(pose.xy, path_xy[j]) >= need:
                j_end = j
                break
        if clear is not None:
            # Pull the target back along the path until the straight line to it is clear, so
            # the chord never cuts an inflated corner.
            start = (pose.x, pose.y)
            for j in range(j_end, i, -1):
                if clear(start, (float(path_xy[j][0]), float(path_xy[j][1]))):
                    return path_xy[j]
            return path_xy[min(i + 1, len(path_xy) - 1)]
        return path_xy[j_end]

    def command(
        self,
        pose: Pose2D,
        path_xy: FloatArray,
        stamp_s: float,
        clear: SegmentCheck | None = None,
    ) -> Twist:
        """The next command toward the path's end; zero once within goal_tolerance_m of it.

        clear(a, b): whether the straight segment a -> b (odom xy) is free for the robot's
        centre; when given, the lookahead point is chosen so that it is.
        """
        p, r = self.params, self.robot
        if path_xy.shape[0] == 0:
            return self._apply(Twist(), stamp_s)
        i = self._nearest(pose, path_xy)
        to_end = math.dist(pose.xy, path_xy[-1])
        if to_end <= p.goal_tolerance_m:
            return self._apply(Twist(), stamp_s)
        target = self._lookahead(pose, path_xy, i, clear)
        dx, dy = target[0] - pose.x, target[1] - pose.y
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        bx, by = c * dx + s * dy, -s * dx + c * dy  # target in the body frame
        heading_err = math.atan2(by, bx)
        remaining = self.remaining_m(pose, path_xy)
        # Fastest speed from which the base can still stop at the end of the path.
        v_stop = math.sqrt(
            2.0 * r.max_linear_accel_m_s2 * max(remaining - 0.5 * p.goal_tolerance_m, 0.0)
        )
        v = min(self.top_speed_m_s * p.speed_fraction, v_stop + 0.05)
        wz = p.heading_gain * heading_err
        dist = math.hypot(bx, by)
        if r.holonomic:
            ratio = abs(heading_err) / p.max_strafe_error_rad
            v *= max(0.15, 1.0 - min(ratio, 1.0) ** 2)
            vx, vy = (v * bx / dist, v * by / dist) if dist > 1e-9 else (0.0, 0.0)
        else:
            if abs(heading_err) > p.rotate_in_place_rad:
                vx = 0.0
            else:
                vx = v * max(math.cos(heading_err), 0.0)
            vy = 0.0
        return self._apply(Twist(vx, vy, wz), stamp_s)

    def _apply(self, want: Twist, stamp_s: float) -> Twist:
        """Clamp to the speed limits, then to the acceleration limits since the last command."""
        r = self.robot
        speed = math.hypot(want.vx, want.vy)
        scale = min(1.0, self.top_speed_m_s / speed) if speed > 1e-12 else 1.0
        vx, vy = want.vx * scale, want.vy * scale
        wz = min(max(want.wz, -r.max_angular_speed_rad_s), r.max_angular_speed_rad_s)
        if self._last_stamp_s is not None:
            dt = min(max(stamp_s - self._last_stamp_s, 0.0), self.params.max_dt_s)
            dv = r.max_linear_accel_m_s2 * dt
            dw = r.max_angular_accel_rad_s2 * dt
            ddx, ddy = vx - self._last.vx, vy - self._last.vy
            norm = math.hypot(ddx, ddy)
            if norm > dv:
                vx, vy = self._last.vx + ddx * dv / norm, self._last.vy + ddy * dv / norm
            wz = _limit(wz, self._last.wz, dw)
        out = Twist(vx, vy, wz)
        self._last, self._last_stamp_s = out, stamp_s
        return out

    def brake(self, stamp_s: float) -> Twist:
        """Ramp toward zero within the acceleration limits."""
        return self._apply(Twist(), stamp_s)

    def drive(self, want: Twist, stamp_s: float) -> Twist:
        """An explicit command (recovery moves), still limited."""
        return self._apply(want, stamp_s)


def heading_to(pose: Pose2D, xy: tuple[float, float]) -> float:
    """Bearing of a point relative to the robot's heading, radians in [-pi, pi)."""
    return wrap_angle(math.atan2(xy[1] - pose.y, xy[0] - pose.x) - pose.yaw)
