"""What an instruction asserts about its route, one record per statement, for checking.

Phrasing returns, beside the text, a claim for every fact it states; each claim names the
world entities it is about (door_<n>, object and room names as the scenario file builds them)
and keeps the words it used (`text`, a fragment of the instruction). Tests check each claim
against the written scenario's geometry, independently of how the generator derived it.

Frames: a traveller's heading at the start is the start yaw; on crossing a door it is the
door's normal pointing the way the route goes; along a hallway it is the hallway's axis
pointing the way the route goes ("along:<room>").
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Claim:
    text: str  # the words of the instruction that state it


@dataclass(frozen=True)
class Turn(Claim):
    """At `at` ("start", a door or "along:<room>"), the way to `toward` (a door, "goal" or
    "along:<room>") turns `direction` (left, right, around, or straight: no turn) from the
    heading there; `slight` for a half turn. The way to a door is the direction to its centre,
    except from along a hallway, where it is the way through the door."""

    at: str
    toward: str
    direction: str
    slight: bool = False


@dataclass(frozen=True)
class Side(Claim):
    """`door` lies `side` (left, right, ahead, behind) of the heading at `frame` (start, a door,
    or along:<room>) when the traveller stands there; `identifies`: no other way out of that
    room (no other door ahead on that side of a hallway) lies on that side."""

    door: str
    frame: str
    side: str
    identifies: bool = True


@dataclass(frozen=True)
class Ordinal(Claim):
    """`door` is the n-th doorway (1-based) on `side` of hallway `room` after `frame`, counting
    the way the route goes (the archway where an L-shaped hallway turns is not counted)."""

    door: str
    room: str
    frame: str
    side: str
    n: int


@dataclass(frozen=True)
class AtEnd(Claim):
    """`door` is at the far end of hallway `room` (in its end wall or within 1.5 m of it)."""

    door: str
    room: str


@dataclass(frozen=True)
class Distance(Claim):
    """About `metres` of walking from `start` (start or a door) to `end` (a door or goal)."""

    start: str
    end: str
    metres: float


@dataclass(frozen=True)
class Passes(Claim):
    """The route passes `obj` (within 1.5 m, not at its ends), on `side` if given."""

    obj: str
    side: str | None = None


@dataclass(frozen=True)
class Between(Claim):
    """The route goes between objects a and b (where=path), or stops between them (goal)."""

    a: str
    b: str
    where: str


@dataclass(frozen=True)
class InRoom(Claim):
    """The route does `action` (exit, enter, cross) room `room`, called `word`."""

    room: str
    word: str
    action: str


@dataclass(frozen=True)
class OnlyRoom(Claim):
    """`room` is the only room the building has that `word` names."""

    room: str
    word: str


@dataclass(frozen=True)
class LeadsTo(Claim):
    """`door` leads into `room` (called `word`), the only room so called that one can enter
    from `from_room` (other than the way one came in)."""

    door: str
    room: str
    word: str
    from_room: str


@dataclass(frozen=True)
class OnlyDoor(Claim):
    """`door` is the only way out of `room` other than the door one came in by."""

    door: str
    room: str


@dataclass(frozen=True)
class NearDoor(Claim):
    """`obj` stands within 1.5 m of `door`, and `door` is the doorway of its room nearest it."""

    door: str
    obj: str


@dataclass(frozen=True)
class Names(Claim):
    """`word` names `obj` (its class's label, class name or one of its synonyms)."""

    obj: str
    word: str


@dataclass(frozen=True)
class Stop(Claim):
    """The goal is beside `obj` (relation near, front, foot, on) within the goal radius."""

    obj: str
    relation: str
