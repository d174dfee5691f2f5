"""What an on-robot run is judged by, in the start frame (odom origin = the scenario's start)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from gcvln.types import FloatArray, Pose2D
from testbench.runner.evaluation.metrics import path_length
from testbench.scenario import Scenario


@dataclass(frozen=True)
class Task:
    """The start pose, goal, limits and reference path in the start frame (metres, radians,
    seconds): the scenario's coordinates."""

    start: Pose2D
    goal_xy: tuple[float, float]
    goal_radius_m: float
    time_limit_s: float
    distance_limit_m: float
    reference_path_xy: tuple[tuple[float, float], ...] = ()

    @classmethod
    def from_scenario(cls, scenario: Scenario) -> Task:
        start = scenario.robot.start
        return cls(
            start=Pose2D(float(start.at[0]), float(start.at[1]), math.radians(float(start.yaw))),
            goal_xy=(float(scenario.goal.at[0]), float(scenario.goal.at[1])),
            goal_radius_m=float(scenario.goal.radius),
            time_limit_s=float(scenario.limits.time_s),
            distance_limit_m=float(scenario.limits.distance_m),
            reference_path_xy=tuple(
                (float(p[0]), float(p[1])) for p in (scenario.reference_path or [])
            ),
        )

    def to_start_frame(self, odom: Pose2D) -> Pose2D:
        return self.start.compose(odom)

    def goal_distance_m(self, xy: Sequence[float]) -> float:
        return math.hypot(xy[0] - self.goal_xy[0], xy[1] - self.goal_xy[1])


def reference_start_frame(task: Task) -> FloatArray:
    """The scenario's reference path starting at the start, or the straight start-goal line."""
    start_xy = np.array([task.start.x, task.start.y])
    if task.reference_path_xy:
        path = np.asarray(task.reference_path_xy, dtype=float)
        if not np.allclose(path[0], start_xy):
            path = np.vstack([start_xy, path])
        return path
    return np.vstack([start_xy, np.asarray(task.goal_xy, dtype=float)])


def reference_path_odom(task: Task) -> FloatArray:
    """The reference path (start frame), starting at the start, in the odom frame."""
    path = np.asarray(task.reference_path_xy, dtype=float).reshape(-1, 2)
    start_xy = np.array([task.start.x, task.start.y])
    if len(path) == 0 or not np.allclose(path[0], start_xy):
        path = np.vstack([start_xy, path])
    inverse = task.start.inverse()
    return np.asarray([_xy(inverse.compose(Pose2D(x, y))) for x, y in path], dtype=float)


def _xy(p: Pose2D) -> tuple[float, float]:
    return (p.x, p.y)


@dataclass(frozen=True, eq=False)
class OdomContext:
    """The part of an EpisodeContext that exists without a world (start frame, no layout):
    what the simulated runner's metrics need, with Euclidean goal distances."""

    scenario: Scenario
    start: Pose2D
    goal_xy: FloatArray
    reference_path_xy: FloatArray
    shortest_path_m: float
    seed: int
    layout: None = None
    truth: None = None

    @classmethod
    def from_task(cls, scenario: Scenario, task: Task, seed: int | None = None) -> OdomContext:
        reference = reference_start_frame(task)
        return cls(
            scenario,
            task.start,
            np.asarray(task.goal_xy, dtype=float),
            reference,
            path_length(reference),
            scenario.seed if seed is None else seed,
        )

    def goal_distance(self, points_xy: FloatArray) -> FloatArray:
        """Euclidean distance (m) of start-frame points (N, 2) to the goal."""
        pts = np.asarray(points_xy, dtype=float).reshape(-1, 2)
        return np.asarray(np.linalg.norm(pts - self.goal_xy, axis=1), dtype=float)

    def world_to_odom(self, points_xy: FloatArray) -> FloatArray:
        inverse = self.start.inverse()
        pts = np.asarray(points_xy, dtype=float).reshape(-1, 2)
        return np.asarray([_xy(inverse.compose(Pose2D(x, y))) for x, y in pts], dtype=float)

    def odom_to_world(self, points_xy: FloatArray) -> FloatArray:
        pts = np.asarray(points_xy, dtype=float).reshape(-1, 2)
        return np.asarray([_xy(self.start.compose(Pose2D(x, y))) for x, y in pts], dtype=float)


__all__ = ["OdomContext", "Task", "reference_path_odom", "reference_start_frame"]
