"""Primitive parts (boxes, cylinders, spheres) that make up each asset class's simulated body.

Local object frame: origin on the floor (or at base_z) below the object's centre, x along its
length (its yaw), y along its depth with the front at +y, z up. Every class fits inside its
[length, depth, height] box, as the asset catalogue promises. Pure geometry, no PyBullet.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from testbench.world.assets import DOOR_FRAME_POST_M, Shape

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class Part:
    """One primitive: kind box (half extents) | cylinder (radius, length along z) | sphere
    (radius); centre in the object frame (m), colour scale applied to the object's colour,
    and whether it collides (thin decorations do not)."""

    kind: str
    centre: Vec3
    half_extents: Vec3 = (0.0, 0.0, 0.0)
    radius: float = 0.0
    length: float = 0.0
    shade: float = 1.0
    collides: bool = True
    color: Vec3 | None = None  # overrides the object's colour when given


def _box(
    cx: float,
    cy: float,
    cz: float,
    sx: float,
    sy: float,
    sz: float,
    shade: float = 1.0,
    **kw: object,
) -> Part:
    return Part("box", (cx, cy, cz), (sx / 2.0, sy / 2.0, sz / 2.0), shade=shade, **kw)  # type: ignore[arg-type]


def _legs(length: float, depth: float, height: float, leg: float, shade: float) -> list[Part]:
    ix, iy = length / 2.0 - leg / 2.0, depth / 2.0 - leg / 2.0
    return [
        _box(sx * ix, sy * iy, height / 2.0, leg, leg, height, shade)
        for sx in (-1, 1)
        for sy in (-1, 1)
    ]


def parts_for(class_name: str, shape: Shape, size: Vec3) -> list[Part]:
    """The parts of one object of `class_name` with the given [length, depth, height]."""
    L, D, H = size
    builder = _BY_CLASS.get(class_name)
    if builder is not None:
        return builder(L, D, H)
    return _BY_SHAPE[shape](L, D, H)


def _table(L: float, D: float, H: float) -> list[Part]:
    top = min(0.04, H * 0.2)
    leg = min(0.06, L * 0.15, D * 0.15)
    return [_box(0, 0, H - top / 2.0, L, D, top), *_legs(L, D, H - top, leg, 0.7)]


def _chair(L: float, D: float, H: float) -> list[Part]:
    seat_h, seat_t = min(0.45, H * 0.5), 0.05
    leg = min(0.04, L * 0.12)
    back_t = min(0.05, D * 0.15)
    return [
        _box(0, 0, seat_h - seat_t / 2.0, L, D, seat_t),
        *_legs(L, D, seat_h - seat_t, leg, 0.7),
        _box(0, -D / 2.0 + back_t / 2.0, (seat_h + H) / 2.0, L, back_t, H - seat_h, 0.9),
    ]


def _sofa(L: float, D: float, H: float) -> list[Part]:
    arm_w = min(0.18, L * 0.12)
    back_t = min(0.22, D * 0.25)
    seat_h = min(0.45, H * 0.5)
    arm_h = min(0.65, H * 0.75)
    return [
        _box(0, back_t / 2.0, seat_h / 2.0, L - 2 * arm_w, D - back_t, seat_h),
        _box(0, -D / 2.0 + back_t / 2.0, H / 2.0, L, back_t, H, 0.85),
        _box(-L / 2.0 + arm_w / 2.0, back_t / 2.0, arm_h / 2.0, arm_w, D - back_t, arm_h, 0.9),
        _box(L / 2.0 - arm_w / 2.0, back_t / 2.0, arm_h / 2.0, arm_w, D - back_t, arm_h, 0.9),
    ]


def _bed(L: float, D: float, H: float) -> list[Part]:
    frame_h = H * 0.55
    head_t = min(0.08, L * 0.05)
    return [
        _box(head_t / 2.0, 0, frame_h / 2.0, L - head_t, D, frame_h, 0.55),
        _box(
            head_t / 2.0,
            0,
            (frame_h + H) / 2.0 - 0.005,
            L - head_t - 0.02,
            D - 0.04,
            H - frame_h - 0.01,
        ),
        _box(-L / 2.0 + head_t / 2.0, 0, H / 2.0, head_t, D, H, 0.5),
    ]


def _bookshelf(L: float, D: float, H: float) -> list[Part]:
    side, back = 0.03, 0.02
    parts = [
        _box(-L / 2.0 + side / 2.0, 0, H / 2.0, side, D, H),
        _box(L / 2.0 - side / 2.0, 0, H / 2.0, side, D, H),
        _box(0, -D / 2.0 + back / 2.0, H / 2.0, L - 2 * side, back, H, 0.8),
    ]
    shelves = max(2, round(H / 0.38))
    for i in range(shelves + 1):
        z = min(H - 0.0125, 0.0125 + i * (H - 0.025) / shelves)
        parts.append(_box(0, 0, z, L - 2 * side, D, 0.025))
    for i in range(shelves):  # a row of books on each shelf (visual only)
        z0 = 0.025 + i * (H - 0.025) / shelves
        book_h = (H - 0.025) / shelves * 0.7
        parts.append(
            _box(
                0,
                0.01,
                z0 + book_h / 2.0,
                L - 2 * side - 0.04,
                D - 0.08,
                book_h,
                collides=False,
                color=(0.55 - 0.1 * (i % 2), 0.2, 0.2 + 0.15 * (i % 3)),
            )
        )
    return parts


def _refrigerator(L: float, D: float, H: float) -> list[Part]:
    handle = _box(
        L / 2.0 - 0.08, D / 2.0 - 0.015, H * 0.65, 0.03, 0.03, H * 0.3, 0.6, collides=False
    )
    return [
        _box(0, -0.02, H / 2.0, L, D - 0.04, H),
        handle,
        _box(0, D / 2.0 - 0.02, H * 0.62, L - 0.02, 0.01, 0.01, 0.5, collides=False),
    ]


def _sink(L: float, D: float, H: float) -> list[Part]:
    return [
        _box(0, 0, (H - 0.05) / 2.0, L, D, H - 0.05, 0.8),
        _box(0, 0, H - 0.025, L, D, 0.05),
        _box(0, 0.02, H - 0.004, L * 0.6, D * 0.5, 0.01, 0.6, collides=False),
    ]


def _toilet(L: float, D: float, H: float) -> list[Part]:
    tank_d = min(0.2, D * 0.3)
    bowl_h = min(0.42, H * 0.55)
    bowl_r = min(L, D - tank_d) / 2.0
    return [
        _box(0, -D / 2.0 + tank_d / 2.0, H / 2.0, L, tank_d, H),
        Part(
            "cylinder", (0, -D / 2.0 + tank_d + bowl_r, bowl_h / 2.0), radius=bowl_r, length=bowl_h
        ),
    ]


def _bathtub(L: float, D: float, H: float) -> list[Part]:
    wall = 0.07
    return [
        _box(0, 0, 0.05, L, D, 0.1, 0.9),
        _box(0, D / 2.0 - wall / 2.0, H / 2.0, L, wall, H),
        _box(0, -D / 2.0 + wall / 2.0, H / 2.0, L, wall, H),
        _box(L / 2.0 - wall / 2.0, 0, H / 2.0, wall, D - 2 * wall, H),
        _box(-L / 2.0 + wall / 2.0, 0, H / 2.0, wall, D - 2 * wall, H),
    ]


def _fireplace(L: float, D: float, H: float) -> list[Part]:
    mantel = 0.08
    open_w, open_h = L * 0.5, H * 0.55
    side_w = (L - open_w) / 2.0
    return [
        _box(-L / 2.0 + side_w / 2.0, 0, (H - mantel) / 2.0, side_w, D, H - mantel),
        _box(L / 2.0 - side_w / 2.0, 0, (H - mantel) / 2.0, side_w, D, H - mantel),
        _box(0, 0, (open_h + H - mantel) / 2.0, open_w, D, H - mantel - open_h),
        _box(0, -D / 4.0, open_h / 2.0, open_w, D / 2.0, open_h, color=(0.08, 0.06, 0.05)),
        _box(0, 0, H - mantel / 2.0, L, D, mantel, 0.8),
    ]


def _piano(L: float, D: float, H: float) -> list[Part]:
    key_h = min(0.72, H * 0.6)
    body_d = D * 0.55
    return [
        _box(0, -D / 2.0 + body_d / 2.0, H / 2.0, L, body_d, H),
        _box(0, D / 2.0 - (D - body_d) / 2.0, key_h - 0.05, L * 0.9, D - body_d, 0.1),
        _box(
            0,
            D / 2.0 - (D - body_d) / 2.0 + 0.02,
            key_h + 0.005,
            L * 0.85,
            (D - body_d) * 0.6,
            0.01,
            color=(0.95, 0.95, 0.93),
            collides=False,
        ),
        *_legs_front(L, D, body_d, key_h - 0.1),
    ]


def _legs_front(L: float, D: float, body_d: float, height: float) -> list[Part]:
    y = D / 2.0 - 0.03
    return [_box(s * (L * 0.45 - 0.03), y, height / 2.0, 0.05, 0.05, height) for s in (-1, 1)]


def _plant(L: float, D: float, H: float) -> list[Part]:
    pot_h = H * 0.35
    r = min(L, D) / 2.0
    return [
        Part(
            "cylinder", (0, 0, pot_h / 2.0), radius=r * 0.6, length=pot_h, color=(0.55, 0.33, 0.22)
        ),
        Part("sphere", (0, 0, H - r), radius=r),
        Part(
            "cylinder",
            (0, 0, (pot_h + H - r) / 2.0),
            radius=0.03,
            length=max(0.01, H - r - pot_h),
            shade=0.6,
        ),
    ]


def _lamp(L: float, D: float, H: float) -> list[Part]:
    r = min(L, D) / 2.0
    shade_h = min(0.35, H * 0.25)
    return [
        Part("cylinder", (0, 0, 0.015), radius=r * 0.6, length=0.03, shade=0.4),
        Part("cylinder", (0, 0, (H - shade_h) / 2.0), radius=0.015, length=H - shade_h, shade=0.4),
        Part("cylinder", (0, 0, H - shade_h / 2.0), radius=r, length=shade_h),
    ]


def _cylinder(L: float, D: float, H: float) -> list[Part]:
    return [Part("cylinder", (0, 0, H / 2.0), radius=min(L, D) / 2.0, length=H)]


def _box_shape(L: float, D: float, H: float) -> list[Part]:
    return [_box(0, 0, H / 2.0, L, D, H)]


def _flat(L: float, D: float, H: float) -> list[Part]:
    return [_box(0, 0, H / 2.0, L, D, H)]


def _tv(L: float, D: float, H: float) -> list[Part]:
    stand_h = min(0.5, H * 0.45)
    screen_t = min(0.06, D * 0.3)
    return [
        _box(0, 0, stand_h / 2.0, L, D, stand_h, 3.0),
        _box(0, 0, stand_h + 0.03, 0.2, 0.15, 0.06, 0.8),
        _box(0, 0, (stand_h + 0.06 + H) / 2.0, L * 0.95, screen_t, H - stand_h - 0.06),
    ]


def _door_frame(L: float, D: float, H: float) -> list[Part]:
    """Posts inside the frame's length, either side of the clear opening; lintel on top."""
    post = DOOR_FRAME_POST_M
    x = L / 2.0 - post / 2.0
    return [
        _box(-x, 0, H / 2.0, post, D, H),
        _box(x, 0, H / 2.0, post, D, H),
        _box(0, 0, H - post / 2.0, L - 2 * post, D, post),
    ]


def _stairs(L: float, D: float, H: float) -> list[Part]:
    steps = max(1, math.ceil(H / 0.18))
    rise, tread = H / steps, D / steps
    parts = []
    for i in range(steps):
        y0 = -D / 2.0 + i * tread
        top = (i + 1) * rise
        parts.append(
            _box(0, (y0 + D / 2.0) / 2.0, top / 2.0, L, D / 2.0 - y0, top, 1.0 - 0.03 * (i % 2))
        )
    return parts


_BY_CLASS = {
    "sofa": _sofa,
    "armchair": _sofa,
    "bed": _bed,
    "bookshelf": _bookshelf,
    "refrigerator": _refrigerator,
    "sink": _sink,
    "toilet": _toilet,
    "bathtub": _bathtub,
    "fireplace": _fireplace,
    "piano": _piano,
    "plant": _plant,
    "lamp": _lamp,
}
_BY_SHAPE = {
    Shape.BOX: _box_shape,
    Shape.TABLE_WITH_LEGS: _table,
    Shape.CHAIR: _chair,
    Shape.CYLINDER: _cylinder,
    Shape.FLAT: _flat,
    Shape.TV_ON_STAND: _tv,
    Shape.DOOR_FRAME: _door_frame,
    Shape.STAIRS: _stairs,
}
