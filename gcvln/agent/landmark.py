"""The landmark baseline: drive to the nearest seen instance of the last object the instruction
names, and stop near it.

Same perception as GC-VLN (360-degree scan at the start and after each exploration, every frame
into the BEV map); no graph constraints. When the object is not seen yet it explores frontiers
(largest first) within its budget; when the budget runs out it stops where it is
(`Stop("search_bound")`). Odom frame; no ground truth.
"""

from __future__ import annotations

import enum
import logging
import math
from typing import Any

from gcvln.agent.budget import Budget, Odometer
from gcvln.agent.events import EventLog
from gcvln.agent.explore import frontier_points, reachable_domain
from gcvln.agent.perception import Perception
from gcvln.agent.scan import ScanBehaviour
from gcvln.agent.views import ObjectView
from gcvln.config import AgentConfig
from gcvln.errors import InstructionError
from gcvln.instruction.base import Decomposer
from gcvln.instruction.factory import make_decomposer
from gcvln.perception import make_label_matcher
from gcvln.planning.navigator import LocalNavigator, NavStatus
from gcvln.ports import Detector, LabelMatcher
from gcvln.types import Observation, Pose2D, RobotSpec, Stop, Twist

log = logging.getLogger(__name__)

# Explorations before the baseline gives up even with budget left (each costs a scan).
MAX_EXPLORATIONS = 6


class _Mode(str, enum.Enum):
    SCAN = "scan"
    DRIVE = "drive"
    STOPPED = "stopped"


class LandmarkAgent:
    """Drives to the nearest instance of the instruction's last (non-room) object."""

    kind = "landmark"
    needs_camera = True

    def __init__(
        self,
        instruction: str,
        robot: RobotSpec,
        detector: Detector,
        config: AgentConfig | None = None,
        matcher: LabelMatcher | None = None,
        decomposer: Decomposer | str = "rules",
        budget: Budget | None = None,
    ) -> None:
        self.config = config or AgentConfig()
        self.robot = robot
        self.budget = budget or Budget()
        self.matcher = matcher or make_label_matcher(self.config)
        dec = make_decomposer(decomposer) if isinstance(decomposer, str) else decomposer
        graph = dec.decompose(instruction)
        names = [n.name for s in graph.stages for n in s.nodes if not n.room]
        if not names:
            raise InstructionError("the landmark baseline needs an object in the instruction")
        self.target = names[-1]
        self.perception = Perception(self.config, robot, detector, self.matcher, [self.target])
        self.nav = LocalNavigator(robot, self.config.navigator)
        self.scan = ScanBehaviour(robot, self.config.scan)
        self.mode = _Mode.SCAN
        self._started = False
        self._goal_is_object = False
        self._explorations = 0
        self._scans: list[tuple[float, float]] = []
        self.events = EventLog()
        self.odometer = Odometer()
        self._reason = "stopped"

    def step(self, observation: Observation) -> Twist | Stop:
        self.events.now_s = t = observation.stamp_s
        frame_stamp = None
        if observation.frame is not None:
            self.perception.integrate(observation.frame)
            frame_stamp = observation.frame.stamp_s
        if self.mode is _Mode.STOPPED:
            return Stop(self._reason)
        if observation.pose is None:
            return Twist()
        pose = observation.pose.pose
        if self.budget.spent(t, self.odometer.update(pose)):
            return self._stop("search_bound", "budget spent")
        if not self._started:
            self._started = True
            self._scan(pose, t)
        if self.mode is _Mode.SCAN:
            cmd = self.scan.step(pose, frame_stamp, t)
            if cmd is not None:
                return self.nav.follower.drive(cmd, t)
            return self._choose(pose, t)
        nav = self.nav.step(pose, t, self.perception.map.grid)
        if nav.status in (NavStatus.DRIVING, NavStatus.RECOVERING, NavStatus.WAITING):
            if self._goal_is_object:
                # Close enough to the object: stop near it.
                goal = self.nav.goal_xy or (pose.x, pose.y)
                if math.dist((pose.x, pose.y), goal) <= self._stop_distance():
                    return self._stop("stopped", f"near the {self.target}")
            return nav.twist
        if self._goal_is_object:
            return self._stop("stopped", f"as near the {self.target} as reachable")
        if nav.status is NavStatus.FAILED:
            self.events.emit("drive_failed", "exploration failed", level="warning")
        self._scan(pose, t)
        return self.nav.follower.brake(t)

    def _stop_distance(self) -> float:
        return self.robot.footprint_radius_m + self.config.solver.near_distance_m

    def _scan(self, pose: Pose2D, t: float) -> None:
        self.nav.cancel()
        self._scans.append((pose.x, pose.y))
        self.scan.start(pose, t)
        self.mode = _Mode.SCAN

    def _choose(self, pose: Pose2D, t: float) -> Twist | Stop:
        seen = self.perception.instances(self.target)
        if seen:
            best = min(seen, key=lambda i: math.dist(i.footprint_centre_xy, (pose.x, pose.y)))
            goal = (float(best.footprint_centre_xy[0]), float(best.footprint_centre_xy[1]))
            self._goal_is_object = True
            self.events.emit("target", f"{self.target} at ({goal[0]:.2f}, {goal[1]:.2f})", xy=goal)
            self.nav.set_goal(goal)
            self.mode = _Mode.DRIVE
            return self.nav.follower.brake(t)
        if self._explorations >= MAX_EXPLORATIONS:
            return self._stop(
                "search_bound", f"no {self.target} after {self._explorations} explorations"
            )
        grid = self.perception.map.grid
        domain = reachable_domain(
            grid,
            (pose.x, pose.y),
            self.robot.footprint_radius_m,
            self.config.solver.waypoint_clearance_m,
        )
        frontiers = frontier_points(
            grid, domain, (pose.x, pose.y), self.config.solver.r_max_m, None, self._scans, limit=1
        )
        if not frontiers:
            return self._stop("search_bound", f"no {self.target} and nothing left to explore")
        self._explorations += 1
        self.events.emit("explore", f"frontier at {frontiers[0].xy}", xy=frontiers[0].xy)
        self.nav.set_goal(frontiers[0].xy)
        self.mode = _Mode.DRIVE
        return self.nav.follower.brake(t)

    def _stop(self, reason: str, message: str) -> Stop:
        self.mode = _Mode.STOPPED
        self._reason = reason
        self.events.emit("stop", message, reason=reason)
        return Stop(reason)

    def status(self) -> str:
        return f"{self.mode.value} for {self.target}"

    def drain_events(self) -> list[dict[str, Any]]:
        """Events since the last call: {t_s, kind, message, fields, level}."""
        return self.events.drain()

    def map_view(self) -> Any:
        return self.perception.map_view()

    def objects_view(self) -> list[ObjectView]:
        return self.perception.objects_view()
