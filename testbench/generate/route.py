"""The route an instruction describes: start, goal beside an object, the geodesic between them,
the doors it crosses, and the true statements one can make about each leg of it.

The path is the ground truth's geodesic shortest path (the format's default reference path):
the route a careful person takes. It is cut into legs, one per room it passes through, at the
doorways it crosses. Headings: at the start, the start yaw; through a doorway, the door's
normal the way the route goes; along a hallway, its axis the way the route goes. Bearings are
signed angles from a heading, counter-clockwise (to the left) positive. World frame, metres.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy import ndimage

from testbench.generate.draw import Draw
from testbench.generate.furnish import Item
from testbench.generate.geometry import XY, Rect, signed_angle, sub, unit
from testbench.generate.layout import Building, Door, Room
from testbench.world.ground_truth import GroundTruth, path_length_m
from testbench.world.layout import Layout

GOAL_OFFSET_M = 0.6  # from an object's face to the goal point in front of it
SAMPLE_M = 0.05
PASS_REACH_M = 1.5  # an object this close to the path is passed
ORDINAL_BAND_M = 0.8  # a door this close (along the hallway) to where one enters is ambiguous
END_REACH_M = 1.5
NEAR_DOOR_M = 1.4  # an object this close to a doorway's centre marks it
LARGE_OBJECT_M = 1.5  # a goal beside an object this long gets the larger radius

# Objects an instruction may end on, and those with a front a person would stand at.
GOAL_CLASSES = (
    "sofa", "armchair", "table", "desk", "bed", "cabinet", "bookshelf", "refrigerator",
    "counter", "sink", "toilet", "bathtub", "tv", "plant", "lamp", "trash_can", "fireplace",
    "piano", "rug", "staircase",
)
FRONTED = (
    "sofa", "armchair", "cabinet", "bookshelf", "refrigerator", "counter", "sink", "toilet",
    "tv", "fireplace", "piano", "desk",
)
LANDMARK_CLASSES = (*GOAL_CLASSES, "picture", "chair")


@dataclass(frozen=True)
class Crossing:
    """Where the path goes through doorway `door` (an index) from one room into another."""

    door: int
    point: XY
    s_m: float
    heading: XY
    from_room: str
    to_room: str


@dataclass(frozen=True)
class Leg:
    """The part of the path in one room: from its entry (None: the start) to its exit (None:
    the goal), over arc lengths [s0_m, s1_m]."""

    room: Room
    entry: Crossing | None
    exit: Crossing | None
    s0_m: float
    s1_m: float


@dataclass(frozen=True)
class Goal:
    item: int  # index into the items (and the scenario's objects)
    point: XY
    radius_m: float
    relation: str  # near (the face nearest the start) | front | foot | on (a rug)


@dataclass(frozen=True)
class Route:
    start: XY
    start_yaw_deg: float
    goal: Goal
    path: tuple[XY, ...]
    legs: tuple[Leg, ...]

    @property
    def length_m(self) -> float:
        return path_length_m(self.path)


class World:
    """A generated building with its layout, objects and ground truth, and the questions the
    route planner and the phrasing ask of it."""

    def __init__(
        self,
        building: Building,
        layout: Layout,
        items: Sequence[Item],
        truth: GroundTruth,
    ) -> None:
        self.building = building
        self.layout = layout
        self.items = list(items)
        self.truth = truth
        self.names = [o.name for o in layout.objects]  # item i is layout object i
        self._clearance: npt.NDArray[np.float64] | None = None

    def clearance_m(self, p: Sequence[float]) -> float:
        """Distance from p to the nearest obstacle on the ground-truth grid (cell accuracy)."""
        if self._clearance is None:
            self._clearance = (
                ndimage.distance_transform_edt(~self.truth.occupied) * self.truth.frame.cell_m
            )
        cell = self.truth.frame.to_cell(np.asarray(p[:2], dtype=float))
        if not bool(self.truth.frame.inside(cell)):
            return 0.0
        return float(self._clearance[cell[0], cell[1]])

    def hops(self, room: Room) -> dict[str, int]:
        """Rooms on the fewest-doors way from `room` to every room (room itself: 1)."""
        out = {room.name: 1}
        frontier = [room]
        while frontier:
            nxt = []
            for r in frontier:
                for d in self.doors_of(r):
                    o = self.other_room(d, r)
                    if o.name not in out:
                        out[o.name] = out[r.name] + 1
                        nxt.append(o)
            frontier = nxt
        return out

    def door_name(self, index: int) -> str:
        return self.layout.doorways[index].frame.name

    def doors_of(self, room: Room) -> list[int]:
        return [i for i, d in enumerate(self.building.doors) if room.name in d.rooms]

    def items_in(self, room: Room) -> list[int]:
        return [i for i, it in enumerate(self.items) if it.room == room.name]

    def other_room(self, door: int, room: Room) -> Room:
        a, b = self.building.doors[door].rooms
        return self.building.room(b if a == room.name else a)

    def is_junction(self, door: int) -> bool:
        a, b = self.building.doors[door].rooms
        return self.building.room(a).space == self.building.room(b).space


# ---------------------------------------------------------------------------------------------
# goal and start


def goal_options(world: World, item_index: int) -> list[Goal]:
    """Goal points beside an object: in front of each free face (on a rug: its centre)."""
    item = world.items[item_index]
    room = world.building.room(item.room)
    if item.cls == "rug":
        c = item.at
        free = world.truth.is_free(c) and world.clearance_m(c) >= 0.45
        return [Goal(item_index, c, 1.0, "on")] if free else []
    box = item.footprint
    length = max(item.dims[0], item.dims[1])
    radius = 1.5 if length >= LARGE_OBJECT_M else 1.0
    front = item.front_xy
    out: list[Goal] = []
    for normal in ((0.0, 1.0), (0.0, -1.0), (1.0, 0.0), (-1.0, 0.0)):
        face = _face_centre(box, normal)
        p = (round(face[0] + normal[0] * GOAL_OFFSET_M, 2),
             round(face[1] + normal[1] * GOAL_OFFSET_M, 2))
        if not room.rect.contains(p, margin_m=0.45):
            continue
        if not world.truth.is_free(p) or world.clearance_m(p) < 0.45:
            continue
        if not _nearest_of_class(world, item_index, p):
            continue
        relation = "near"
        if item.cls in FRONTED and normal == (round(front[0]), round(front[1])):
            relation = "front"
        if item.cls == "bed" and normal == (
            round(math.cos(math.radians(item.yaw_deg))),
            round(math.sin(math.radians(item.yaw_deg))),
        ):
            relation = "foot"
        out.append(Goal(item_index, p, radius, relation))
    return out


def _face_centre(box: Rect, normal: XY) -> XY:
    cx, cy = box.centre
    if normal[0] > 0:
        return (box.x1, cy)
    if normal[0] < 0:
        return (box.x0, cy)
    if normal[1] > 0:
        return (cx, box.y1)
    return (cx, box.y0)


def _nearest_of_class(world: World, item_index: int, p: XY) -> bool:
    item = world.items[item_index]
    mine = item.footprint.distance_to(p)
    return all(
        other.footprint.distance_to(p) > mine + 0.3
        for k, other in enumerate(world.items)
        if k != item_index and other.cls == item.cls
    )


def goal_candidates(world: World) -> dict[str, list[int]]:
    """Per room: objects one can end an instruction on (the only one of its class there)."""
    out: dict[str, list[int]] = {}
    for room in world.building.rooms:
        idx = world.items_in(room)
        for i in idx:
            cls = world.items[i].cls
            if cls not in GOAL_CLASSES:
                continue
            if sum(1 for k in idx if world.items[k].cls == cls) != 1:
                continue
            out.setdefault(room.name, []).append(i)
    return out


def start_pose(world: World, room: Room, draw: Draw) -> tuple[XY, float] | None:
    """A free spot in room, away from its doors, and a heading (degrees)."""
    r = room.rect
    for _ in range(40):
        p = (round(draw.uniform(r.x0 + 0.5, r.x1 - 0.5), 2),
             round(draw.uniform(r.y0 + 0.5, r.y1 - 0.5), 2))
        if world.clearance_m(p) < 0.55 or not world.truth.is_free(p):
            continue
        doors = [world.building.doors[i].at for i in world.doors_of(room)]
        if any(math.dist(p, d) < 1.2 for d in doors):
            continue
        yaw = draw.choice((0, 90, 180, 270)) + draw.step(-20, 20, 5)
        return p, float(yaw % 360)
    return None


# ---------------------------------------------------------------------------------------------
# the path and its legs


def _samples(path: Sequence[XY]) -> list[tuple[XY, float]]:
    out: list[tuple[XY, float]] = []
    s = 0.0
    for a, b in itertools.pairwise(path):
        n = max(1, math.ceil(math.dist(a, b) / SAMPLE_M))
        for k in range(n):
            t = k / n
            p = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
            out.append((p, s + t * math.dist(a, b)))
        s += math.dist(a, b)
    out.append((path[-1], s))
    return out


def _room_of(building: Building, p: XY) -> Room | None:
    for room in building.rooms:
        if room.rect.contains(p, margin_m=0.06):
            return room
    return None


def cut_legs(world: World, path: Sequence[XY]) -> tuple[Leg, ...] | None:
    """The path's legs, room by room; None when it leaves the rooms or crosses no doorway
    where it changes room (it cannot, unless the ground truth and the plan disagree)."""
    rooms: list[tuple[Room, float, XY]] = []
    for p, s in _samples(path):
        room = _room_of(world.building, p)
        if room is None:
            continue
        if not rooms or rooms[-1][0].name != room.name:
            rooms.append((room, s, p))
    if not rooms:
        return None
    crossings: list[Crossing] = []
    for (a, _, _), (b, _, pb) in itertools.pairwise(rooms):
        door = _door_between(world, a, b, pb)
        if door is None:
            return None
        d = world.building.doors[door]
        point = (d.at[0], d.at[1])
        if d.axis == "x":
            heading = (0.0, 1.0 if b.rect.centre[1] > d.at[1] else -1.0)
            point = (_cross_at(path, d, "x"), d.at[1])
        else:
            heading = (1.0 if b.rect.centre[0] > d.at[0] else -1.0, 0.0)
            point = (d.at[0], _cross_at(path, d, "y"))
        crossings.append(Crossing(door, point, _arc_at(path, point), heading, a.name, b.name))
    total = path_length_m(path)
    legs: list[Leg] = []
    for k, (room, _, _) in enumerate(rooms):
        entry = crossings[k - 1] if k > 0 else None
        exit_ = crossings[k] if k < len(crossings) else None
        legs.append(Leg(room, entry, exit_, entry.s_m if entry else 0.0,
                        exit_.s_m if exit_ else total))
    return tuple(legs)


def _door_between(world: World, a: Room, b: Room, near: XY) -> int | None:
    best: tuple[float, int] | None = None
    for i, d in enumerate(world.building.doors):
        if set(d.rooms) != {a.name, b.name}:
            continue
        dist = math.dist(d.at, near)
        if best is None or dist < best[0]:
            best = (dist, i)
    return None if best is None else best[1]


def _cross_at(path: Sequence[XY], door: Door, axis: str) -> float:
    """Along the door's wall: where the path crosses the wall's line near the door."""
    k = 1 if axis == "x" else 0
    line = door.at[k]
    best = door.at[1 - k]
    best_d = math.inf
    for a, b in itertools.pairwise(path):
        if (a[k] - line) * (b[k] - line) > 0 or a[k] == b[k]:
            continue
        t = (line - a[k]) / (b[k] - a[k])
        other = a[1 - k] + t * (b[1 - k] - a[1 - k])
        d = abs(other - door.at[1 - k])
        if d < best_d:
            best, best_d = other, d
    return best


def _arc_at(path: Sequence[XY], p: XY) -> float:
    """Arc length of the path's point nearest p."""
    best_s, best_d, s = 0.0, math.inf, 0.0
    for a, b in itertools.pairwise(path):
        seg = math.dist(a, b)
        if seg > 0:
            t = max(0.0, min(1.0, ((p[0] - a[0]) * (b[0] - a[0]) + (p[1] - a[1]) * (b[1] - a[1]))
                             / seg**2))
            q = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
            d = math.dist(p, q)
            if d < best_d:
                best_d, best_s = d, s + t * seg
        s += seg
    return best_s


def point_at(path: Sequence[XY], s_m: float) -> tuple[XY, XY]:
    """The path's point at arc length s_m and its direction there (unit)."""
    s = 0.0
    for a, b in itertools.pairwise(path):
        seg = math.dist(a, b)
        if seg > 0 and s + seg >= s_m:
            t = (s_m - s) / seg
            return (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])), unit(sub(b, a))
        s += seg
    a, b = path[-2], path[-1]
    return path[-1], unit(sub(b, a))


# ---------------------------------------------------------------------------------------------
# statements about legs


def heading_in(route: Route, leg: Leg) -> XY:
    if leg.entry is None:
        a = math.radians(route.start_yaw_deg)
        return (math.cos(a), math.sin(a))
    return leg.entry.heading


def entry_point(route: Route, leg: Leg) -> XY:
    return route.start if leg.entry is None else leg.entry.point


def exit_target(world: World, route: Route, leg: Leg) -> XY:
    """What the leg heads for: its exit doorway's centre, or the goal."""
    if leg.exit is None:
        return route.goal.point
    return world.building.doors[leg.exit.door].at


def bearing_deg(heading: XY, origin: XY, target: XY) -> float:
    return math.degrees(signed_angle(heading, sub(target, origin)))


def bearing_classes(bearing: float) -> set[str]:
    """Every word a person might use for a bearing (the borders count for both sides)."""
    b = abs(bearing)
    side = "left" if bearing > 0 else "right"
    out: set[str] = set()
    if b <= 40:
        out.add("ahead")
    if 25 <= b <= 155:
        out.add(side)
    if b >= 140:
        out.add("behind")
    return out


def bearing_word(bearing: float) -> str | None:
    """The one word for a bearing well inside its class; None near a border."""
    b = abs(bearing)
    if b <= 22:
        return "ahead"
    if 45 <= b <= 130:
        return "left" if bearing > 0 else "right"
    if b >= 160:
        return "behind"
    return None


def turn_word(angle_deg: float) -> tuple[str, bool] | None:
    """(direction, slight) for a turn well inside its class, None for straight or a border."""
    b = abs(angle_deg)
    side = "left" if angle_deg > 0 else "right"
    if 25 <= b <= 50:
        return side, True
    if 58 <= b <= 132:
        return side, False
    if b >= 160:
        return "around", False
    return None


@dataclass(frozen=True)
class Hallway:
    """A hallway leg: its axis the way the route goes, and where along it one enters."""

    room: Room
    axis: XY
    entry_along: float
    exit_along: float

    def along(self, p: Sequence[float]) -> float:
        return p[0] * self.axis[0] + p[1] * self.axis[1]

    def side_of(self, p: Sequence[float]) -> str:
        c = self.room.rect.centre
        return "left" if signed_angle(self.axis, sub(p, c)) > 0 else "right"

    @property
    def far_end(self) -> float:
        r = self.room.rect
        return max(self.along((r.x0, r.y0)), self.along((r.x1, r.y1)))


def hallway(world: World, route: Route, leg: Leg) -> Hallway | None:
    """The leg as a hallway walk (None when the room is no hallway or one only crosses it)."""
    room = leg.room
    if not room.is_corridor:
        return None
    r = room.rect
    long_axis = (1.0, 0.0) if r.width_m >= r.depth_m else (0.0, 1.0)
    a = entry_point(route, leg)
    b = exit_target(world, route, leg)
    delta = (b[0] - a[0]) * long_axis[0] + (b[1] - a[1]) * long_axis[1]
    if abs(delta) < 1.0:
        return None
    axis = long_axis if delta > 0 else (-long_axis[0], -long_axis[1])
    h = Hallway(room, axis, 0.0, 0.0)
    return Hallway(room, axis, h.along(a), h.along(b))


def side_doors(world: World, hall: Hallway, side: str) -> list[int]:
    """Doorways in hall's side wall `side`, ahead of the entry, nearest first (not junctions)."""
    r = hall.room.rect
    out: list[tuple[float, int]] = []
    for i in world.doors_of(hall.room):
        d = world.building.doors[i]
        if world.is_junction(i) and not _on_long_side(r, d.at):
            continue
        if not _on_long_side(r, d.at) or hall.side_of(d.at) != side:
            continue
        along = hall.along(d.at)
        if along > hall.entry_along - ORDINAL_BAND_M:
            out.append((along, i))
    out.sort()
    return [i for _, i in out]


def _on_long_side(r: Rect, p: XY) -> bool:
    if r.width_m >= r.depth_m:
        return abs(p[1] - r.y0) < 1e-6 or abs(p[1] - r.y1) < 1e-6
    return abs(p[0] - r.x0) < 1e-6 or abs(p[0] - r.x1) < 1e-6


def counted_doors(world: World, hall: Hallway, side: str) -> list[int]:
    """side_doors without junctions: what "the n-th door on your left" counts."""
    return [i for i in side_doors(world, hall, side) if not world.is_junction(i)]


def ordinal_of(world: World, hall: Hallway, door: int) -> tuple[str, int] | None:
    """(side, n) of a door in a hallway, None when counting to it would be ambiguous."""
    d = world.building.doors[door]
    if not _on_long_side(hall.room.rect, d.at):
        return None
    side = hall.side_of(d.at)
    doors = counted_doors(world, hall, side)
    if door not in doors:
        return None
    if any(abs(hall.along(world.building.doors[i].at) - hall.entry_along) < ORDINAL_BAND_M
           for i in doors):
        return None
    return side, doors.index(door) + 1


def at_far_end(world: World, hall: Hallway, door: int) -> bool:
    d = world.building.doors[door]
    return hall.far_end - hall.along(d.at) <= END_REACH_M and hall.along(d.at) > hall.entry_along


@dataclass(frozen=True)
class Passed:
    item: int
    s_m: float
    side: str | None
    distance_m: float


def passed_objects(world: World, route: Route, leg: Leg) -> list[Passed]:
    """Objects in the leg's room the path goes past (not the goal, not at the leg's ends),
    each the only one of its class near this leg."""
    lo, hi = leg.s0_m + 0.8, leg.s1_m - 1.0
    if hi <= lo:
        return []
    samples = [(p, s) for p, s in _samples(route.path) if leg.s0_m <= s <= leg.s1_m]
    near: dict[int, tuple[float, float]] = {}
    for i in world.items_in(leg.room):
        item = world.items[i]
        if item.cls not in LANDMARK_CLASSES or i == route.goal.item:
            continue
        box = item.footprint
        best = min(((box.distance_to(p), s) for p, s in samples), default=(math.inf, 0.0))
        if best[0] <= 2.0:
            near[i] = best
    out: list[Passed] = []
    for i, (dist, s) in near.items():
        cls = world.items[i].cls
        if sum(1 for k in near if world.items[k].cls == cls) != 1:
            continue
        if dist > PASS_REACH_M or not lo < s < hi:
            continue
        p, direction = point_at(route.path, s)
        lateral = signed_angle(direction, sub(world.items[i].footprint.centre, p))
        side = None
        if 50 <= abs(math.degrees(lateral)) <= 130:
            side = "left" if lateral > 0 else "right"
        out.append(Passed(i, s, side, dist))
    out.sort(key=lambda x: x.s_m)
    return out


def goal_between(world: World, route: Route) -> int | None:
    """An object on the far side of the goal from the goal's object, both close: the goal lies
    between them (the only one of its class in the room; None when there is none)."""
    goal = route.goal
    g = goal.point
    target = world.items[goal.item]
    room_items = world.items_in(world.building.room(target.room))
    pa = _closest(target.footprint, g)
    if math.dist(pa, g) > 1.0:
        return None
    best: tuple[float, int] | None = None
    for i in room_items:
        item = world.items[i]
        if i == goal.item or not item.blocks or item.cls in ("picture", "rug", target.cls):
            continue
        if sum(1 for k in room_items if world.items[k].cls == item.cls) != 1:
            continue
        pb = _closest(item.footprint, g)
        dist = math.dist(pb, g)
        if dist > 1.3 or dist == 0:
            continue
        angle = abs(math.degrees(signed_angle(sub(pa, g), sub(pb, g))))
        if angle >= 150 and (best is None or dist < best[0]):
            best = (dist, i)
    return None if best is None else best[1]


def _closest(box: Rect, p: XY) -> XY:
    return (min(max(p[0], box.x0), box.x1), min(max(p[1], box.y0), box.y1))


def near_door_landmark(world: World, leg: Leg, door: int) -> int | None:
    """An object of the leg's room right beside a doorway (the only one of its class there,
    the doorway the nearest of the room's to it)."""
    d = world.building.doors[door]
    room_items = world.items_in(leg.room)
    best: tuple[float, int] | None = None
    for i in room_items:
        item = world.items[i]
        if item.cls not in LANDMARK_CLASSES or item.cls in ("picture",):
            continue
        if sum(1 for k in room_items if world.items[k].cls == item.cls) != 1:
            continue
        dist = item.footprint.distance_to(d.at)
        if dist > NEAR_DOOR_M:
            continue
        others = [world.building.doors[j].at for j in world.doors_of(leg.room) if j != door]
        if any(item.footprint.distance_to(o) < dist + 1.0 for o in others):
            continue
        if best is None or dist < best[0]:
            best = (dist, i)
    return None if best is None else best[1]


# How many rooms a route passes through (start and goal rooms included), as sought.
LEG_WEIGHTS = ((1, 0.06), (2, 0.22), (3, 0.3), (4, 0.22), (5, 0.13), (6, 0.07))


def plan_route(world: World, draw: Draw, tries: int = 60) -> Route | None:
    """A start and a goal with a path of 1-6 legs between them (None when none is found).

    The number of legs is drawn first (LEG_WEIGHTS) and sought; after half the tries any
    count from 1 to 6 is taken. The goal stands at a face the words will name (in front of
    it, at the foot of a bed, on a rug) or, for "next to", at the face nearest the start by
    the geodesic: where a person coming from the start stops.
    """
    candidates = goal_candidates(world)
    goal_rooms = sorted(candidates)
    if not goal_rooms:
        return None
    spaces = world.building.spaces
    wanted = draw.weighted(LEG_WEIGHTS)
    longest = max(max(world.hops(r).values()) for r in world.building.rooms)
    wanted = min(wanted, longest)
    fallback: Route | None = None
    for attempt in range(tries):
        goal_room = world.building.room(draw.choice(goal_rooms))
        if goal_room.is_corridor and draw.chance(0.7):
            continue
        item = draw.choice(candidates[goal_room.name])
        options = goal_options(world, item)
        if not options:
            continue
        hops = world.hops(goal_room)
        fits = [r for r in world.building.rooms if hops.get(r.name) == wanted]
        if wanted == 1 or len(spaces) == 1:
            start_room = goal_room
        elif fits and attempt < tries // 2:
            # Of a few rooms as many doors away, the farthest: routes of some length.
            picks = [draw.choice(fits) for _ in range(3)]
            start_room = max(picks, key=lambda r: math.dist(r.rect.centre, goal_room.rect.centre))
        else:
            others = [s for s in spaces if s != goal_room.space]
            space = draw.choice(others)
            start_room = draw.choice([r for r in world.building.rooms if r.space == space])
        pose = start_pose(world, start_room, draw)
        if pose is None:
            continue
        start, yaw = pose
        goal = _pick_goal(world, options, start, draw)
        if goal is None:
            continue
        path = world.truth.shortest_path(start, goal.point)
        if len(path) < 2:
            continue
        length = path_length_m(path)
        if length < 3.0 or length > 45.0:
            continue
        rounded = tuple((round(x, 2), round(y, 2)) for x, y in path)
        legs = cut_legs(world, rounded)
        if legs is None or len(legs) > 6 or legs[-1].room.name != goal_room.name:
            continue
        if legs[0].room.name != start_room.name:
            continue
        route = Route(start, yaw, goal, rounded, legs)
        if len(legs) == wanted:
            return route
        if fallback is None or abs(len(fallback.legs) - wanted) > abs(len(legs) - wanted):
            fallback = route
        if attempt >= tries // 2 and fallback is not None:
            return fallback
    return fallback


def _pick_goal(world: World, options: list[Goal], start: XY, draw: Draw) -> Goal | None:
    reach = {g: world.truth.geodesic_distance(start, g.point) for g in options}
    reachable = [g for g in options if math.isfinite(reach[g])]
    if not reachable:
        return None
    named = [g for g in reachable if g.relation in ("front", "foot", "on")]
    if named and draw.chance(0.5):
        return draw.choice(named)
    nearest = min(reachable, key=lambda g: reach[g])
    return Goal(nearest.item, nearest.point, nearest.radius_m,
                nearest.relation if nearest.relation == "on" else "near")
