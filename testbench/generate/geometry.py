"""Plane geometry the generator shares: axis-aligned rectangles, sides, rounding.

World frame x east, y north, metres. Buildings are made of axis-aligned rooms and furniture
turned by multiples of 90 degrees, so every footprint here is an axis-aligned rectangle.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

XY = tuple[float, float]
SIDES = ("south", "east", "north", "west")
_EPS = 1e-6

# Outward unit normal of each side of a rectangle.
SIDE_NORMAL: dict[str, XY] = {
    "south": (0.0, -1.0),
    "east": (1.0, 0.0),
    "north": (0.0, 1.0),
    "west": (-1.0, 0.0),
}
OPPOSITE = {"south": "north", "north": "south", "east": "west", "west": "east"}


def r2(value: float) -> float:
    """Rounded to the centimetre (what files hold), without a negative zero."""
    out = round(value, 2)
    return 0.0 if out == 0 else out


@dataclass(frozen=True)
class Rect:
    """[x0, x1] x [y0, y1], metres, x0 < x1 and y0 < y1."""

    x0: float
    y0: float
    x1: float
    y1: float

    @property
    def width_m(self) -> float:
        return self.x1 - self.x0

    @property
    def depth_m(self) -> float:
        return self.y1 - self.y0

    @property
    def area_m2(self) -> float:
        return self.width_m * self.depth_m

    @property
    def centre(self) -> XY:
        return ((self.x0 + self.x1) / 2, (self.y0 + self.y1) / 2)

    def contains(self, p: Sequence[float], margin_m: float = 0.0) -> bool:
        return (
            self.x0 + margin_m - _EPS <= p[0] <= self.x1 - margin_m + _EPS
            and self.y0 + margin_m - _EPS <= p[1] <= self.y1 - margin_m + _EPS
        )

    def contains_rect(self, other: Rect) -> bool:
        return (
            other.x0 >= self.x0 - _EPS
            and other.x1 <= self.x1 + _EPS
            and other.y0 >= self.y0 - _EPS
            and other.y1 <= self.y1 + _EPS
        )

    def overlaps(self, other: Rect, gap_m: float = 0.0) -> bool:
        """Interiors closer than gap_m (touching edges do not overlap when gap_m is 0)."""
        return (
            self.x0 < other.x1 + gap_m - _EPS
            and other.x0 < self.x1 + gap_m - _EPS
            and self.y0 < other.y1 + gap_m - _EPS
            and other.y0 < self.y1 + gap_m - _EPS
        )

    def grown(self, margin_m: float) -> Rect:
        return Rect(
            self.x0 - margin_m, self.y0 - margin_m, self.x1 + margin_m, self.y1 + margin_m
        )

    def side_line(self, side: str) -> float:
        """The coordinate of a side: y for south/north, x for east/west."""
        return {"south": self.y0, "north": self.y1, "west": self.x0, "east": self.x1}[side]

    def side_span(self, side: str) -> tuple[float, float]:
        """The interval a side covers along its own direction (x for south/north)."""
        return (self.x0, self.x1) if side in ("south", "north") else (self.y0, self.y1)

    def distance_to(self, p: Sequence[float]) -> float:
        dx = max(self.x0 - p[0], 0.0, p[0] - self.x1)
        dy = max(self.y0 - p[1], 0.0, p[1] - self.y1)
        return math.hypot(dx, dy)

    def rounded(self) -> Rect:
        return Rect(r2(self.x0), r2(self.y0), r2(self.x1), r2(self.y1))


@dataclass(frozen=True)
class SharedEdge:
    """Where two rooms touch: a wall along `axis` ('x' runs east-west) at `line`, over [lo, hi].

    `side_of_a` is the side of the first room the edge lies on.
    """

    axis: str
    line: float
    lo: float
    hi: float
    side_of_a: str

    @property
    def length_m(self) -> float:
        return self.hi - self.lo

    def point(self, t: float) -> XY:
        return (t, self.line) if self.axis == "x" else (self.line, t)


def shared_edge(a: Rect, b: Rect) -> SharedEdge | None:
    """The edge two touching rectangles share (None when they do not share a stretch of wall)."""
    for side, line_a, line_b in (
        ("north", a.y1, b.y0),
        ("south", a.y0, b.y1),
        ("east", a.x1, b.x0),
        ("west", a.x0, b.x1),
    ):
        if abs(line_a - line_b) > _EPS:
            continue
        if side in ("north", "south"):
            lo, hi, axis = max(a.x0, b.x0), min(a.x1, b.x1), "x"
        else:
            lo, hi, axis = max(a.y0, b.y0), min(a.y1, b.y1), "y"
        if hi - lo > _EPS:
            return SharedEdge(axis, line_a, lo, hi, side)
    return None


def attached(hub: Rect, side: str, lo: float, hi: float, depth_m: float) -> Rect:
    """The rectangle on `side` of hub spanning [lo, hi] along that side, depth_m deep."""
    if side == "south":
        return Rect(lo, hub.y0 - depth_m, hi, hub.y0)
    if side == "north":
        return Rect(lo, hub.y1, hi, hub.y1 + depth_m)
    if side == "west":
        return Rect(hub.x0 - depth_m, lo, hub.x0, hi)
    return Rect(hub.x1, lo, hub.x1 + depth_m, hi)


def signed_angle(a: Sequence[float], b: Sequence[float]) -> float:
    """Angle from direction a to direction b, radians in (-pi, pi]; positive is to the left."""
    return math.atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1])


def unit(v: Sequence[float]) -> XY:
    n = math.hypot(v[0], v[1])
    return (v[0] / n, v[1] / n) if n > 0 else (1.0, 0.0)


def sub(a: Sequence[float], b: Sequence[float]) -> XY:
    return (a[0] - b[0], a[1] - b[1])
