"""The reference agent: drives the scenario's reference path (the upper bound of any agent)."""

from __future__ import annotations

from typing import Any

import numpy.typing as npt

from gcvln.agent.events import EventLog
from gcvln.types import Observation, RobotSpec, Stop, Twist
from testbench.agents.polyline_follower import PolylineFollower, PolylineFollowerConfig


class ReferenceAgent:
    """Follows a known path given in the odom frame and stops at its end."""

    kind = "reference"
    needs_camera = False

    def __init__(self, path_odom_xy: npt.ArrayLike, robot: RobotSpec) -> None:
        self.follower = PolylineFollower(path_odom_xy, robot, PolylineFollowerConfig())
        self.events = EventLog()
        self._stopped = False

    def step(self, observation: Observation) -> Twist | Stop:
        self.events.now_s = observation.stamp_s
        if observation.pose is None:
            return Twist()  # hold still while the pose source is silent
        pose = observation.pose.pose
        if self.follower.arrived(pose):
            if not self._stopped:
                self._stopped = True
                self.events.emit("stop", "at the end of the reference path", reason="stopped")
            return Stop("stopped")
        return self.follower.command(pose)

    def drain_events(self) -> list[dict[str, Any]]:
        """Events since the last call: {t_s, kind, message, fields, level}."""
        return self.events.drain()
