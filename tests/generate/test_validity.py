"""Generated files are valid testbench/v1 scenarios with worlds a person would recognise."""

from __future__ import annotations

import itertools
import math
import re
from pathlib import Path

import pytest

from testbench.generate import GeneratedScenario, GenerateOptions, generate_scenario
from testbench.scenario import load_scenario
from testbench.world.ground_truth import path_length_m
from testbench.world.layout import polygon_distance


def _box(polygon: tuple[tuple[float, float], ...]) -> tuple[float, float, float, float]:
    xs, ys = [p[0] for p in polygon], [p[1] for p in polygon]
    return min(xs), min(ys), max(xs), max(ys)


def _overlap(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    return a[0] < b[2] - 1e-6 and b[0] < a[2] - 1e-6 and a[1] < b[3] - 1e-6 and b[1] < a[3] - 1e-6


def test_every_file_of_the_sample_validates(
    sample: list[GeneratedScenario], tmp_path: Path
) -> None:
    assert len(sample) >= 20
    for g in sample:
        path = tmp_path / f"{g.name}.yaml"
        path.write_text(g.text, encoding="utf-8")
        scenario = load_scenario(path)
        assert scenario.name == g.name and re.fullmatch(r"gen_s11_\d{4}", g.name)
        assert scenario.expect is not None and scenario.expect.success is True
        assert scenario.instruction == g.instruction.text
        assert 0 < len(scenario.instruction) < 2000
        assert scenario.goal.radius in (1.0, 1.5)
        assert scenario.reference_path is not None
        assert tuple(scenario.reference_path[0]) == tuple(scenario.robot.start.at)
        assert tuple(scenario.reference_path[-1]) == tuple(scenario.goal.at)
        length = path_length_m([tuple(p) for p in scenario.reference_path])
        assert scenario.limits.time_s >= 90 + 8 * length - 1e-6
        truth = scenario.ground_truth()
        assert math.isfinite(truth.geodesic_distance(scenario.robot.start.at, scenario.goal.at))


def test_objects_stand_inside_rooms_apart_and_clear_of_doors(
    sample: list[GeneratedScenario],
) -> None:
    for g in sample:
        layout = g.world.layout
        boxes = [(o.name, _box(o.footprint)) for o in layout.objects]
        for name, (x0, y0, x1, y1) in boxes:
            assert any(
                r.min_xy[0] + 0.05 <= x0 and x1 <= r.max_xy[0] - 0.05
                and r.min_xy[1] + 0.05 <= y0 and y1 <= r.max_xy[1] - 0.05
                for r in layout.rooms
            ), f"{g.name}: {name} is not inside a room's walls"
        for (na, a), (nb, b) in itertools.combinations(boxes, 2):
            assert not _overlap(a, b), f"{g.name}: {na} overlaps {nb}"
        for door in layout.doorways:
            for name, _ in boxes:
                o = layout.object_named(name)
                if o.blocks_motion:
                    d = polygon_distance(door.centre_xy, o.footprint)
                    assert d >= 0.6, f"{g.name}: {name} stands {d:.2f} m from {door.frame.name}"
            if door.leaf is not None:
                leaf = _box(door.leaf.footprint)
                for name, box in boxes:
                    assert not _overlap(leaf, box), f"{g.name}: {name} is in a door leaf's way"


def test_buildings_have_typed_rooms_doors_with_and_without_leaves(
    sample: list[GeneratedScenario],
) -> None:
    shapes, leaves, uses = set(), set(), set()
    for g in sample:
        b = g.building
        assert 2 <= len(b.spaces) <= 8
        shapes.add(b.shape)
        leaves |= {d.leaf for d in b.doors}
        uses |= {r.use for r in b.rooms}
        for r in b.rooms:
            if r.is_corridor and r.space == r.name:
                long = max(r.rect.width_m, r.rect.depth_m)
                assert 4.0 - 1e-6 <= long <= 20.0 + 1e-6, f"{g.name}: a {long} m hallway"
    assert leaves == {True, False}
    assert len(shapes) >= 4, shapes
    assert {"kitchen", "bedroom", "bathroom", "hallway"} <= uses


def test_a_landmark_class_appears_in_more_than_one_room_somewhere(
    sample: list[GeneratedScenario],
) -> None:
    repeated = 0
    for g in sample:
        goal_cls = g.world.items[g.route.goal.item].cls
        rooms = {it.room for it in g.world.items if it.cls == goal_cls}
        repeated += len(rooms) > 1
    assert repeated >= len(sample) // 3, f"only {repeated} goals have a look-alike elsewhere"


@pytest.mark.parametrize("rooms", [(2, 2), (3, 4), (8, 8)])
def test_room_counts_follow_the_option(rooms: tuple[int, int]) -> None:
    for index in range(3):
        g = generate_scenario(5, index, GenerateOptions(rooms_min=rooms[0], rooms_max=rooms[1]))
        assert rooms[0] <= len(g.building.spaces) <= rooms[1]
