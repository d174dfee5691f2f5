"""Where a world's objects stand: not in a wall, not in each other, and not facing a wall.

Objects that block motion stand on the floor; one may touch a wall or another object (pressed
into it up to FLUSH_TOLERANCE_M, a placement measured to the centimetre) but not stand in it:
the simulator would start with bodies inside each other. Objects that do not block motion
are not checked: a picture hangs on a wall, a rug lies under furniture. World frame x east,
y north, metres; an object's front faces its yaw + 90 degrees (testbench.world.assets).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from testbench.scenario.bounds import AddIssue
from testbench.world.convex import (
    Box,
    BoxIndex,
    Penetration,
    Polygon,
    bounding_box,
    cell_size_m,
    extent_xy,
    intersection,
    penetration,
)
from testbench.world.layout import Layout, PlacedObject

FLUSH_TOLERANCE_M = 0.02  # how far an object may press into a wall or another one
FRONT_CLEARANCE_M = 0.3  # less free floor than this in front of an object earns a warning
MAX_LISTED = 3  # overlaps named in one message; the rest are counted
MAX_OVERLAP_ISSUES = 20  # then the check stops: the first ones are enough to start fixing
# Pairs close enough to need the exact test, over the whole check (a few seconds of work):
# a world that crowds more together is refused rather than checked for minutes.
MAX_CLOSE_PAIRS = 200_000

# Classes used from their front (the seat of a sofa or chair, a screen, doors, shelves, the
# basin of a sink, the opening of a fireplace, the keys of a piano, the knee space of a desk).
# Not a bed (its headboard is at one end of its length: either long side may stand against a
# wall), a bathtub (alike on every side), a staircase (its foot is at its back), nor the
# classes with no front: table, rug, plant, lamp, trash_can, picture, door.
FRONT_CLASSES = frozenset(
    {
        "armchair",
        "bookshelf",
        "cabinet",
        "chair",
        "counter",
        "desk",
        "fireplace",
        "piano",
        "refrigerator",
        "sink",
        "sofa",
        "toilet",
        "tv",
    }
)


@dataclass(frozen=True)
class _Obstacle:
    """A wall or an open door leaf: what it is called in messages, footprint, z range (m)."""

    what: str
    footprint: Polygon
    z_range_m: tuple[float, float]


class _Budget:
    """Counts the exact tests against MAX_CLOSE_PAIRS."""

    def __init__(self) -> None:
        self.pairs = 0

    def spend(self, n: int) -> bool:
        """Take n tests; False once the budget is gone."""
        self.pairs += n
        return self.pairs <= MAX_CLOSE_PAIRS


def check_placements(layout: Layout, add: AddIssue) -> None:
    """Each blocking object out of every wall and door leaf, and out of the other objects.

    `layout.objects[i]` is `world.objects[i]`; each problem is an issue at that entry. An
    object outside every room is left to that check's message.
    """
    budget = _Budget()
    found = [0]

    def report(path: tuple[str | int, ...], message: str) -> bool:
        """Add one issue; False when enough have been found to stop looking."""
        found[0] += 1
        if found[0] > MAX_OVERLAP_ISSUES:
            add(path, f"more objects overlap (the first {MAX_OVERLAP_ISSUES} are listed)")
            return False
        add(path, message)
        return True

    ok = _check_walls(layout, report, budget) and _check_each_other(layout, report, budget)
    if not ok and budget.pairs > MAX_CLOSE_PAIRS:
        add(
            ("world", "objects"),
            f"world.objects: more than {MAX_CLOSE_PAIRS:,} pairs of objects and walls stand close "
            "enough together to need an exact overlap test: too crowded to check",
        )


def front_warnings(layout: Layout, add: AddIssue) -> None:
    """A warning for each object of FRONT_CLASSES whose front faces a wall nearer than
    FRONT_CLEARANCE_M, with the yaw that turns it round when that faces open floor."""
    walls = _obstacles(layout, leaves=False)
    fronted = [(i, o) for i, o in enumerate(layout.objects) if o.class_name in FRONT_CLASSES]
    index = _index([bounding_box(o.footprint) for _, o in fronted], walls)
    budget = _Budget()
    for i, obj in fronted:
        probe = _front_probe(obj, 1.0)
        near = [walls[m] for m in index.near(bounding_box(probe))]
        if not budget.spend(len(near)):
            return
        gap = _gap_m(obj, probe, near, 1.0)
        if gap is None:
            continue
        yaw_deg = math.degrees(obj.yaw_rad)
        message = (
            f"world.objects.{i} ({obj.name} at {_fmt(obj.centre_xy)}, yaw {yaw_deg:g}) faces a "
            f"wall {gap:.2f} m in front of it: its front faces yaw + 90 degrees "
            f"({_facing(yaw_deg + 90.0)})"
        )
        back = _front_probe(obj, -1.0)
        behind = [walls[m] for m in index.near(bounding_box(back))]
        if _gap_m(obj, back, behind, -1.0) is None:
            turned = (yaw_deg + 180.0) % 360.0
            message += f"; yaw {turned:g} turns it to face {_facing(turned + 90.0)}"
        add(("world", "objects", i), message)


# ---------------------------------------------------------------------------------------------
# overlaps

Report = Callable[[tuple[str | int, ...], str], bool]


def _check_walls(layout: Layout, report: Report, budget: _Budget) -> bool:
    """Issues for objects in walls or door leaves; False when the check had to stop."""
    blocking = _blocking(layout)
    obstacles = _obstacles(layout, leaves=True)
    index = _index([bounding_box(o.footprint) for _, o in blocking], obstacles)
    for i, obj in blocking:
        near = [obstacles[m] for m in index.near(bounding_box(obj.footprint))]
        if not budget.spend(len(near)):
            return False
        hits: list[tuple[float, str, tuple[float, float]]] = []
        for wall in near:
            if not _z_overlap(_z_range(obj), wall.z_range_m):
                continue
            # the shortest move of the object out of the wall
            push = penetration(wall.footprint, obj.footprint)
            if push is not None and push.depth_m > FLUSH_TOLERANCE_M:
                hits.append((push.depth_m, wall.what, push.direction_xy))
        if not hits:
            continue
        hits.sort(key=lambda h: -h[0])
        parts = [
            f"{what} by {_metres(depth)} m (move it {_heading(direction)})"
            for depth, what, direction in hits[:MAX_LISTED]
        ]
        more = len(hits) - MAX_LISTED
        message = (
            f"world.objects.{i} ({obj.name} at {_fmt(obj.centre_xy)}) overlaps "
            + " and ".join(parts)
            + (f" and {more} more" if more > 0 else "")
            + f": an object may touch a wall (up to {FLUSH_TOLERANCE_M * 100:g} cm into it) "
            "but not stand in it"
        )
        if not report(("world", "objects", i), message):
            return False
    return True


def _check_each_other(layout: Layout, report: Report, budget: _Budget) -> bool:
    """Issues for blocking objects in each other, each at the later one; False when the check
    had to stop."""
    blocking = _blocking(layout)
    boxes = [bounding_box(o.footprint) for _, o in blocking]
    index = BoxIndex(cell_size_m(boxes))
    for b, (j, second) in enumerate(blocking):
        near = index.near(boxes[b])
        index.insert(b, boxes[b])
        if not budget.spend(len(near)):
            return False
        hits: list[tuple[PlacedObject, Penetration]] = []
        for a in near:
            first = blocking[a][1]
            if not _z_overlap(_z_range(first), _z_range(second)):
                continue
            push = penetration(first.footprint, second.footprint)
            if push is not None and push.depth_m > FLUSH_TOLERANCE_M:
                hits.append((first, push))
        if not hits:
            continue
        first, push = hits[0]
        dx, dy = extent_xy(intersection(first.footprint, second.footprint))
        also = f"; it also overlaps {_names([h[0] for h in hits[1:]])}" if len(hits) > 1 else ""
        message = (
            f"world.objects.{j}: {first.name} and {second.name} overlap by {dx:.2f} m x "
            f"{dy:.2f} m ({first.name} at {_fmt(first.centre_xy)}, {second.name} at "
            f"{_fmt(second.centre_xy)}): move {second.name} {_metres(push.depth_m)} m "
            f"{_heading(push.direction_xy)} or make one smaller{also}"
        )
        if not report(("world", "objects", j), message):
            return False
    return True


def _blocking(layout: Layout) -> list[tuple[int, PlacedObject]]:
    """(index, object) of the objects that block motion and stand in the world."""
    return [
        (i, o)
        for i, o in enumerate(layout.objects)
        if o.blocks_motion and layout.in_world(o.centre_xy)
    ]


def _obstacles(layout: Layout, leaves: bool) -> list[_Obstacle]:
    out = [
        _Obstacle(
            f"the wall {_fmt(w.start_xy)}-{_fmt(w.end_xy)}", w.footprint, (w.base_z_m, w.top_z_m)
        )
        for w in layout.walls
    ]
    if leaves:
        for door in layout.doorways:
            if door.leaf is not None:
                out.append(
                    _Obstacle(
                        f"the open door leaf of {door.frame.name}",
                        door.leaf.footprint,
                        (0.0, door.leaf.size_m[2]),
                    )
                )
    return out


def _index(query_boxes: Sequence[Box], obstacles: Sequence[_Obstacle]) -> BoxIndex:
    """The obstacles in a BoxIndex with cells sized for the boxes that will query it."""
    index = BoxIndex(cell_size_m(query_boxes))
    for m, obstacle in enumerate(obstacles):
        index.insert(m, bounding_box(obstacle.footprint))
    return index


# ---------------------------------------------------------------------------------------------
# fronts


def _front_probe(obj: PlacedObject, side: float) -> Polygon:
    """The strip of floor FRONT_CLEARANCE_M deep along the object's front (side 1) or back
    (side -1), a little narrower than the object so a wall it stands flush beside is not in it.
    """
    length, depth = obj.size_m[0], obj.size_m[1]
    margin = min(2.5 * FLUSH_TOLERANCE_M, length / 4)
    ux, uy = math.cos(obj.yaw_rad), math.sin(obj.yaw_rad)
    fx, fy = -uy * side, ux * side
    near_d, far_d = depth / 2, depth / 2 + FRONT_CLEARANCE_M
    half = length / 2 - margin
    cx, cy = obj.centre_xy
    corners = [(-half, near_d), (half, near_d), (half, far_d), (-half, far_d)]
    # local (along, out) -> world; counter-clockwise for either side
    pts = [(cx + ux * a + fx * o, cy + uy * a + fy * o) for a, o in corners]
    return tuple(pts if side > 0 else reversed(pts))


def _gap_m(
    obj: PlacedObject, probe: Polygon, walls: Sequence[_Obstacle], side: float
) -> float | None:
    """Free floor from the object's front (or back) to the nearest wall in the probe, or None."""
    top = obj.base_z_m + obj.size_m[2]
    fx, fy = -math.sin(obj.yaw_rad) * side, math.cos(obj.yaw_rad) * side
    cx, cy = obj.centre_xy
    best: float | None = None
    for wall in walls:
        if wall.z_range_m[0] >= top:  # a header above a doorway, over the object's top
            continue
        inside = intersection(probe, wall.footprint)
        if len(inside) < 3 or _area_m2(inside) < 1e-6:
            continue
        gap = min((x - cx) * fx + (y - cy) * fy for x, y in inside) - obj.size_m[1] / 2
        gap = max(0.0, gap)
        if best is None or gap < best:
            best = gap
    return best


# ---------------------------------------------------------------------------------------------
# small helpers


def _z_range(obj: PlacedObject) -> tuple[float, float]:
    return (obj.base_z_m, obj.base_z_m + obj.size_m[2])


def _z_overlap(a: tuple[float, float], b: tuple[float, float]) -> bool:
    return a[0] < b[1] and b[0] < a[1]


def _area_m2(polygon: Polygon) -> float:
    n = len(polygon)
    twice = sum(
        polygon[k][0] * polygon[(k + 1) % n][1] - polygon[(k + 1) % n][0] * polygon[k][1]
        for k in range(n)
    )
    return abs(twice) / 2


_COMPASS = (
    "east",
    "north-east",
    "north",
    "north-west",
    "west",
    "south-west",
    "south",
    "south-east",
)


def _compass(angle_deg: float) -> str | None:
    """A world direction's name ('north' is +y, 'east' +x), or None between the eight."""
    a = angle_deg % 360.0
    k = round(a / 45.0) % 8
    return _COMPASS[k] if abs((a - 45.0 * k + 180.0) % 360.0 - 180.0) < 1.0 else None


def _facing(angle_deg: float) -> str:
    return _compass(angle_deg) or f"{angle_deg % 360.0:.0f} degrees"


def _heading(direction_xy: tuple[float, float]) -> str:
    angle = math.degrees(math.atan2(direction_xy[1], direction_xy[0]))
    return _compass(angle) or f"towards {angle % 360.0:.0f} degrees"


def _names(objects: Sequence[PlacedObject]) -> str:
    names = [o.name for o in objects[:MAX_LISTED]]
    rest = len(objects) - len(names)
    return ", ".join(names) + (f" and {rest} more" if rest > 0 else "")


def _metres(value_m: float) -> str:
    """Three decimals below 0.1 m, where a millimetre decides against the tolerance; else two."""
    return f"{value_m:.3f}" if value_m < 0.1 else f"{value_m:.2f}"


def _fmt(p: Sequence[float]) -> str:
    return f"[{p[0]:g}, {p[1]:g}]"


__all__ = [
    "FLUSH_TOLERANCE_M",
    "FRONT_CLASSES",
    "FRONT_CLEARANCE_M",
    "check_placements",
    "front_warnings",
]
