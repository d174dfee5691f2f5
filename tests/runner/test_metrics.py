"""Metrics against hand-computed values on synthetic paths."""

from __future__ import annotations

import math

import numpy as np
import pytest

from testbench.runner.evaluation.metrics import (
    dtw_distance,
    episode_metrics,
    ndtw,
    path_length,
    resample_path,
)


def euclid_to(goal: tuple[float, float]):
    g = np.asarray(goal, dtype=float)
    return lambda pts: np.linalg.norm(np.asarray(pts, dtype=float) - g, axis=1)


def test_path_length_of_an_l_shape() -> None:
    assert path_length([[0, 0], [3, 0], [3, 4]]) == pytest.approx(7.0)
    assert path_length([[1, 1]]) == 0.0


def test_resample_every_quarter_metre_keeps_both_ends() -> None:
    pts = resample_path(np.array([[0, 0], [1, 0], [1, 0.6]]))
    assert len(pts) == 8  # 0, .25, ..., 1.5, and the end at 1.6
    assert np.allclose(pts[0], [0, 0]) and np.allclose(pts[-1], [1, 0.6])
    assert np.allclose(pts[4], [1.0, 0.0])
    steps = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    assert np.allclose(steps[:-1], 0.25)


def test_dtw_hand_computed() -> None:
    # Q = (0,0),(1,0),(2,0); R = (0,1),(2,1): best warping 0-0 (1), 1-0 or 1-1 (sqrt 2), 2-1 (1).
    assert dtw_distance([[0, 0], [1, 0], [2, 0]], [[0, 1], [2, 1]]) == pytest.approx(
        2 + math.sqrt(2)
    )
    assert dtw_distance([[0, 0], [1, 1]], [[0, 0], [1, 1]]) == 0.0


def test_ndtw_identical_path_is_one_and_parallel_offset_decays() -> None:
    ref = [[0, 0], [5, 0]]
    assert ndtw(ref, ref, 3.0) == pytest.approx(1.0)
    # A parallel path 0.5 m away: both resample to 21 points, diagonal warping costs 21 * 0.5.
    assert ndtw([[0, 0.5], [5, 0.5]], ref, 3.0) == pytest.approx(math.exp(-(21 * 0.5) / (21 * 3.0)))


def test_episode_metrics_success_and_spl() -> None:
    path = [[0, 0], [4, 0], [4, 3]]  # 7 m driven; shortest 5 m
    m = episode_metrics(
        path, [[0, 0], [4, 3]], euclid_to((4, 3.5)), 5.0, 1.0, agent_stopped=True, collisions=2
    )
    assert m.success and m.osr
    assert m.ne == pytest.approx(0.5)
    assert m.spl == pytest.approx(5.0 / 7.0)
    assert m.path_length == pytest.approx(7.0)
    assert m.sdtw == pytest.approx(m.ndtw)
    assert m.collisions == 2


def test_oracle_success_without_stop_inside() -> None:
    path = [[0, 0], [5, 0], [10, 0]]  # passes the goal at (5, 0.5), ends 5 m away
    m = episode_metrics(path, path, euclid_to((5, 0.5)), 5.0, 1.0, True, 0)
    assert m.osr and not m.success
    assert m.spl == 0.0 and m.sdtw == 0.0
    assert m.ne == pytest.approx(math.hypot(5, 0.5))


def test_limit_stop_inside_radius_is_not_success() -> None:
    m = episode_metrics([[0, 0], [5, 0]], [[0, 0], [5, 0]], euclid_to((5, 0)), 5.0, 1.0, False, 0)
    assert not m.success and m.osr and m.spl == 0.0
