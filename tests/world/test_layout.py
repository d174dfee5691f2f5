"""Layout geometry: merged walls, door openings, leaves, object names and footprints."""

from __future__ import annotations

import itertools
import math
from typing import Any

import pytest

from testbench.scenario.models import World
from testbench.world.layout import Layout, LayoutError, WallSegment, build_layout

HALL: dict[str, Any] = {
    "rooms": [
        {"name": "hall", "min": [0, 0], "max": [12, 4]},
        {"name": "lounge", "min": [12, 0], "max": [18, 8]},
    ],
    "doors": [{"at": [12, 2], "width": 1.0, "leaf": True}],
    "walls": [{"from": [4, 4], "to": [4, 2.5]}],
    "objects": [
        {"class": "sofa", "at": [16, 6.5], "yaw": 180},
        {"class": "chair", "at": [6, 1], "yaw": 90, "id": "chair_left"},
        {"class": "chair", "at": [7, 1]},
        {"class": "table", "at": [15, 2], "size": [1.2, 0.8, 0.75]},
    ],
}


def layout_of(world: dict[str, Any]) -> Layout:
    return build_layout(World.model_validate(world))


def _overlap_collinear(a: WallSegment, b: WallSegment) -> float:
    """Length over which two segments lie on one line and overlap (0 if not collinear)."""
    ux, uy = math.cos(a.yaw_rad), math.sin(a.yaw_rad)
    cross_dir = abs(ux * math.sin(b.yaw_rad) - uy * math.cos(b.yaw_rad))
    offset = abs(-uy * (b.start_xy[0] - a.start_xy[0]) + ux * (b.start_xy[1] - a.start_xy[1]))
    if cross_dir > 1e-6 or offset > 1e-6:
        return 0.0
    ta = sorted(ux * p[0] + uy * p[1] for p in (a.start_xy, a.end_xy))
    tb = sorted(ux * p[0] + uy * p[1] for p in (b.start_xy, b.end_xy))
    return max(0.0, min(ta[1], tb[1]) - max(ta[0], tb[0]))


def floor_walls(layout: Layout) -> list[WallSegment]:
    return [w for w in layout.walls if w.base_z_m == 0.0]


@pytest.mark.parametrize(
    "world",
    [
        HALL,
        {"rooms": [{"min": [0, 0], "max": [4, 4]}, {"min": [4, 2], "max": [8, 6]}]},
        {
            "rooms": [{"min": [0, 0], "max": [5, 3]}],
            "walls": [{"from": [2, 0], "to": [9, 0]}],
        },
    ],
)
def test_no_two_floor_walls_overlap_on_one_line(world: dict[str, Any]) -> None:
    walls = floor_walls(layout_of(world))
    for a, b in itertools.combinations(walls, 2):
        assert _overlap_collinear(a, b) < 1e-9, (a, b)


def test_shared_wall_is_one_wall_cut_by_the_door() -> None:
    layout = layout_of(HALL)
    on_x12 = sorted(
        (w for w in floor_walls(layout) if w.start_xy[0] == w.end_xy[0] == 12.0),
        key=lambda w: min(w.start_xy[1], w.end_xy[1]),
    )
    spans = [tuple(sorted((w.start_xy[1], w.end_xy[1]))) for w in on_x12]
    # Hall east edge (0..4) and lounge west edge (0..8) merge into 0..8 (+ half thickness).
    assert spans == [pytest.approx((-0.05, 1.5)), pytest.approx((2.5, 8.05))]
    headers = [w for w in layout.walls if w.base_z_m > 0]
    assert len(headers) == 1 and headers[0].base_z_m == pytest.approx(2.1)
    assert headers[0].length_m == pytest.approx(1.0)


def test_partly_shared_edges_merge_into_their_union() -> None:
    layout = layout_of({"rooms": [{"min": [0, 0], "max": [4, 4]}, {"min": [4, 2], "max": [8, 6]}]})
    on_x4 = [w for w in floor_walls(layout) if w.start_xy[0] == w.end_xy[0] == 4.0]
    assert len(on_x4) == 1
    assert sorted((on_x4[0].start_xy[1], on_x4[0].end_xy[1])) == pytest.approx([-0.05, 6.05])


@pytest.mark.parametrize("width", [0.8, 1.0, 1.6])
def test_door_opening_has_its_width(width: float) -> None:
    world = {"rooms": HALL["rooms"], "doors": [{"at": [12, 2], "width": width}]}
    layout = layout_of(world)
    door = layout.doorways[0]
    (x0, y0), (x1, y1) = door.jambs_xy
    assert math.hypot(x1 - x0, y1 - y0) == pytest.approx(width)
    ends = sorted(
        p[1] for w in floor_walls(layout) if w.start_xy[0] == 12.0 for p in (w.start_xy, w.end_xy)
    )
    gaps = [b - a for a, b in itertools.pairwise(ends) if b - a > 1e-9]
    assert pytest.approx(width) in gaps
    assert door.frame.class_name == "door" and door.frame.name == "door_1"
    assert door.leaf is None


def test_leaf_lies_beside_the_opening_against_the_wall() -> None:
    door = layout_of(HALL).doorways[0]
    assert door.leaf is not None
    ys = [p[1] for p in door.leaf.footprint]
    xs = [p[0] for p in door.leaf.footprint]
    assert max(ys) <= 1.5 + 1e-9 or min(ys) >= 2.5 - 1e-9  # not in the opening
    assert max(ys) - min(ys) == pytest.approx(1.0)
    assert 0.05 <= min(abs(x - 12.0) for x in xs) <= 0.1  # just off the wall face


def test_door_not_on_a_wall_is_an_error_with_its_path() -> None:
    world = {"rooms": HALL["rooms"], "doors": [{"at": [10, 2], "width": 1.0}]}
    with pytest.raises(LayoutError, match="not on any wall") as err:
        layout_of(world)
    assert err.value.where == ("world", "doors", 0)


def test_door_wider_than_its_wall_is_an_error() -> None:
    world = {"rooms": [{"min": [0, 0], "max": [3, 3]}], "doors": [{"at": [3, 1.5], "width": 3.5}]}
    with pytest.raises(LayoutError, match="does not fit"):
        layout_of(world)


def test_objects_are_named_by_id_or_class_and_order() -> None:
    layout = layout_of(HALL)
    assert [o.name for o in layout.objects] == ["sofa_1", "chair_left", "chair_2", "table_1"]
    assert layout.all_objects[0].name == "door_1"
    table = layout.object_named("table_1")
    xs = [p[0] for p in table.footprint]
    ys = [p[1] for p in table.footprint]
    assert (max(xs) - min(xs), max(ys) - min(ys)) == pytest.approx((1.2, 0.8))
    sofa = layout.object_named("sofa_1")
    assert sofa.yaw_rad == pytest.approx(math.pi) and sofa.size_m == (2.0, 0.9, 0.85)


def test_duplicate_object_names_are_an_error() -> None:
    world = {
        "objects": [
            {"class": "chair", "at": [1, 1]},
            {"class": "sofa", "at": [3, 3], "id": "chair_1"},
        ]
    }
    with pytest.raises(LayoutError, match="two objects are named 'chair_1'") as err:
        layout_of(world)
    assert err.value.where == ("world", "objects", 1, "id")


def test_bounds_cover_walls_and_clearance_measures_distance() -> None:
    layout = layout_of(HALL)
    assert layout.bounds_min_xy == pytest.approx((-0.05, -0.05))
    assert layout.bounds_max_xy == pytest.approx((18.05, 8.05))
    clearance, what = layout.clearance_m((1.0, 2.0))
    assert clearance == pytest.approx(0.95) and what.startswith("wall")
    assert layout.in_world((16, 6)) and not layout.in_world((13, -1))
