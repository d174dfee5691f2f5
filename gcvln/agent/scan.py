"""The 360-degree look-around at a waypoint: turn in place through `views` headings, one frame each.

Odom frame, radians, seconds. The scan starts at the current heading, takes a frame there, then
turns by 360/views degrees at a time, waits until it is still and a frame taken after settling
has arrived, and goes on until it faces its first heading again (a full turn). Frames are folded
into the map by the caller whatever the scan does; the scan only says when it has seen enough.
"""

from __future__ import annotations

import math

from gcvln.config import ScanConfig
from gcvln.types import Pose2D, RobotSpec, Twist, wrap_angle


class ScanBehaviour:
    """Turns in place through config.views evenly spaced headings; `step` returns None when
    done."""

    def __init__(self, robot: RobotSpec, config: ScanConfig | None = None) -> None:
        self.robot = robot
        self.params = config or ScanConfig()
        self.views = max(1, int(self.params.views))
        self._targets: list[float] = []
        self._index = 0
        self._settled_s: float | None = None
        self._view_start_s = 0.0
        self._last_yaw: float | None = None
        self.turned_rad = 0.0  # accumulated |yaw change| during the current scan
        self.blocked = False  # the current scan ended early: the robot could not turn
        self.active = False

    def start(self, pose: Pose2D, stamp_s: float) -> None:
        step = 2.0 * math.pi / self.views
        # View 0 is the current heading; the last target is the start heading after a full turn.
        self._targets = [pose.yaw + k * step for k in range(self.views + 1)]
        self._index = 0
        self._settled_s = None
        self._view_start_s = stamp_s
        self._last_yaw = pose.yaw
        self._unwrapped = pose.yaw
        self.turned_rad = 0.0
        self.blocked = False
        self.active = True

    @property
    def progress(self) -> str:
        return f"view {min(self._index + 1, self.views)}/{self.views}"

    def step(self, pose: Pose2D, frame_stamp_s: float | None, stamp_s: float) -> Twist | None:
        """The turn command, or None once every view was taken. frame_stamp_s: the stamp of a
        frame that arrived at this step (None when none did)."""
        if not self.active:
            return None
        if self._last_yaw is not None:
            delta = wrap_angle(pose.yaw - self._last_yaw)
            self._unwrapped += delta
            self.turned_rad += abs(delta)
        self._last_yaw = pose.yaw
        p = self.params
        target = self._targets[self._index]
        err = target - self._unwrapped
        if abs(err) > p.heading_tolerance_rad:
            self._settled_s = None
            if stamp_s - self._view_start_s > 3.0 * p.view_timeout_s:
                # Cannot turn here (blocked): every later view is as far out of reach, so the
                # scan ends with what was seen rather than spending a timeout on each.
                self.blocked = True
                self.active = False
                return None
            w_max = p.speed_fraction * self.robot.max_angular_speed_rad_s
            # Slow down near the target within the angular acceleration limit.
            w_stop = math.sqrt(2.0 * self.robot.max_angular_accel_rad_s2 * abs(err))
            wz = math.copysign(min(w_max, w_stop, p.gain * abs(err) + 0.05), err)
            return Twist(0.0, 0.0, wz)
        if self._index == len(self._targets) - 1:
            self.active = False  # back at the first heading: the full turn is done
            return None
        if self._settled_s is None:
            self._settled_s = stamp_s
        seen = frame_stamp_s is not None and frame_stamp_s >= self._settled_s
        if seen or stamp_s - self._view_start_s > p.view_timeout_s:
            return self._next(stamp_s)
        return Twist()

    def _next(self, stamp_s: float) -> Twist | None:
        self._index += 1
        self._settled_s = None
        self._view_start_s = stamp_s
        if self._index >= len(self._targets):
            self.active = False
            return None
        return Twist()
