"""Ground truth: occupancy, inflation, geodesic distance and the default reference path."""

from __future__ import annotations

import itertools
import math
import time
from typing import Any

import numpy as np
import pytest

from testbench.scenario.models import World
from testbench.world.ground_truth import ground_truth, path_length_m, reference_path
from testbench.world.layout import Layout, build_layout

R = 0.37  # the TRIGGER-A's footprint radius


def layout_of(world: dict[str, Any]) -> Layout:
    return build_layout(World.model_validate(world))


def wall_with_gap() -> Layout:
    """A 10 m room split by a wall from the west side to x = 6; a 4 m gap east of it."""
    return layout_of(
        {"rooms": [{"min": [0, 0], "max": [10, 10]}], "walls": [{"from": [0, 5], "to": [6, 5]}]}
    )


def analytic_around_wall_end(a: tuple[float, float], r: float) -> float:
    """Shortest path from a to its mirror image across y = 5 around the inflated wall end.

    The wall (thickness 0.1, extended by 0.05 past x = 6) has corners c1 = (6.05, 4.95) and
    c2 = (6.05, 5.05); inflated by r they are quarter circles, joined by a 0.1 m straight.
    """
    c1 = (6.05, 4.95)
    d = math.dist(a, c1)
    tangent = math.sqrt(d * d - r * r)
    phi = math.atan2(a[1] - c1[1], a[0] - c1[0])
    touch = phi + math.acos(r / d)
    arc = r * (0.0 - touch)
    return 2 * (tangent + arc) + 0.1


def test_geodesic_around_a_wall_is_within_2_percent_of_analytic() -> None:
    gt = ground_truth(wall_with_gap(), R)
    a, b = (3.0, 2.0), (3.0, 8.0)
    expected = analytic_around_wall_end(a, R)
    fmm = gt.geodesic_distance(a, b)
    poly = path_length_m(gt.shortest_path(a, b))
    assert abs(fmm - expected) / expected < 0.02, (fmm, expected)
    assert abs(poly - expected) / expected < 0.02, (poly, expected)
    assert expected > 8.0  # the detour is real: the straight line is 6 m


@pytest.mark.parametrize("angle_deg", [0.0, 22.5, 45.0, 67.5])
def test_open_space_geodesic_is_euclidean_in_every_direction(angle_deg: float) -> None:
    gt = ground_truth(layout_of({"rooms": [{"min": [0, 0], "max": [12, 12]}]}), R)
    a = (1.0, 1.0)
    b = (a[0] + 9 * math.cos(math.radians(angle_deg)), a[1] + 9 * math.sin(math.radians(angle_deg)))
    assert gt.geodesic_distance(a, b) == pytest.approx(9.0, rel=0.01)
    path = gt.shortest_path(a, b)
    assert path == [a, b]


def test_walled_off_room_is_unreachable() -> None:
    layout = layout_of({"rooms": [{"min": [0, 0], "max": [5, 5]}, {"min": [5, 0], "max": [8, 5]}]})
    gt = ground_truth(layout, R)
    assert math.isinf(gt.geodesic_distance((2, 2), (6.5, 2)))
    assert gt.shortest_path((2, 2), (6.5, 2)) == []


def test_narrow_door_blocks_and_wide_door_passes() -> None:
    def through(width: float) -> float:
        world = {
            "rooms": [{"min": [0, 0], "max": [5, 5]}, {"min": [5, 0], "max": [10, 5]}],
            "doors": [{"at": [5, 2.5], "width": width}],
        }
        return ground_truth(layout_of(world), R).geodesic_distance((2, 2.5), (8, 2.5))

    assert math.isinf(through(0.6))  # narrower than the robot (0.74 m)
    assert through(1.0) == pytest.approx(6.0, rel=0.01)


def test_occupancy_has_walls_and_blocking_objects_but_not_rugs() -> None:
    layout = layout_of(
        {
            "rooms": [{"min": [0, 0], "max": [6, 6]}],
            "objects": [
                {"class": "rug", "at": [2, 3], "size": [1.5, 1.5, 0.01]},
                {"class": "sofa", "at": [4.5, 3], "yaw": 90},
            ],
        }
    )
    gt = ground_truth(layout, R)
    cell = gt.frame.to_cell

    def occ(x: float, y: float) -> bool:
        r, c = cell(np.array([x, y]))
        return bool(gt.occupied[r, c])

    assert occ(0.0, 3.0) and occ(4.5, 3.0) and not occ(2.0, 3.0)
    assert gt.is_free((2.0, 3.0)) and not gt.is_free((0.3, 3.0))  # 0.3 m from a wall
    assert gt.is_free((0.45, 3.0))


def test_snapping_moves_points_within_one_cell_only() -> None:
    gt = ground_truth(layout_of({"rooms": [{"min": [0, 0], "max": [6, 6]}]}), R)
    free_x = next(x for x in np.arange(0.3, 0.6, 0.01) if gt.is_free((x, 3.0)))
    assert gt.snap((free_x - 0.04, 3.0)) is not None
    assert gt.snap((free_x - 0.2, 3.0)) is None
    assert math.isfinite(gt.geodesic_distance((free_x - 0.04, 3.0), (3.0, 3.0)))


def test_reference_path_is_collision_free_and_geodesic() -> None:
    layout = wall_with_gap()
    a, b = (3.0, 2.0), (3.0, 8.0)
    path = reference_path(layout, a, b, R)
    assert path[0] == a and path[-1] == b and len(path) >= 3
    gt = ground_truth(layout, R)
    for p, q in itertools.pairwise(path):
        for t in np.linspace(0.0, 1.0, 50):
            x, y = p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])
            assert layout.clearance_m((x, y))[0] > R - gt.frame.cell_m
    assert path_length_m(path) == pytest.approx(gt.geodesic_distance(a, b), rel=0.02)


def test_twenty_by_ten_world_is_fast_and_cached() -> None:
    world = {
        "rooms": [{"min": [0, 0], "max": [10, 10]}, {"min": [10, 0], "max": [20, 10]}],
        "doors": [{"at": [10, 5], "width": 1.0}],
        "objects": [{"class": "table", "at": [15, 5]}, {"class": "sofa", "at": [5, 8]}],
    }
    layout = layout_of(world)
    t0 = time.perf_counter()
    gt = ground_truth(layout, 0.3712345)  # a radius no other test uses: not cached yet
    d = gt.geodesic_distance((2, 2), (18, 8))
    elapsed = time.perf_counter() - t0
    assert gt.frame.shape[0] * gt.frame.cell_m >= 10.0 and gt.frame.shape[1] * gt.frame.cell_m >= 20
    assert math.isfinite(d)
    assert elapsed < 0.5, f"ground truth and one geodesic took {elapsed:.3f} s"
    assert ground_truth(layout_of(world), 0.3712345) is gt
