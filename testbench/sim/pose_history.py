"""The pose sensor's recent samples, for looking up the pose at a camera frame's stamp.

Samples are (t_s, pose in the odom frame or None while the sensor is silent), in time order.
`at(t)` interpolates linearly between the two samples around t (yaw along the shorter arc);
None when either is silent or t is older than the history; the newest pose when t is newer
(the host has nothing later yet).
"""

from __future__ import annotations

import bisect
from collections import deque

from gcvln.types import Pose2D, wrap_angle


class PoseHistory:
    """A bounded window (`keep_s` seconds) of pose samples."""

    def __init__(self, keep_s: float = 3.0) -> None:
        self.keep_s = float(keep_s)
        self._t: deque[float] = deque()
        self._pose: deque[Pose2D | None] = deque()

    def add(self, t_s: float, pose: Pose2D | None) -> None:
        if self._t and t_s <= self._t[-1]:
            self._pose[-1] = pose
            return
        self._t.append(float(t_s))
        self._pose.append(pose)
        while len(self._t) > 2 and self._t[1] < t_s - self.keep_s:
            self._t.popleft()
            self._pose.popleft()

    def at(self, t_s: float) -> Pose2D | None:
        if not self._t or t_s < self._t[0]:
            return None
        if t_s >= self._t[-1]:
            return self._pose[-1]
        times = list(self._t)
        i = bisect.bisect_right(times, t_s)
        t0, t1 = times[i - 1], times[i]
        a, b = self._pose[i - 1], self._pose[i]
        if a is None or b is None:
            return None
        if t1 <= t0:
            return b
        f = (t_s - t0) / (t1 - t0)
        return Pose2D(
            a.x + f * (b.x - a.x),
            a.y + f * (b.y - a.y),
            wrap_angle(a.yaw + f * wrap_angle(b.yaw - a.yaw)),
        )
