"""Rooms as map regions: doorways cut them, corridors stay whole, names come from markers."""

from __future__ import annotations

import numpy as np
import pytest

from gcvln.agent.room_locator import RoomLocator
from gcvln.agent.room_segments import Segmentation, region_band, segment_rooms, wall_angle_rad
from gcvln.agent.rooms import is_passage, room_key
from gcvln.config import AgentConfig
from gcvln.geometry.grid import GridFrame
from gcvln.geometry.outline import Outline
from gcvln.instruction.factory import make_decomposer
from gcvln.instruction.graph import Relation
from gcvln.mapping.occupancy import OccupancyGrid
from gcvln.solver.objects import ObjectCandidate

CELL_M = 0.05


def _turned(xy: tuple[float, float], angle_deg: float) -> tuple[float, float]:
    """A layout point in the map frame, the layout turned by angle_deg about the origin."""
    a = np.radians(angle_deg)
    return (xy[0] * np.cos(a) - xy[1] * np.sin(a), xy[0] * np.sin(a) + xy[1] * np.cos(a))


def _walls(angle_deg: float = 0.0) -> tuple[GridFrame, np.ndarray]:
    """Two 4 x 4 m rooms side by side (x 0-4 and 4-8, y 0-4) joined by a 1 m door at
    y 1.5-2.5, and a 1.2 m wide, 8 m long corridor along their top (y 4.1-5.3) entered from
    the left room by a 0.9 m door at x 1-1.9. Walls 0.1 m thick. The layout is turned by
    angle_deg about the origin (a robot that started at that heading maps it so)."""
    if angle_deg == 0.0:
        frame = GridFrame((-0.5, -0.5), CELL_M, (130, 190))
        xs, ys = frame.cell_centres()
    else:
        frame = GridFrame((-8.0, -8.0), CELL_M, (360, 360))
        mx, my = frame.cell_centres()
        a = np.radians(angle_deg)  # the map cell's place in the layout's own frame
        xs, ys = mx * np.cos(a) + my * np.sin(a), -mx * np.sin(a) + my * np.cos(a)
    wall = np.zeros(frame.shape, dtype=bool)

    def box(x0: float, x1: float, y0: float, y1: float) -> None:
        wall[(xs >= x0) & (xs <= x1) & (ys >= y0) & (ys <= y1)] = True

    box(-0.1, 8.1, -0.1, 0.0)  # bottom
    box(-0.1, 0.0, -0.1, 5.4)  # left
    box(8.0, 8.1, -0.1, 5.4)  # right
    box(-0.1, 8.1, 5.3, 5.4)  # corridor top
    box(-0.1, 1.0, 4.0, 4.1)  # rooms' top wall, door at x 1-1.9
    box(1.9, 8.1, 4.0, 4.1)
    box(3.95, 4.05, 0.0, 1.5)  # middle wall, door at y 1.5-2.5
    box(3.95, 4.05, 2.5, 4.0)
    return frame, wall


def _thing(label: str, xy: tuple[float, float], half_m: tuple[float, float]) -> ObjectCandidate:
    """An object on the map: its label, centre and footprint half-sizes (metres)."""
    return ObjectCandidate(xy, label, outline=Outline(xy, half_m))


def _located(objects: list[ObjectCandidate]) -> tuple[RoomLocator, Segmentation]:
    """The rooms of the `_walls` layout with `objects` on it (exact label matching)."""
    frame, wall = _walls()
    locator = RoomLocator(AgentConfig(), lambda a, b: a == b)
    return locator, locator.segmentation(OccupancyGrid.from_masks(frame, wall), objects)


def test_doorways_cut_rooms_and_the_corridor_stays_whole() -> None:
    frame, wall = _walls()
    xs, ys = frame.cell_centres()
    inside = (xs > -0.05) & (xs < 8.05) & (ys > -0.05) & (ys < 5.35)
    seg = segment_rooms(frame, inside & ~wall, wall)
    left, right, corridor = (seg.label_at(p) for p in ((2.0, 2.0), (6.0, 2.0), (6.0, 4.7)))
    assert len({left, right, corridor}) == 3 and 0 not in (left, right, corridor)
    assert seg.label_at((1.0, 4.7)) == corridor  # the corridor is one region end to end
    region = seg.region(corridor)
    assert region is not None and region.width_m < 1.5
    assert seg.region(left) is not None and seg.region(left).width_m > 3.0  # type: ignore[union-attr]


def test_doorways_are_found_along_walls_turned_off_the_map_axes() -> None:
    for angle_deg in (15.0, 30.0, -40.0, 85.0):
        frame, wall = _walls(angle_deg)
        xs, ys = frame.cell_centres()
        a = np.radians(angle_deg)
        us, vs = xs * np.cos(a) + ys * np.sin(a), -xs * np.sin(a) + ys * np.cos(a)
        inside = (us > -0.05) & (us < 8.05) & (vs > -0.05) & (vs < 5.35)
        seg = segment_rooms(frame, inside & ~wall, wall)
        places = [_turned(p, angle_deg) for p in ((2.0, 2.0), (6.0, 2.0), (6.0, 4.7))]
        left, right, corridor = (seg.label_at(p) for p in places)
        assert len({left, right, corridor}) == 3 and 0 not in (left, right, corridor), angle_deg
        assert seg.label_at(_turned((1.0, 4.7), angle_deg)) == corridor, angle_deg


def test_wall_angle_is_the_layouts_turn_modulo_90_degrees() -> None:
    for angle_deg, expected in ((0.0, 0.0), (15.0, 15.0), (-40.0, -40.0), (85.0, -5.0)):
        _, wall = _walls(angle_deg)
        assert abs(np.degrees(wall_angle_rad(wall)) - expected) < 1.5, angle_deg


def test_region_band_inside_and_just_outside() -> None:
    frame, wall = _walls()
    xs, ys = frame.cell_centres()
    inside = (xs > -0.05) & (xs < 8.05) & (ys > -0.05) & (ys < 5.35)
    seg = segment_rooms(frame, inside & ~wall, wall)
    left = seg.label_at((2.0, 2.0))
    enter = region_band(seg, left, 0.6, np.inf)
    assert enter.evaluate([[2.0, 2.0]])[0] == 0.0
    assert enter.evaluate([[6.0, 2.0]])[0] < -1.0
    leave = region_band(seg, left, -2.5, -0.5)
    pts = np.asarray([[2.0, 2.0], [5.0, 2.0], [1.45, 4.8], [7.5, 2.0]])
    ok = leave.evaluate(pts) >= 0.0
    assert ok.tolist() == [False, True, True, False]  # past a doorway, not far beyond


def test_markers_name_regions_and_a_passage_is_the_corridor() -> None:
    objects = [
        _thing("bed", (1.0, 0.8), (0.9, 0.6)),
        _thing("toilet", (6.5, 0.5), (0.3, 0.3)),
        _thing("sink", (7.5, 3.5), (0.3, 0.25)),
    ]
    locator, seg = _located(objects)
    bedroom = locator.regions_named("master bedroom", seg, objects)
    bathroom = locator.regions_named("the restroom", seg, objects)
    hall = locator.regions_named("hallway", seg, objects)
    assert [r.label for r in bedroom] == [seg.label_at((2.0, 2.0))]
    assert [r.label for r in bathroom] == [seg.label_at((6.0, 2.0))]
    assert hall and hall[0].label == seg.label_at((6.0, 4.7))
    assert locator.inside("bedroom", (2.0, 2.0), seg, objects)
    assert not locator.inside("bathroom", (2.0, 2.0), seg, objects)
    start, door_side = (2.0, 2.0), (2.0, 2.0)
    leave = locator.waypoint_term(seg, door_side, start, Relation.THROUGH, "bedroom")
    stay = locator.waypoint_term(seg, door_side, start, Relation.NEAR, "bedroom")
    along = locator.waypoint_term(seg, (6.0, 4.7), (1.5, 4.7), Relation.THROUGH, "corridor")
    assert leave[1] == "leave" and leave[0] is not None and leave[0].hi_m < 0.0
    assert stay[1] == "stay" and stay[0] is not None and stay[0].lo_m > 0.0
    # Along a corridor, not out of it: no bound by default; with rooms.along_stays_out, only
    # a bound to stay out of the rooms off it.
    assert along == (None, "along")
    staying_out = RoomLocator(AgentConfig().with_params(along_stays_out=True), lambda a, b: a == b)
    term, how = staying_out.waypoint_term(seg, (6.0, 4.7), (1.5, 4.7), Relation.THROUGH, "corridor")
    assert how == "along" and term is not None and term.kind == "outside_other_regions"
    assert term.evaluate([(6.0, 4.7), (1.5, 4.7)]) == pytest.approx([0.0, 0.0])
    assert term.evaluate([(2.0, 2.0)])[0] < 0.0  # deep in the bedroom off the corridor
    enter = locator.waypoint_term(seg, (6.0, 2.0), start, Relation.THROUGH, "bathroom")
    assert enter[1] == "enter" and enter[0] is not None and enter[0].lo_m > 0.0


def test_room_names_and_instruction_phrasing() -> None:
    assert room_key("the sitting room") == "living room"
    assert room_key("open-plan living area") == "living room"
    assert room_key("study") == "office"
    assert room_key("dining room") == "dining room"
    assert is_passage("entrance hall") and is_passage("foyer") and not is_passage("kitchen")
    graph = make_decomposer("rules").decompose(
        "Head into the sitting room, then turn a little to the right and stop by the lamp."
    )
    names = [n.name for s in graph.stages for n in s.nodes]
    assert "little" not in names and graph.stages[1].turn_deg is not None
    graph = make_decomposer("rules").decompose("Leave the bedroom into the open-plan area.")
    assert all(n.room for n in graph.stages[0].nodes)


def test_a_defining_marker_outweighs_two_others_and_names_other_rooms_apart() -> None:
    """A bed beside a TV and an armchair is a bedroom, not a living room (two secondary markers
    weigh less than one defining one); the region with the toilet is, for a bedroom search,
    another room type, and the unmarked corridor is not."""
    objects = [
        _thing("bed", (1.0, 0.8), (0.9, 0.6)),
        _thing("tv", (3.5, 3.5), (0.4, 0.1)),
        _thing("armchair", (0.6, 3.4), (0.4, 0.4)),
        _thing("toilet", (6.5, 0.5), (0.3, 0.3)),
    ]
    locator, seg = _located(objects)
    left, right, corridor = (seg.label_at(p) for p in ((2.0, 2.0), (6.0, 2.0), (6.0, 4.7)))
    assert [r.label for r in locator.regions_named("bedroom", seg, objects, True)] == [left]
    assert not locator.regions_named("living room", seg, objects, True)
    assert locator.named_otherwise("bedroom", right, seg, objects)
    assert not locator.named_otherwise("bedroom", left, seg, objects)
    assert not locator.named_otherwise("bedroom", corridor, seg, objects)
    assert not locator.named_otherwise("bathroom", right, seg, objects)
    assert locator.named_otherwise("living room", left, seg, objects)


def test_a_kitchen_with_a_table_is_a_kitchen_before_its_refrigerator_is_seen() -> None:
    """A counter, a sink, a table and chairs: the kitchen's secondary markers outweigh the
    table (the first marker of two room types, so half of one) and the chairs."""
    objects = [
        _thing("counter", (0.5, 3.4), (0.3, 0.5)),
        _thing("sink", (0.5, 2.4), (0.3, 0.3)),
        _thing("table", (2.0, 1.5), (0.6, 0.4)),
        _thing("chair", (2.0, 0.8), (0.2, 0.2)),
    ]
    locator, seg = _located(objects)
    left = seg.label_at((2.0, 2.0))
    assert [r.label for r in locator.regions_named("kitchen", seg, objects, True)] == [left]
    assert not locator.regions_named("dining room", seg, objects, True)
