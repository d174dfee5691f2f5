"""The reference agent: drives the scenario's reference path (the upper bound of any agent)."""

from __future__ import annotations

import numpy.typing as npt

from gcvln.types import Observation, RobotSpec, Stop, Twist
from testbench.agents.polyline_follower import FollowerSettings, PolylineFollower


class ReferenceAgent:
    """Follows a known path given in the odom frame and stops at its end."""

    kind = "reference"
    needs_camera = False

    def __init__(self, path_odom_xy: npt.ArrayLike, robot: RobotSpec) -> None:
        self.follower = PolylineFollower(path_odom_xy, robot, FollowerSettings())

    def step(self, observation: Observation) -> Twist | Stop:
        if observation.pose is None:
            return Twist()  # hold still while the pose source is silent
        pose = observation.pose.pose
        if self.follower.arrived(pose):
            return Stop("stopped")
        return self.follower.command(pose)
