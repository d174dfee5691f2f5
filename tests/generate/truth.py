"""Checks of an instruction's claims against the scenario file's own geometry.

Everything here is computed from the loaded scenario (rooms, doorways, objects, start, goal,
reference path) with the definitions of testbench.generate.claims, not with the generator's
code: a claim the generator got wrong fails here. Angles in degrees, counter-clockwise
(left) positive; metres.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass

from testbench.generate import claims as c
from testbench.generate.vocabulary import ROOM_WORDS
from testbench.scenario.models import Scenario
from testbench.world.assets import default_catalogue
from testbench.world.layout import Doorway, Layout, PlacedObject, RoomRect, polygon_distance

XY = tuple[float, float]


def _angle(a: Sequence[float], b: Sequence[float]) -> float:
    return math.degrees(math.atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1]))


def _use(room_name: str) -> str:
    return re.sub(r"_\d+$", "", room_name)


@dataclass
class Crossing:
    point: XY
    s_m: float
    heading: XY  # the door's normal, the way the path goes through it


class Truth:
    """The scenario's geometry, asked the questions the claims raise."""

    def __init__(self, scenario: Scenario) -> None:
        self.scenario = scenario
        self.layout: Layout = scenario.layout()
        self.path: list[XY] = scenario.reference_waypoints()
        self.start: XY = (float(scenario.robot.start.at[0]), float(scenario.robot.start.at[1]))
        yaw = math.radians(float(scenario.robot.start.yaw))
        self.start_heading: XY = (math.cos(yaw), math.sin(yaw))
        self.goal: XY = (float(scenario.goal.at[0]), float(scenario.goal.at[1]))
        self.samples = self._samples()
        self.length_m = self.samples[-1][1]

    # -- basics --------------------------------------------------------------------------

    def _samples(self) -> list[tuple[XY, float]]:
        out: list[tuple[XY, float]] = []
        s = 0.0
        for a, b in zip(self.path, self.path[1:], strict=False):
            seg = math.dist(a, b)
            n = max(1, math.ceil(seg / 0.02))
            for k in range(n):
                t = k / n
                out.append(((a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])), s + t * seg))
            s += seg
        out.append((self.path[-1], s))
        return out

    def door(self, name: str) -> Doorway:
        for d in self.layout.doorways:
            if d.frame.name == name:
                return d
        raise AssertionError(f"no doorway {name}")

    def obj(self, name: str) -> PlacedObject:
        return self.layout.object_named(name)

    def room(self, name: str) -> RoomRect:
        for r in self.layout.rooms:
            if r.name == name:
                return r
        raise AssertionError(f"no room {name}")

    def rooms_at(self, p: Sequence[float]) -> list[RoomRect]:
        return [r for r in self.layout.rooms if r.contains(p)]

    def door_rooms(self, d: Doorway) -> tuple[RoomRect, RoomRect]:
        """The rooms on the two sides of a doorway."""
        n = (-d.axis_xy[1], d.axis_xy[0])
        a = self.rooms_at((d.centre_xy[0] + 0.3 * n[0], d.centre_xy[1] + 0.3 * n[1]))
        b = self.rooms_at((d.centre_xy[0] - 0.3 * n[0], d.centre_xy[1] - 0.3 * n[1]))
        assert len(a) == 1 and len(b) == 1, f"{d.frame.name} is not between two rooms"
        return a[0], b[0]

    def doors_of(self, room: RoomRect) -> list[Doorway]:
        return [d for d in self.layout.doorways if room.name in {r.name for r in
                                                                   self.door_rooms(d)}]

    def is_junction(self, d: Doorway) -> bool:
        a, b = self.door_rooms(d)
        return _use(a.name) == "hallway" and _use(b.name) == "hallway"

    def crossing(self, name: str) -> Crossing:
        """Where the reference path goes through a doorway's opening."""
        d = self.door(name)
        n = (-d.axis_xy[1], d.axis_xy[0])
        c0 = d.centre_xy
        for k in range(len(self.samples) - 1):
            (p, s), (q, _) = self.samples[k], self.samples[k + 1]
            sp = (p[0] - c0[0]) * n[0] + (p[1] - c0[1]) * n[1]
            sq = (q[0] - c0[0]) * n[0] + (q[1] - c0[1]) * n[1]
            if sp == sq or sp * sq > 0:
                continue
            t = sp / (sp - sq)
            x = (p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]))
            along = (x[0] - c0[0]) * d.axis_xy[0] + (x[1] - c0[1]) * d.axis_xy[1]
            if abs(along) <= d.width_m / 2 + 0.02:
                sign = 1.0 if sq > sp else -1.0
                return Crossing(x, s + t * math.dist(p, q), (sign * n[0], sign * n[1]))
        raise AssertionError(f"the reference path does not go through {name}")

    def point_of(self, ref: str) -> XY:
        if ref == "start":
            return self.start
        if ref == "goal":
            return self.goal
        return self.crossing(ref).point

    def arc_of(self, ref: str) -> float:
        if ref == "start":
            return 0.0
        if ref == "goal":
            return self.length_m
        return self.crossing(ref).s_m

    def inside(self, room: RoomRect, margin: float = 0.06) -> list[tuple[XY, float]]:
        return [
            (p, s) for p, s in self.samples
            if room.min_xy[0] + margin <= p[0] <= room.max_xy[0] - margin
            and room.min_xy[1] + margin <= p[1] <= room.max_xy[1] - margin
        ]

    def hallway_axis(self, room_name: str) -> XY:
        """The hallway's long axis, pointing the way the path goes along it."""
        r = self.room(room_name)
        long = (1.0, 0.0) if r.max_xy[0] - r.min_xy[0] >= r.max_xy[1] - r.min_xy[1] else (0.0, 1.0)
        pts = self.inside(r)
        assert pts, f"the path never enters {room_name}"
        a, b = pts[0][0], pts[-1][0]
        delta = (b[0] - a[0]) * long[0] + (b[1] - a[1]) * long[1]
        return long if delta > 0 else (-long[0], -long[1])

    def heading_of(self, ref: str) -> XY:
        if ref == "start":
            return self.start_heading
        if ref.startswith("along:"):
            return self.hallway_axis(ref[len("along:"):])
        return self.crossing(ref).heading

    def entry_along(self, room_name: str, axis: XY) -> float:
        p = self.inside(self.room(room_name))[0][0]
        return p[0] * axis[0] + p[1] * axis[1]

    def side_of_hallway(self, room_name: str, axis: XY, p: Sequence[float]) -> str:
        r = self.room(room_name)
        centre = ((r.min_xy[0] + r.max_xy[0]) / 2, (r.min_xy[1] + r.max_xy[1]) / 2)
        return "left" if _angle(axis, (p[0] - centre[0], p[1] - centre[1])) > 0 else "right"

    def on_long_side(self, room_name: str, d: Doorway) -> bool:
        r = self.room(room_name)
        horizontal = r.max_xy[0] - r.min_xy[0] >= r.max_xy[1] - r.min_xy[1]
        x, y = d.centre_xy
        if horizontal:
            return abs(y - r.min_xy[1]) < 1e-6 or abs(y - r.max_xy[1]) < 1e-6
        return abs(x - r.min_xy[0]) < 1e-6 or abs(x - r.max_xy[0]) < 1e-6

    def room_entered_from(self, room_name: str) -> str | None:
        """The room the path was in just before it first entered room_name."""
        prev = None
        for p, _ in self.samples:
            here = [r.name for r in self.rooms_at(p)]
            if len(here) != 1:
                continue
            if here[0] == room_name:
                return prev
            prev = here[0]
        return None


# ---------------------------------------------------------------------------------------------


def _bearing(t: Truth, frame: str, target: XY) -> float:
    p, h = t.point_of(frame), t.heading_of(frame)
    return _angle(h, (target[0] - p[0], target[1] - p[1]))


def _in_class(bearing: float, side: str) -> bool:
    b = abs(bearing)
    if side == "ahead":
        return b <= 40
    if side == "behind":
        return b >= 140
    return 25 <= b <= 155 and (bearing > 0) == (side == "left")


def check_claim(t: Truth, claim: c.Claim) -> None:
    """AssertionError (with the reason) when the claim is false of the scenario."""
    check = _CHECKS[type(claim)]
    check(t, claim)


def _turn(t: Truth, cl: c.Claim) -> None:
    assert isinstance(cl, c.Turn)
    h = t.heading_of(cl.at)
    if cl.toward.startswith("along:"):
        d = t.hallway_axis(cl.toward[len("along:"):])
    elif cl.toward == "goal":
        p = t.point_of(cl.at) if not cl.at.startswith("along:") else None
        assert p is not None
        d = (t.goal[0] - p[0], t.goal[1] - p[1])
    elif cl.at.startswith("along:"):
        d = t.crossing(cl.toward).heading
    else:
        p = t.point_of(cl.at)
        centre = t.door(cl.toward).centre_xy
        d = (centre[0] - p[0], centre[1] - p[1])
    a = _angle(h, d)
    if cl.direction == "straight":
        assert abs(a) <= 25, f"{cl.text!r}: a turn of {a:.0f} degrees is not straight on"
    elif cl.direction == "around":
        assert abs(a) >= 140, f"{cl.text!r}: {a:.0f} degrees is no turn around"
    else:
        assert (a > 0) == (cl.direction == "left"), f"{cl.text!r}: the turn is {a:.0f} degrees"
        lo, hi = (15, 65) if cl.slight else (35, 150)
        assert lo <= abs(a) <= hi, f"{cl.text!r}: {a:.0f} degrees"


def _side(t: Truth, cl: c.Claim) -> None:
    assert isinstance(cl, c.Side)
    d = t.door(cl.door)
    if cl.frame.startswith("along:"):
        room = cl.frame[len("along:"):]
        axis = t.hallway_axis(room)
        assert t.on_long_side(room, d), f"{cl.text!r}: {cl.door} is not in a side wall"
        assert t.side_of_hallway(room, axis, d.centre_xy) == cl.side, cl.text
        if cl.identifies:
            entry = t.entry_along(room, axis)
            mine = d.centre_xy[0] * axis[0] + d.centre_xy[1] * axis[1]
            for o in t.doors_of(t.room(room)):
                if o.frame.name == cl.door or t.is_junction(o) or not t.on_long_side(room, o):
                    continue
                along = o.centre_xy[0] * axis[0] + o.centre_xy[1] * axis[1]
                if t.side_of_hallway(room, axis, o.centre_xy) == cl.side and along > entry - 0.8:
                    raise AssertionError(f"{cl.text!r}: {o.frame.name} is also on the {cl.side}"
                                         f" (at {along - entry:.1f} m; {cl.door} at "
                                         f"{mine - entry:.1f} m)")
        return
    bearing = _bearing(t, cl.frame, d.centre_xy)
    assert _in_class(bearing, cl.side), f"{cl.text!r}: {cl.door} lies at {bearing:.0f} degrees"
    if cl.identifies:
        p, h = t.point_of(cl.frame), t.heading_of(cl.frame)
        here = t.rooms_at(p) if cl.frame == "start" else t.rooms_at(
            (p[0] + 0.3 * h[0], p[1] + 0.3 * h[1]))
        for o in t.doors_of(here[0]):
            if o.frame.name in (cl.door, cl.frame):
                continue
            ob = _bearing(t, cl.frame, o.centre_xy)
            assert not _in_class(ob, cl.side), (
                f"{cl.text!r}: {o.frame.name} is also {cl.side} ({ob:.0f} degrees)"
            )


def _ordinal(t: Truth, cl: c.Claim) -> None:
    assert isinstance(cl, c.Ordinal)
    axis = t.hallway_axis(cl.room)
    entry_p = t.point_of(cl.frame)
    entry = entry_p[0] * axis[0] + entry_p[1] * axis[1]
    counted: list[tuple[float, str]] = []
    for d in t.doors_of(t.room(cl.room)):
        if t.is_junction(d) or not t.on_long_side(cl.room, d):
            continue
        if t.side_of_hallway(cl.room, axis, d.centre_xy) != cl.side:
            continue
        along = d.centre_xy[0] * axis[0] + d.centre_xy[1] * axis[1]
        assert abs(along - entry) >= 0.8, f"{cl.text!r}: {d.frame.name} is beside the entry"
        if along > entry:
            counted.append((along, d.frame.name))
    counted.sort()
    names = [n for _, n in counted]
    assert len(names) >= cl.n and names[cl.n - 1] == cl.door, (
        f"{cl.text!r}: the doors on the {cl.side} are {names}, not {cl.door} at {cl.n}"
    )


def _at_end(t: Truth, cl: c.Claim) -> None:
    assert isinstance(cl, c.AtEnd)
    axis = t.hallway_axis(cl.room)
    r = t.room(cl.room)
    far = max(r.min_xy[0] * axis[0] + r.min_xy[1] * axis[1],
              r.max_xy[0] * axis[0] + r.max_xy[1] * axis[1])
    d = t.door(cl.door)
    along = d.centre_xy[0] * axis[0] + d.centre_xy[1] * axis[1]
    assert far - along <= 1.5 + 1e-6, f"{cl.text!r}: {cl.door} is {far - along:.1f} m from the end"
    assert along > t.entry_along(cl.room, axis), cl.text


def _distance(t: Truth, cl: c.Claim) -> None:
    assert isinstance(cl, c.Distance)
    actual = t.arc_of(cl.end) - t.arc_of(cl.start)
    assert abs(actual - cl.metres) <= max(1.0, 0.25 * actual), (
        f"{cl.text!r}: the walk is {actual:.1f} m"
    )


def _passed(t: Truth, name: str) -> tuple[float, float, XY, XY]:
    """(distance, arc, point, direction) of the path's closest approach to an object."""
    o = t.obj(name)
    best = min(((polygon_distance(p, o.footprint), s, k) for k, (p, s) in
                enumerate(t.samples)), key=lambda x: x[0])
    d, s, k = best
    p = t.samples[k][0]
    q = t.samples[min(k + 1, len(t.samples) - 1)][0]
    r = t.samples[max(k - 1, 0)][0]
    return d, s, p, (q[0] - r[0], q[1] - r[1])


def _passes(t: Truth, cl: c.Claim) -> None:
    assert isinstance(cl, c.Passes)
    d, s, p, direction = _passed(t, cl.obj)
    assert d <= 1.6, f"{cl.text!r}: the path keeps {d:.2f} m from {cl.obj}"
    assert 0.3 < s < t.length_m - 0.5, f"{cl.text!r}: {cl.obj} is at the route's end"
    if cl.side is not None:
        centre = t.obj(cl.obj).centre_xy
        a = _angle(direction, (centre[0] - p[0], centre[1] - p[1]))
        assert (a > 0) == (cl.side == "left"), f"{cl.text!r}: {cl.obj} is at {a:.0f} degrees"


def _closest(polygon: Sequence[XY], p: XY) -> XY:
    xs, ys = [q[0] for q in polygon], [q[1] for q in polygon]
    return (min(max(p[0], min(xs)), max(xs)), min(max(p[1], min(ys)), max(ys)))


def _between(t: Truth, cl: c.Claim) -> None:
    assert isinstance(cl, c.Between)
    if cl.where == "goal":
        g = t.goal
        pa, pb = (_closest(t.obj(n).footprint, g) for n in (cl.a, cl.b))
        for name, p in ((cl.a, pa), (cl.b, pb)):
            assert math.dist(p, g) <= 1.4, f"{cl.text!r}: {name} is {math.dist(p, g):.2f} m away"
        a = abs(_angle((pa[0] - g[0], pa[1] - g[1]), (pb[0] - g[0], pb[1] - g[1])))
        assert a >= 140, f"{cl.text!r}: the two are {a:.0f} degrees apart seen from the goal"
        return
    sides = []
    for name in (cl.a, cl.b):
        d, _, p, direction = _passed(t, name)
        assert d <= 1.6, f"{cl.text!r}: the path keeps {d:.2f} m from {name}"
        centre = t.obj(name).centre_xy
        sides.append(_angle(direction, (centre[0] - p[0], centre[1] - p[1])) > 0)
    assert sides[0] != sides[1], f"{cl.text!r}: both on one side"


def _names_room(word: str, room_name: str) -> bool:
    return word in ROOM_WORDS[_use(room_name)] or (word == "hall" and _use(room_name) in
                                                   ("hallway", "entrance_hall"))


def _in_room(t: Truth, cl: c.Claim) -> None:
    assert isinstance(cl, c.InRoom)
    assert _names_room(cl.word, cl.room), f"{cl.text!r}: '{cl.word}' for {cl.room}"
    r = t.room(cl.room)
    pts = t.inside(r)
    assert pts, f"{cl.text!r}: the path never enters {cl.room}"
    if cl.action == "exit":
        assert r.contains(t.start), f"{cl.text!r}: the route does not start in {cl.room}"
        assert len(pts) < len(t.samples), f"{cl.text!r}: the route never leaves {cl.room}"
    if cl.action == "enter":
        assert not r.contains(t.start), f"{cl.text!r}: the route starts in {cl.room}"


def _only_room(t: Truth, cl: c.Claim) -> None:
    assert isinstance(cl, c.OnlyRoom)
    same = [r.name for r in t.layout.rooms if _names_room(cl.word, r.name)]
    assert cl.room in same, cl.text
    if len(same) > 1:  # the legs of one L-shaped hallway are one room to a reader
        assert all(_use(n) == "hallway" for n in same), f"{cl.text!r}: {same} are all so called"
        assert len(same) == 2 and any(
            t.is_junction(d) for d in t.doors_of(t.room(same[0]))
        ), f"{cl.text!r}: {same}"


def _leads_to(t: Truth, cl: c.Claim) -> None:
    assert isinstance(cl, c.LeadsTo)
    assert _names_room(cl.word, cl.room), f"{cl.text!r}: '{cl.word}' for {cl.room}"
    d = t.door(cl.door)
    assert {r.name for r in t.door_rooms(d)} == {cl.room, cl.from_room}, cl.text
    came = t.room_entered_from(cl.from_room)
    here = t.room(cl.from_room)
    behind = set()
    for o in t.doors_of(here):
        a, b = t.door_rooms(o)
        other = b if a.name == cl.from_room else a
        if other.name == came or (t.is_junction(o)):
            continue
        if _names_room(cl.word, other.name):
            behind.add(other.name)
    assert behind == {cl.room}, f"{cl.text!r}: from {cl.from_room} '{cl.word}' may be {behind}"


def _only_door(t: Truth, cl: c.Claim) -> None:
    assert isinstance(cl, c.OnlyDoor)
    came = t.room_entered_from(cl.room)
    doors = []
    for o in t.doors_of(t.room(cl.room)):
        a, b = t.door_rooms(o)
        if came is not None and {a.name, b.name} == {came, cl.room} and o.frame.name != cl.door:
            continue
        doors.append(o.frame.name)
    assert doors == [cl.door], f"{cl.text!r}: the ways out are {doors}"


def _near_door(t: Truth, cl: c.Claim) -> None:
    assert isinstance(cl, c.NearDoor)
    o = t.obj(cl.obj)
    d = t.door(cl.door)
    dist = polygon_distance(d.centre_xy, o.footprint)
    assert dist <= 1.5, f"{cl.text!r}: {cl.obj} is {dist:.2f} m from {cl.door}"
    room = t.rooms_at(o.centre_xy)[0]
    for other in t.doors_of(room):
        if other.frame.name != cl.door:
            assert polygon_distance(other.centre_xy, o.footprint) > dist, cl.text


def _names(t: Truth, cl: c.Claim) -> None:
    assert isinstance(cl, c.Names)
    cls = t.obj(cl.obj).class_name
    words = default_catalogue().get(cls).words
    assert cl.word in words, f"{cl.text!r}: '{cl.word}' does not name a {cls}"


def _stop(t: Truth, cl: c.Claim) -> None:
    assert isinstance(cl, c.Stop)
    o = t.obj(cl.obj)
    radius = float(t.scenario.goal.radius)
    d = polygon_distance(t.goal, o.footprint)
    assert d <= radius, f"{cl.text!r}: the goal is {d:.2f} m from {cl.obj}"
    room = t.rooms_at(o.centre_xy)
    assert room and room[0].contains(t.goal), f"{cl.text!r}: the goal is not in {cl.obj}'s room"
    same = [x for x in t.layout.objects if x.class_name == o.class_name
            and room[0].contains(x.centre_xy)]
    assert len(same) == 1, f"{cl.text!r}: {room[0].name} has {len(same)} of them"
    c_, s_ = math.cos(o.yaw_rad), math.sin(o.yaw_rad)
    dx, dy = t.goal[0] - o.centre_xy[0], t.goal[1] - o.centre_xy[1]
    lx, ly = c_ * dx + s_ * dy, -s_ * dx + c_ * dy
    length, depth = o.size_m[0], o.size_m[1]
    if cl.relation == "front":
        assert ly > depth / 2 and abs(lx) <= length / 2, f"{cl.text!r}: not in front"
    elif cl.relation == "foot":
        assert lx > length / 2 and abs(ly) <= depth / 2, f"{cl.text!r}: not at the foot"
    elif cl.relation == "on":
        assert d == 0.0, f"{cl.text!r}: not on it"


_CHECKS = {
    c.Turn: _turn,
    c.Side: _side,
    c.Ordinal: _ordinal,
    c.AtEnd: _at_end,
    c.Distance: _distance,
    c.Passes: _passes,
    c.Between: _between,
    c.InRoom: _in_room,
    c.OnlyRoom: _only_room,
    c.LeadsTo: _leads_to,
    c.OnlyDoor: _only_door,
    c.NearDoor: _near_door,
    c.Names: _names,
    c.Stop: _stop,
}

IDENTIFYING = (c.Ordinal, c.AtEnd, c.LeadsTo, c.OnlyDoor, c.NearDoor)


def repeated_turns(claims: Sequence[c.Claim]) -> list[str]:
    """Turns toward one target said twice: a reader would turn twice."""
    seen: set[str] = set()
    out = []
    for cl in claims:
        if isinstance(cl, c.Turn) and cl.direction != "straight":
            if cl.toward in seen:
                out.append(cl.text)
            seen.add(cl.toward)
    return out


def crossed_doors(t: Truth) -> list[str]:
    """The doorways the reference path goes through, in order."""
    out = []
    for d in t.layout.doorways:
        try:
            s = t.crossing(d.frame.name).s_m
        except AssertionError:
            continue
        out.append((s, d.frame.name))
    return [n for _, n in sorted(out)]


def unidentified_doors(t: Truth, claims: Sequence[c.Claim]) -> list[str]:
    """Doorways on the route no claim tells apart from the others (goal-only wording aside)."""
    if any(isinstance(cl, c.OnlyRoom) for cl in claims):
        return []
    out = []
    for name in crossed_doors(t):
        if t.is_junction(t.door(name)):
            # The corner of an L-shaped hallway: said as its end, or as a turn into its far leg.
            far = [r.name for r in t.door_rooms(t.door(name))]
            if any(r.contains(t.goal) for r in t.door_rooms(t.door(name))):
                continue  # the goal is along the hallway's other leg
            if not any(
                (isinstance(cl, c.AtEnd) and cl.door == name)
                or (isinstance(cl, c.Turn) and cl.toward in {f"along:{r}" for r in far})
                for cl in claims
            ):
                out.append(name)
            continue
        ok = any(
            (isinstance(cl, IDENTIFYING) and cl.door == name)
            or (isinstance(cl, c.Side) and cl.door == name and cl.identifies)
            for cl in claims
        )
        if not ok:
            out.append(name)
    return out
