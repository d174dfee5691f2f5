"""Fast Marching planner and geodesic helper against an exact maze geodesic."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gcvln.geometry.grid import GridFrame
from gcvln.planning import FmmPlanner, geodesic_distance, shortest_path
from tests.planning.maze import GOAL_XY, START_XY, maze_grid, true_geodesic_m


def _path_length(path: np.ndarray) -> float:
    return float(np.hypot(*np.diff(path, axis=0).T).sum())


def _all_free(frame: GridFrame, free: np.ndarray, path: np.ndarray) -> bool:
    cells = frame.to_cell(path)
    return bool(frame.inside(cells).all() and free[cells[:, 0], cells[:, 1]].all())


def test_true_geodesic_is_longer_than_straight_line() -> None:
    truth = true_geodesic_m(START_XY, GOAL_XY)
    assert 8.0 * 1.5 < truth < 30.0  # the maze forces three detours


@pytest.mark.parametrize("corridor_m", [1.0, None])
def test_fmm_path_within_five_percent_of_true_geodesic(corridor_m: float | None) -> None:
    frame, free = maze_grid()
    truth = true_geodesic_m(START_XY, GOAL_XY)
    plan = FmmPlanner(corridor_m=corridor_m).plan(frame, ~free, None, START_XY, GOAL_XY)
    assert plan is not None and not plan.snapped
    assert abs(plan.length_m - truth) / truth < 0.05, (plan.length_m, truth)
    assert _all_free(frame, free, plan.path_xy)
    assert math.dist(plan.path_xy[-1], GOAL_XY) < 1e-9


def test_geodesic_distance_and_path_match_truth() -> None:
    frame, free = maze_grid()
    truth = true_geodesic_m(START_XY, GOAL_XY)
    d = geodesic_distance(free, frame, START_XY, GOAL_XY)
    assert abs(d - truth) / truth < 0.03, (d, truth)
    path = np.asarray(shortest_path(free, frame, START_XY, GOAL_XY))
    assert abs(_path_length(path) - truth) / truth < 0.05
    assert _all_free(frame, free, path)


def test_geodesic_on_open_grid_is_euclidean() -> None:
    frame = GridFrame((0.0, 0.0), 0.05, (200, 200))
    free = np.ones(frame.shape, dtype=bool)
    d = geodesic_distance(free, frame, (1.0, 1.0), (8.3, 6.1))
    assert abs(d - math.dist((1.0, 1.0), (8.3, 6.1))) < 0.1


def test_geodesic_unreachable_is_inf_and_path_empty() -> None:
    frame = GridFrame((0.0, 0.0), 0.05, (100, 100))
    free = np.ones(frame.shape, dtype=bool)
    free[:, 50:52] = False  # a wall right across
    assert geodesic_distance(free, frame, (1.0, 1.0), (4.0, 1.0)) == math.inf
    assert shortest_path(free, frame, (1.0, 1.0), (4.0, 1.0)) == []
    assert geodesic_distance(free, frame, (1.0, 1.0), (1.0, 4.0)) == pytest.approx(3.0, abs=0.05)


def test_unknown_cells_cost_more() -> None:
    frame = GridFrame((0.0, 0.0), 0.05, (120, 200))
    blocked = np.zeros(frame.shape, dtype=bool)
    blocked[10:100, 98:102] = True  # a wall from y = 0.5 to 5 m, ways round below and above
    unknown = np.zeros(frame.shape, dtype=bool)
    unknown[90:, :] = True  # the short way, round the top, is unexplored
    start, goal = (2.0, 4.0), (8.0, 4.0)
    plan = FmmPlanner(unknown_cell_cost=3.0).plan(frame, blocked, unknown, start, goal)
    assert plan is not None
    assert plan.path_xy[:, 1].min() < 0.6  # it goes round the known (bottom) side
    plan_free = FmmPlanner(unknown_cell_cost=1.0).plan(frame, blocked, None, start, goal)
    assert plan_free is not None and plan_free.path_xy[:, 1].max() > 5.0  # top is shorter


def test_goal_in_obstacle_snaps_to_nearest_reachable_cell() -> None:
    frame = GridFrame((0.0, 0.0), 0.05, (100, 100))
    blocked = np.zeros(frame.shape, dtype=bool)
    blocked[40:60, 40:60] = True  # a 1 m box from (2, 2) to (3, 3)
    plan = FmmPlanner().plan(frame, blocked, None, (0.5, 2.5), (2.3, 2.5))
    assert plan is not None and plan.snapped
    assert plan.goal_xy[0] == pytest.approx(1.975, abs=0.03)
    assert plan.goal_xy[1] == pytest.approx(2.5, abs=0.05)


def test_goal_sealed_off_snaps_inside_start_region() -> None:
    frame = GridFrame((0.0, 0.0), 0.05, (100, 100))
    blocked = np.zeros(frame.shape, dtype=bool)
    blocked[:, 60:62] = True
    plan = FmmPlanner().plan(frame, blocked, None, (1.0, 2.5), (4.5, 2.5))
    assert plan is not None and plan.snapped
    assert plan.goal_xy[0] < 3.0 and plan.goal_xy[0] == pytest.approx(2.975, abs=0.03)


def test_start_inside_obstacle_is_snapped_out() -> None:
    frame = GridFrame((0.0, 0.0), 0.05, (100, 100))
    blocked = np.zeros(frame.shape, dtype=bool)
    blocked[40:60, 40:60] = True
    plan = FmmPlanner(start_snap_m=0.5).plan(frame, blocked, None, (2.1, 2.5), (0.5, 2.5))
    assert plan is not None
    assert tuple(plan.path_xy[0]) == (2.1, 2.5)
    assert plan.length_m == pytest.approx(1.6, abs=0.1)
    assert FmmPlanner(start_snap_m=0.05).plan(frame, blocked, None, (2.5, 2.5), (0.5, 2.5)) is None
