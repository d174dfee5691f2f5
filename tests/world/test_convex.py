"""Convex footprint geometry: overlap depth and direction, intersection, the box index."""

from __future__ import annotations

import math
import random

import pytest

from testbench.world.convex import (
    BoxIndex,
    bounding_box,
    boxes_overlap,
    cell_size_m,
    extent_xy,
    intersection,
    penetration,
)
from testbench.world.layout import _ellipse, _rectangle


def square(x0: float, y0: float, side: float) -> tuple[tuple[float, float], ...]:
    return ((x0, y0), (x0 + side, y0), (x0 + side, y0 + side), (x0, y0 + side))


def area(polygon: tuple[tuple[float, float], ...]) -> float:
    n = len(polygon)
    twice = sum(
        polygon[k][0] * polygon[(k + 1) % n][1] - polygon[(k + 1) % n][0] * polygon[k][1]
        for k in range(n)
    )
    return abs(twice) / 2


def test_separated_and_touching_polygons_do_not_overlap() -> None:
    assert penetration(square(0, 0, 1), square(2, 0, 1)) is None
    assert penetration(square(0, 0, 1), square(1, 0, 1)) is None  # sharing an edge
    assert penetration(square(0, 0, 1), square(1, 1, 1)) is None  # sharing a corner


def test_depth_is_the_shortest_move_out_and_points_away() -> None:
    push = penetration(square(0, 0, 1), square(0.7, 0.1, 1))  # 0.3 into it from the east
    assert push is not None
    assert push.depth_m == pytest.approx(0.3)
    assert push.direction_xy == pytest.approx((1.0, 0.0))
    push = penetration(square(0, 0, 1), square(0.2, -0.9, 1))  # 0.1 from the south
    assert push is not None
    assert push.depth_m == pytest.approx(0.1)
    assert push.direction_xy == pytest.approx((0.0, -1.0))


def test_a_rotated_rectangle_and_an_ellipse() -> None:
    wall = _rectangle((0.0, 0.0), 0.0, 10.0, 0.1)  # along x, faces at y = +-0.05
    diamond = _rectangle((0.0, 0.5), math.radians(45), 1.0, 1.0)  # lowest corner y = -0.207
    push = penetration(wall, diamond)
    assert push is not None
    assert push.depth_m == pytest.approx(0.05 + (math.sqrt(2) / 2 - 0.5))
    assert push.direction_xy == pytest.approx((0.0, 1.0))
    lamp = _ellipse((0.0, 0.26), 0.0, 0.4, 0.4)  # radius 0.2: 1 cm off the face at 0.05
    assert penetration(wall, lamp) is None


def test_intersection_of_two_rectangles() -> None:
    a = _rectangle((8.0, 2.0), 0.0, 1.4, 0.8)
    b = _rectangle((9.0, 2.5), 0.0, 1.4, 0.8)
    inside = intersection(a, b)
    assert extent_xy(inside) == pytest.approx((0.4, 0.3))
    assert area(inside) == pytest.approx(0.12)
    assert intersection(a, square(20, 20, 1)) == ()


def test_box_index_finds_what_a_brute_force_search_finds() -> None:
    rng = random.Random(4)
    boxes = []
    for _ in range(300):
        x, y = rng.uniform(0, 20), rng.uniform(0, 20)
        w, h = rng.choice([0.05, 0.5, 2.0, 40.0]), rng.uniform(0.05, 1.0)
        boxes.append((x, y, x + w, y + h))
    index = BoxIndex(cell_size_m(boxes), max_cells_per_side=8)
    for k, box in enumerate(boxes):
        index.insert(k, box)
    for query in boxes[:60]:
        expected = [k for k, box in enumerate(boxes) if boxes_overlap(box, query)]
        assert index.near(query) == expected


def test_bounding_box() -> None:
    assert bounding_box(square(1, 2, 3)) == (1, 2, 4, 5)
