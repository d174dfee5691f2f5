"""What an episode knows before it starts: layout, start, goal, ground-truth geodesics, the
reference path, and the world <-> odom transform (odom = the robot's start pose, REP-105)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from gcvln.types import FloatArray, Pose2D
from testbench.errors import ScenarioError
from testbench.robot_model import RobotModel
from testbench.runner.evaluation.metrics import path_length
from testbench.scenario import Scenario
from testbench.world.ground_truth import GroundTruth, ground_truth
from testbench.world.layout import Layout, build_layout


@dataclass(frozen=True, eq=False)
class EpisodeContext:
    """Ground truth of one episode, in the world frame unless a name says odom."""

    scenario: Scenario
    layout: Layout
    truth: GroundTruth
    start: Pose2D
    goal_xy: FloatArray
    reference_path_xy: FloatArray
    shortest_path_m: float
    seed: int
    _goal_field: FloatArray
    _nearest_finite: tuple[FloatArray, FloatArray]

    def goal_distance(self, points_xy: FloatArray) -> FloatArray:
        """Geodesic distance (m) of world points (N, 2) to the goal on the ground-truth grid.

        A point inside inflated space (the robot brushing a wall) takes the distance of the
        nearest reachable cell plus the straight offset to it.
        """
        pts = np.asarray(points_xy, dtype=float).reshape(-1, 2)
        frame = self.truth.frame
        cells = frame.to_cell(pts)
        rows = np.clip(cells[:, 0], 0, frame.shape[0] - 1)
        cols = np.clip(cells[:, 1], 0, frame.shape[1] - 1)
        near_r = self._nearest_finite[0][rows, cols].astype(int)
        near_c = self._nearest_finite[1][rows, cols].astype(int)
        centres = frame.to_xy(np.stack([near_r, near_c], axis=1))
        offset = np.linalg.norm(centres - pts, axis=1)
        inside = (rows == cells[:, 0]) & (cols == cells[:, 1])
        finite_here = inside & np.isfinite(self._goal_field[rows, cols])
        out = self._goal_field[near_r, near_c] + offset
        out[finite_here] = self._goal_field[rows[finite_here], cols[finite_here]]
        return np.asarray(out, dtype=float)

    def world_to_odom(self, points_xy: FloatArray) -> FloatArray:
        """World points (N, 2) in the odom frame (the start pose's frame)."""
        pts = np.asarray(points_xy, dtype=float).reshape(-1, 2) - self.start.xy
        c, s = math.cos(self.start.yaw), math.sin(self.start.yaw)
        return np.stack([c * pts[:, 0] + s * pts[:, 1], -s * pts[:, 0] + c * pts[:, 1]], axis=1)

    def odom_to_world(self, points_xy: FloatArray) -> FloatArray:
        pts = np.asarray(points_xy, dtype=float).reshape(-1, 2)
        c, s = math.cos(self.start.yaw), math.sin(self.start.yaw)
        x = c * pts[:, 0] - s * pts[:, 1] + self.start.x
        y = s * pts[:, 0] + c * pts[:, 1] + self.start.y
        return np.stack([x, y], axis=1)


def build_context(scenario: Scenario, robot: RobotModel, seed: int) -> EpisodeContext:
    """Ground truth for a scenario in simulation (its world is required here)."""
    if scenario.world is None:
        raise ScenarioError(f"{scenario.name}: a simulated run needs a `world`")
    layout = build_layout(scenario.world)
    truth = ground_truth(layout, robot.geometry.footprint_radius_m)
    start = Pose2D(
        float(scenario.robot.start.at[0]),
        float(scenario.robot.start.at[1]),
        math.radians(float(scenario.robot.start.yaw)),
    )
    goal = np.asarray(scenario.goal.at, dtype=float)
    field = truth.distance_field((float(goal[0]), float(goal[1])))
    finite = np.isfinite(field)
    _, indices = ndimage.distance_transform_edt(~finite, return_indices=True)
    start_xy = (start.x, start.y)
    goal_pt = (float(goal[0]), float(goal[1]))
    shortest = truth.geodesic_distance(start_xy, goal_pt)
    if scenario.reference_path:
        reference = np.asarray(scenario.reference_path, dtype=float)
        if len(reference) == 1 or not np.allclose(reference[0], start.xy):
            reference = np.vstack([start.xy, reference])
    else:
        reference = np.asarray(truth.shortest_path(start_xy, goal_pt), dtype=float)
    if not math.isfinite(shortest):
        shortest = path_length(reference)
    return EpisodeContext(
        scenario=scenario,
        layout=layout,
        truth=truth,
        start=start,
        goal_xy=goal,
        reference_path_xy=reference,
        shortest_path_m=float(shortest),
        seed=seed,
        _goal_field=field,
        _nearest_finite=(indices[0], indices[1]),
    )
