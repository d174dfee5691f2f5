"""A pursuit controller for a holonomic base along a known polyline (odom frame, metres)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from gcvln.types import FloatArray, Pose2D, RobotSpec, Twist, wrap_angle


@dataclass(frozen=True)
class PolylineFollowerConfig:
    """Lookahead along the path (m), arrival tolerance (m), heading gain (1/s)."""

    lookahead_m: float = 0.3
    arrive_tolerance_m: float = 0.15
    heading_gain_per_s: float = 2.5
    speed_fraction: float = 0.9


class PolylineFollower:
    """Drives along a polyline: translation toward a lookahead point, heading along the motion.

    The holonomic base translates in any direction, so the heading is turned toward the motion
    direction only so the forward camera sees where the robot goes.
    """

    def __init__(
        self, path_xy: npt.ArrayLike, robot: RobotSpec, config: PolylineFollowerConfig
    ) -> None:
        self.path = np.asarray(path_xy, dtype=float).reshape(-1, 2)
        if len(self.path) == 0:
            raise ValueError("the path to follow is empty")
        self.robot = robot
        self.config = config
        self._progress_m = 0.0
        seg = np.linalg.norm(np.diff(self.path, axis=0), axis=1)
        self._stations = np.concatenate([[0.0], np.cumsum(seg)])

    @property
    def length_m(self) -> float:
        return float(self._stations[-1])

    def _point_at(self, station_m: float) -> FloatArray:
        s = min(max(station_m, 0.0), self.length_m)
        return np.array(
            [
                np.interp(s, self._stations, self.path[:, 0]),
                np.interp(s, self._stations, self.path[:, 1]),
            ]
        )

    def _project(self, xy: FloatArray) -> float:
        """Station of the closest path point at or after the current progress."""
        best_s, best_d = self._progress_m, math.inf
        for i in range(len(self.path) - 1):
            if self._stations[i + 1] < self._progress_m - 1e-9:
                continue
            a, b = self.path[i], self.path[i + 1]
            ab = b - a
            denom = float(ab @ ab)
            t = 0.0 if denom == 0.0 else float(np.clip((xy - a) @ ab / denom, 0.0, 1.0))
            d = float(np.linalg.norm(a + t * ab - xy))
            s = self._stations[i] + t * math.sqrt(denom)
            if d < best_d - 1e-9 and s >= self._progress_m - 1e-9:
                best_s, best_d = s, d
        return best_s

    def arrived(self, pose: Pose2D) -> bool:
        end = self.path[-1]
        return (
            self._progress_m >= self.length_m - self.config.lookahead_m
            and math.hypot(end[0] - pose.x, end[1] - pose.y) <= self.config.arrive_tolerance_m
        )

    def command(self, pose: Pose2D) -> Twist:
        """The body-frame twist toward the path ahead; zero once arrived."""
        if self.arrived(pose):
            return Twist()
        xy = pose.xy
        self._progress_m = max(self._progress_m, self._project(xy))
        target = self._point_at(self._progress_m + self.config.lookahead_m)
        delta = target - xy
        distance = float(np.linalg.norm(delta))
        remaining = (self.length_m - self._progress_m) + float(
            np.linalg.norm(self._point_at(self._progress_m) - xy)
        )
        v_max = self.robot.max_linear_speed_m_s * self.config.speed_fraction
        v_brake = math.sqrt(2.0 * self.robot.max_linear_accel_m_s2 * 0.8 * max(remaining, 0.0))
        speed = min(v_max, v_brake, 0.3 + 2.0 * remaining)
        if distance < 1e-6:
            return Twist()
        world_v = delta / distance * speed
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        vx = c * world_v[0] + s * world_v[1]
        vy = -s * world_v[0] + c * world_v[1]
        heading_error = wrap_angle(math.atan2(delta[1], delta[0]) - pose.yaw)
        if distance < 0.3:
            heading_error = 0.0
        w_max = self.robot.max_angular_speed_rad_s
        wz = max(-w_max, min(w_max, self.config.heading_gain_per_s * heading_error))
        return Twist(vx, vy, wz)
