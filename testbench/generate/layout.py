"""Procedural buildings: typed rooms off corridors, L-shaped halls, open-plan flats and halls.

A building is a set of axis-aligned rooms that touch along shared walls (the scenario format
merges them into one wall) and doors cut into those shared walls. Shapes, after real plans:

- corridor: a hallway 4-20 m long with rooms of their own widths and depths along both sides,
  and sometimes a room at either end;
- l_hall: two hallway legs meeting at a corner (an archway between them), rooms along both;
- open_plan: a large kitchen/dining/living area with rooms off it, often through a short hallway;
- hall: a small entrance hall with rooms around it and rooms behind those (en-suite, dining);
- pair: two rooms side by side.

Rooms are planned in a canonical frame, then the whole plan is turned by a multiple of 90
degrees, perhaps mirrored, and moved to start at (0, 0); doors are placed last, in the final
frame, so an open door leaf (which the format puts on the north or west side of its wall, on
the lower-coordinate side of the opening) always has wall to lie against. Metres, x east,
y north; rooms snap to 0.1 m, doors to 0.05 m.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

from testbench.generate.draw import Draw
from testbench.generate.geometry import (
    SIDES,
    XY,
    Rect,
    attached,
    r2,
    shared_edge,
)

CORRIDOR = "hallway"
MIN_CORRIDOR_M, MAX_CORRIDOR_M = 4.0, 20.0
DOOR_MARGIN_M = 0.2  # from an opening to the end of its shared wall (a jamb beside a corner)
LEAF_MARGIN_M = 0.1  # extra wall past the leaf's free edge

# Side lengths (min, max) of each room use, metres (the room's interior is 0.1 m less).
USE_SIDES_M: dict[str, tuple[float, float]] = {
    "living_room": (3.8, 6.4),
    "kitchen": (2.8, 4.6),
    "dining_room": (3.0, 4.6),
    "bedroom": (3.0, 4.6),
    "bathroom": (2.2, 3.2),
    "study": (2.6, 3.8),
    "office": (3.0, 5.6),
    "meeting_room": (3.6, 6.0),
    "entrance_hall": (2.6, 4.0),
    "lobby": (4.0, 6.6),
    "open_plan": (5.0, 9.6),
}

# Per building kind: the rooms every building of that kind has first, then the optional ones.
PROGRAMS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "house": (
        ("living_room", "kitchen", "bedroom", "bathroom"),
        ("bedroom", "dining_room", "study", "bedroom", "bathroom", "entrance_hall"),
    ),
    "apartment": (
        ("bedroom", "bathroom"),
        ("bedroom", "study", "bathroom", "dining_room", "bedroom"),
    ),
    "office": (
        ("office", "meeting_room", "bathroom", "kitchen"),
        ("office", "office", "lobby", "study", "office"),
    ),
}

# Neighbours that often get a door (or an opening) of their own besides the one to the hub.
AFFINITY: dict[frozenset[str], tuple[float, str]] = {
    frozenset({"kitchen", "dining_room"}): (0.6, "door"),
    frozenset({"living_room", "dining_room"}): (0.5, "opening"),
    frozenset({"living_room", "kitchen"}): (0.35, "opening"),
    frozenset({"bedroom", "bathroom"}): (0.35, "door"),
    frozenset({"office", "meeting_room"}): (0.3, "door"),
    frozenset({"study", "living_room"}): (0.3, "door"),
}


@dataclass(frozen=True)
class Room:
    """A typed room; the two legs of an L-shaped hallway share one `space`."""

    name: str
    use: str
    rect: Rect
    space: str

    @property
    def is_corridor(self) -> bool:
        return self.use == CORRIDOR


@dataclass(frozen=True)
class Door:
    """A doorway centred at `at` in the wall two rooms share; axis 'x': the wall runs east-west.

    kind: door (0.9-1.2 m, perhaps a leaf), opening (a wide gap between two rooms) or
    junction (the archway where an L-shaped hallway turns).
    """

    at: XY
    width_m: float
    leaf: bool
    rooms: tuple[str, str]
    axis: str
    kind: str


@dataclass(frozen=True)
class Building:
    kind: str
    shape: str
    rooms: tuple[Room, ...]
    doors: tuple[Door, ...]

    def room(self, name: str) -> Room:
        for r in self.rooms:
            if r.name == name:
                return r
        raise KeyError(name)

    @property
    def spaces(self) -> tuple[str, ...]:
        out: list[str] = []
        for r in self.rooms:
            if r.space not in out:
                out.append(r.space)
        return tuple(out)

    def room_at(self, p: Sequence[float]) -> Room | None:
        for r in self.rooms:
            if r.rect.contains(p):
                return r
        return None


@dataclass(frozen=True)
class _Link:
    a: str
    b: str
    kind: str
    leaf_wanted: bool


class _Plan:
    """Rooms and links being planned in the canonical frame."""

    def __init__(self, draw: Draw, kind: str) -> None:
        self.draw = draw
        self.kind = kind
        self.rooms: list[Room] = []
        self.links: list[_Link] = []
        self._counts: dict[str, int] = {}

    def name_for(self, use: str) -> str:
        self._counts[use] = self._counts.get(use, 0) + 1
        n = self._counts[use]
        return use if n == 1 else f"{use}_{n}"

    def free(self, rect: Rect) -> bool:
        return not any(rect.overlaps(r.rect) for r in self.rooms)

    def add(self, use: str, rect: Rect, space: str | None = None) -> Room:
        name = self.name_for(use)
        room = Room(name, use, rect.rounded(), space or name)
        self.rooms.append(room)
        return room

    def link(self, a: Room, b: Room, kind: str = "door") -> None:
        leaf = kind == "door" and self.draw.chance(0.55)
        self.links.append(_Link(a.name, b.name, kind, leaf))

    def side_m(self, use: str) -> float:
        lo, hi = USE_SIDES_M[use]
        return self.draw.step(lo, hi, 0.1)

    def attach(
        self,
        hub: Room,
        side: str,
        lo: float,
        hi: float,
        use: str,
        depth_m: float | None = None,
    ) -> Room | None:
        """A room of `use` on `side` of hub over [lo, hi], as deep as fits (None if nothing)."""
        corridor = use == CORRIDOR
        min_side = MIN_CORRIDOR_M if corridor else USE_SIDES_M[use][0]
        depth = depth_m if depth_m is not None else self.side_m(use)
        while depth >= min_side - 1e-9:
            rect = attached(hub.rect, side, lo, hi, depth)
            if self.free(rect) and (corridor or _aspect_ok(rect)):
                return self.add(use, rect)
            depth = round(depth - 0.2, 6)
        return None

    def fill_side(
        self, hub: Room, side: str, lo: float, hi: float, uses: list[str], gaps: bool = True
    ) -> None:
        """Rooms from `uses` (consumed in order) side by side along [lo, hi] of hub's side."""
        t = lo
        while uses and hi - t >= USE_SIDES_M[uses[0]][0] - 1e-9:
            use = uses[0]
            width = min(self.side_m(use), hi - t)
            if hi - (t + width) < USE_SIDES_M["bathroom"][0] and hi - t <= USE_SIDES_M[use][1]:
                width = hi - t  # no sliver of wall too short for another room
            room = self.attach(hub, side, t, t + width, use)
            if room is None:
                t = round(t + 0.5, 6)
                continue
            self.link(hub, room)
            uses.pop(0)
            t = round(t + width, 6)
            if gaps and self.draw.chance(0.12):
                t = round(t + self.draw.step(0.6, 1.6, 0.1), 6)


def _aspect_ok(rect: Rect) -> bool:
    long, short = max(rect.width_m, rect.depth_m), min(rect.width_m, rect.depth_m)
    return long <= 2.2 * short + 1e-9


# ---------------------------------------------------------------------------------------------
# shapes (canonical frame)


def _program(draw: Draw, kind: str, n: int) -> list[str]:
    core, rest = PROGRAMS[kind]
    uses = draw.shuffled(core) + draw.shuffled(rest)
    return uses[:n]


def _corridor_width(draw: Draw, kind: str) -> float:
    return draw.step(1.5, 2.4, 0.1) if kind == "office" else draw.step(1.2, 1.8, 0.1)


def _shape_corridor(plan: _Plan, n_rooms: int) -> None:
    """A straight hallway along x with rooms on both sides and perhaps at its ends."""
    draw = plan.draw
    uses = _program(draw, plan.kind, n_rooms - 1)
    ends: list[str] = []
    for use in list(uses):
        big = use in ("living_room", "lobby", "open_plan", "meeting_room")
        if len(ends) < 2 and big and draw.chance(0.5):
            ends.append(use)
            uses.remove(use)
    width = _corridor_width(draw, plan.kind)
    north, south = uses[0::2], uses[1::2]
    if draw.chance(0.5):
        north, south = south, north
    expected = max(sum(sum(USE_SIDES_M[u]) / 2 for u in side) for side in (north, south))
    lo = min(max(expected, MIN_CORRIDOR_M), MAX_CORRIDOR_M)
    length = draw.step(lo, min(lo + 2.5, MAX_CORRIDOR_M), 0.1)
    hall = plan.add(CORRIDOR, Rect(0.0, 0.0, length, width))
    start = draw.step(0.0, 1.0, 0.1) if draw.chance(0.4) else 0.0
    plan.fill_side(hall, "north", start, length, north)
    plan.fill_side(hall, "south", 0.0, length, south)
    for end_use, side in zip(ends, draw.shuffled(("east", "west")), strict=False):
        _end_room(plan, hall, side, end_use)
    for use in north + south:  # what did not fit along the sides goes to a free end
        for side in ("east", "west"):
            if _end_room(plan, hall, side, use):
                break


def _end_room(plan: _Plan, hall: Room, side: str, use: str) -> bool:
    """A room across the end of a hallway (its `side`), its door in the hallway's end wall."""
    end_lo, end_hi = hall.rect.side_span(side)
    corridor_w = end_hi - end_lo
    if corridor_w < 1.4 - 1e-9:
        return False
    if any(_side_of(hall.rect, r.rect) == side for r in plan.rooms if r is not hall):
        return False
    span = max(plan.side_m(use), corridor_w)
    centre = (end_lo + end_hi) / 2 + plan.draw.uniform(-0.4, 0.4) * (span - corridor_w)
    lo = round(centre - span / 2, 1)
    lo = max(min(lo, end_lo), end_hi - span)
    room = plan.attach(hall, side, lo, lo + span, use)
    if room is None:
        return False
    plan.link(hall, room, "opening" if use == "open_plan" and plan.draw.chance(0.5) else "door")
    return True


def _side_of(hub: Rect, other: Rect) -> str | None:
    edge = shared_edge(hub, other)
    return edge.side_of_a if edge else None


def _shape_l_hall(plan: _Plan, n_rooms: int) -> None:
    """Two hallway legs: A along x, B north from A's east end; rooms along their sides."""
    draw = plan.draw
    uses = _program(draw, plan.kind, n_rooms - 1)
    width = _corridor_width(draw, plan.kind)
    len_a = draw.step(MIN_CORRIDOR_M + width, 13.0, 0.1)
    len_b = draw.step(MIN_CORRIDOR_M, 11.0, 0.1)
    leg_a = plan.add(CORRIDOR, Rect(0.0, 0.0, len_a, width))
    leg_b_rect = Rect(len_a - width, width, len_a, width + len_b)
    name_b = plan.name_for(CORRIDOR)
    leg_b = Room(name_b, CORRIDOR, leg_b_rect.rounded(), leg_a.space)
    plan.rooms.append(leg_b)
    plan.links.append(_Link(leg_a.name, leg_b.name, "junction", False))
    frontages = [
        (leg_a, "south", 0.0, len_a),
        (leg_b, "east", width, width + len_b),
        (leg_a, "north", 0.0, len_a - width),
        (leg_b, "west", width, width + len_b),
    ]
    first, rest = frontages[:2], frontages[2:]
    order = draw.shuffled(first) + draw.shuffled(rest)
    queue = list(uses)
    for hub, side, lo, hi in order:
        take = [queue.pop(0) for _ in range(min(len(queue), draw.integer(1, 3)))]
        plan.fill_side(hub, side, lo, hi, take)
        queue = take + queue
    for use in list(queue):
        for hub, side in ((leg_a, "west"), (leg_b, "north")):
            if _end_room(plan, hub, side, use):
                queue.remove(use)
                break


def _shape_open_plan(plan: _Plan, n_rooms: int) -> None:
    """A large open-plan living area; rooms off it, often along a short hallway."""
    draw = plan.draw
    uses = _program(draw, "apartment", n_rooms - 1)
    width, depth = draw.step(6.0, 9.6, 0.1), draw.step(4.6, 7.0, 0.1)
    hub = plan.add("open_plan", Rect(0.0, 0.0, width, depth))
    sides = draw.shuffled(SIDES)
    if len(uses) >= 3 and draw.chance(0.65):
        side = sides.pop(0)
        span_lo, span_hi = hub.rect.side_span(side)
        corridor_w = _corridor_width(draw, "house")
        at = draw.step(span_lo, span_hi - corridor_w, 0.1)
        length = draw.step(MIN_CORRIDOR_M, 9.0, 0.1)
        hall = plan.attach(hub, side, at, at + corridor_w, CORRIDOR, depth_m=length)
        if hall is not None:
            plan.link(hub, hall, "opening" if draw.chance(0.4) else "door")
            base = hub.rect.side_line(side)
            far = base + (length if side in ("north", "east") else -length)
            lo, hi = min(base, far), max(base, far)
            for hall_side in draw.shuffled(_lateral(side)):
                take = [uses.pop(0) for _ in range(min(len(uses), 2))]
                plan.fill_side(hall, hall_side, lo, hi, take, gaps=False)
                uses = take + uses
            if uses and _end_room(plan, hall, side, uses[0]):
                uses.pop(0)
    for side in sides:
        if not uses:
            break
        lo, hi = hub.rect.side_span(side)
        take = [uses.pop(0) for _ in range(min(len(uses), draw.integer(1, 2)))]
        plan.fill_side(hub, side, lo, hi, take, gaps=False)
        uses = take + uses
    _second_level(plan, uses)


def _lateral(side: str) -> tuple[str, str]:
    return ("west", "east") if side in ("north", "south") else ("south", "north")


def _shape_hall(plan: _Plan, n_rooms: int) -> None:
    """A small entrance hall with one room on each of its sides, more rooms behind those."""
    draw = plan.draw
    uses = _program(draw, plan.kind if plan.kind != "office" else "house", n_rooms - 1)
    uses = [u for u in uses if u != "entrance_hall"] + ["study", "dining_room"]
    uses = uses[: n_rooms - 1]
    hub = plan.add("entrance_hall", Rect(0.0, 0.0, plan.side_m("entrance_hall"),
                                         plan.side_m("entrance_hall")))
    for side in draw.shuffled(SIDES):
        if not uses:
            break
        lo, hi = hub.rect.side_span(side)
        use = uses[0]
        along = plan.side_m(use)
        if along <= hi - lo:
            start = draw.step(lo, hi - along, 0.1)
        else:
            start = draw.step(hi - along, lo, 0.1)
        room = plan.attach(hub, side, start, start + along, use)
        if room is not None:
            plan.link(hub, room)
            uses.pop(0)
    _second_level(plan, uses)


def _shape_pair(plan: _Plan, n_rooms: int) -> None:
    """Two rooms side by side."""
    draw = plan.draw
    pairs = {
        "house": (("living_room", "kitchen"), ("bedroom", "bathroom"), ("kitchen", "dining_room"),
                  ("living_room", "dining_room"), ("bedroom", "study")),
        "office": (("office", "meeting_room"), ("lobby", "office"), ("office", "kitchen")),
        "apartment": (("open_plan", "bedroom"),),
    }[plan.kind]
    a_use, b_use = draw.choice(pairs)
    a = plan.add(a_use, Rect(0.0, 0.0, plan.side_m(a_use), plan.side_m(a_use)))
    side = draw.choice(SIDES)
    lo, hi = a.rect.side_span(side)
    along = plan.side_m(b_use)
    start = draw.step(lo, hi - along, 0.1) if along <= hi - lo else draw.step(hi - along, lo, 0.1)
    b = plan.attach(a, side, start, start + along, b_use)
    if b is not None:
        kind = AFFINITY.get(frozenset({a_use, b_use}), (0.0, "door"))[1]
        plan.link(a, b, kind if draw.chance(0.5) else "door")
    del n_rooms


# Which rooms a room may open off when it is not on a hub (an en-suite off a bedroom ...).
HOSTS: dict[str, tuple[str, ...]] = {
    "bathroom": ("bedroom", "entrance_hall", "open_plan", "living_room"),
    "dining_room": ("kitchen", "living_room", "open_plan", "entrance_hall"),
    "study": ("living_room", "open_plan", "entrance_hall"),
    "bedroom": ("open_plan", "living_room", "entrance_hall"),
    "kitchen": ("dining_room", "living_room", "open_plan", "entrance_hall"),
    "living_room": ("entrance_hall", "dining_room", "kitchen"),
}


def _second_level(plan: _Plan, uses: list[str]) -> None:
    """Rooms behind rooms: each attached to a free side of a room it may open off (HOSTS)."""
    draw = plan.draw
    for use in list(uses):
        hosts = [r for r in plan.rooms if r.use in HOSTS.get(use, ())]
        placed = False
        for host in draw.shuffled(hosts):
            for side in draw.shuffled(SIDES):
                lo, hi = host.rect.side_span(side)
                along = min(plan.side_m(use), hi - lo)
                if along < USE_SIDES_M[use][0]:
                    continue
                start = draw.step(lo, hi - along, 0.1)
                room = plan.attach(host, side, start, start + along, use)
                if room is not None:
                    plan.link(host, room)
                    placed = True
                    break
            if placed:
                break
        if placed:
            uses.remove(use)


SHAPES = {
    "corridor": _shape_corridor,
    "l_hall": _shape_l_hall,
    "open_plan": _shape_open_plan,
    "hall": _shape_hall,
    "pair": _shape_pair,
}


def _choose_shape(draw: Draw, n_rooms: int) -> tuple[str, str]:
    if n_rooms == 2:
        shape = draw.weighted([("pair", 0.45), ("corridor", 0.35), ("open_plan", 0.2)])
    else:
        options = [("corridor", 0.35), ("open_plan", 0.25), ("hall", 0.2)]
        if n_rooms >= 4:
            options.append(("l_hall", 0.2))
        shape = draw.weighted(options)
    if shape == "open_plan":
        return shape, "apartment"
    if shape == "hall":
        return shape, draw.weighted([("house", 0.7), ("apartment", 0.3)])
    return shape, draw.weighted([("house", 0.6), ("office", 0.4)])


# ---------------------------------------------------------------------------------------------
# the final frame and the doors


def _transform(rooms: Sequence[Room], turns: int, mirror: bool) -> list[Room]:
    def point(x: float, y: float) -> XY:
        if mirror:
            x = -x
        for _ in range(turns):
            x, y = -y, x
        return (x, y)

    moved = []
    for r in rooms:
        a = point(r.rect.x0, r.rect.y0)
        b = point(r.rect.x1, r.rect.y1)
        moved.append(replace(r, rect=Rect(min(a[0], b[0]), min(a[1], b[1]),
                                          max(a[0], b[0]), max(a[1], b[1]))))
    x0 = min(r.rect.x0 for r in moved)
    y0 = min(r.rect.y0 for r in moved)
    return [
        replace(r, rect=Rect(r.rect.x0 - x0, r.rect.y0 - y0, r.rect.x1 - x0,
                             r.rect.y1 - y0).rounded())
        for r in moved
    ]


def _door_width(draw: Draw, kind: str, building_kind: str) -> float:
    if building_kind == "office":
        return draw.weighted([(0.9, 1.0), (1.0, 3.0), (1.1, 2.0), (1.2, 2.0)])
    return draw.weighted([(0.9, 4.0), (1.0, 3.0), (1.1, 1.0), (1.2, 1.0)])


def _place_door(draw: Draw, link: _Link, a: Room, b: Room, building_kind: str) -> Door | None:
    edge = shared_edge(a.rect, b.rect)
    if edge is None:
        return None
    if link.kind == "junction":
        width = r2(edge.length_m - 0.2)
        centre_t = (edge.lo + edge.hi) / 2
        return Door(edge.point(r2(centre_t)), width, False, (a.name, b.name), edge.axis,
                    "junction")
    if link.kind == "opening":
        room_for = edge.length_m - 2 * DOOR_MARGIN_M
        if room_for < 1.4:
            link = replace(link, kind="door")
        else:
            width = draw.step(1.4, min(2.8, room_for), 0.1)
            lo = edge.lo + DOOR_MARGIN_M
            hi = edge.hi - DOOR_MARGIN_M - width
            start = draw.step(lo, hi, 0.05) if hi > lo else lo
            return Door(edge.point(r2(start + width / 2)), r2(width), False,
                        (a.name, b.name), edge.axis, "opening")
    width = _door_width(draw, link.kind, building_kind)
    margin = DOOR_MARGIN_M
    while width > 0.9 + 1e-9 and edge.length_m < width + 2 * margin - 1e-9:
        width = round(width - 0.1, 6)
    if edge.length_m < width + 2 * margin - 1e-9:
        margin = 0.1  # a door across the end of a narrow hallway: short jambs
        if edge.length_m < width + 2 * margin - 1e-9:
            return None
    leaf = link.leaf_wanted
    lo = edge.lo + margin + (width + LEAF_MARGIN_M if leaf else 0.0)
    hi = edge.hi - margin - width
    if hi < lo - 1e-9:
        leaf = False
        lo = edge.lo + margin
    start = draw.step(lo, hi, 0.05) if hi > lo + 1e-9 else lo
    return Door(edge.point(r2(start + width / 2)), r2(width), leaf, (a.name, b.name), edge.axis,
                "door")


def _extra_links(plan: _Plan) -> None:
    """Doors between neighbours that often have one (kitchen and dining room, en-suites)."""
    linked = {frozenset((lk.a, lk.b)) for lk in plan.links}
    rooms = [r for r in plan.rooms if not r.is_corridor]
    for i, a in enumerate(rooms):
        for b in rooms[i + 1 :]:
            rule = AFFINITY.get(frozenset({a.use, b.use}))
            if rule is None or frozenset((a.name, b.name)) in linked:
                continue
            edge = shared_edge(a.rect, b.rect)
            if edge is None or edge.length_m < 1.6:
                continue
            if plan.draw.chance(rule[0]):
                plan.link(a, b, rule[1])


def plan_building(draw: Draw, n_rooms: int) -> Building | None:
    """One building of n_rooms rooms (a hallway counting as one), or None when the draw could
    not fit them (the caller draws again)."""
    shape, kind = _choose_shape(draw, n_rooms)
    plan = _Plan(draw, kind)
    SHAPES[shape](plan, n_rooms)
    spaces = {r.space for r in plan.rooms}
    if len(spaces) != n_rooms:
        return None
    _extra_links(plan)
    rooms = _transform(plan.rooms, draw.integer(0, 3), draw.chance(0.5))
    by_name = {r.name: r for r in rooms}
    doors = []
    for link in plan.links:
        door = _place_door(draw, link, by_name[link.a], by_name[link.b], kind)
        if door is None:
            return None
        doors.append(door)
    return Building(kind, shape, tuple(rooms), tuple(doors))
