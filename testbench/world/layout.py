"""A scenario's world as pure geometry: merged wall segments with door openings, placed objects.

World frame: x east, y north, z up, metres; yaw in radians counter-clockwise from +x (REP-103).
Room edges become wall segments centred on the edge; where rooms touch, their collinear edges
are merged into one wall (no double walls). Extra walls merge with collinear walls of the same
thickness and height. Wall ends (not door jambs) are extended by half the thickness so corners
close. A door cuts an opening of its clear width out of the wall it lies on and leaves a header
above the doorway (from DOOR_HEIGHT_M to the wall's top) when the wall is taller.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from testbench.errors import BadInputError
from testbench.world.assets import (
    DOOR_FRAME_POST_M,
    DOOR_HEIGHT_M,
    AssetCatalogue,
    Shape,
    default_catalogue,
)

if TYPE_CHECKING:
    from testbench.scenario.models import World

XY = tuple[float, float]
Polygon = tuple[XY, ...]

LEAF_THICKNESS_M = 0.04
LEAF_GAP_M = 0.01  # between the open leaf and the wall face
CYLINDER_SIDES = 16
_EPS = 1e-6


class LayoutError(BadInputError):
    """A world that cannot be built; `where` is the key path of the offending entry."""

    def __init__(self, message: str, where: tuple[str | int, ...] = ()) -> None:
        super().__init__(message)
        self.where = where


@dataclass(frozen=True)
class WallSegment:
    """A straight wall: a box from start_xy to end_xy (centre line), z from base_z_m to top_z_m."""

    start_xy: XY
    end_xy: XY
    thickness_m: float
    base_z_m: float
    top_z_m: float

    @property
    def length_m(self) -> float:
        return math.dist(self.start_xy, self.end_xy)

    @property
    def yaw_rad(self) -> float:
        return math.atan2(self.end_xy[1] - self.start_xy[1], self.end_xy[0] - self.start_xy[0])

    @property
    def centre_xy(self) -> XY:
        return (
            (self.start_xy[0] + self.end_xy[0]) / 2,
            (self.start_xy[1] + self.end_xy[1]) / 2,
        )

    @property
    def height_m(self) -> float:
        return self.top_z_m - self.base_z_m

    @property
    def footprint(self) -> Polygon:
        """Its rectangle in the plane, counter-clockwise."""
        return _rectangle(self.centre_xy, self.yaw_rad, self.length_m, self.thickness_m)


@dataclass(frozen=True)
class PlacedObject:
    """One object of the asset library placed in the world.

    `size_m` is [length along yaw_rad, depth, height]; it occupies z from base_z_m to
    base_z_m + height. `footprint` is its outline in the plane (counter-clockwise).
    """

    class_name: str
    name: str
    label: str
    centre_xy: XY
    yaw_rad: float
    size_m: tuple[float, float, float]
    color_rgb: tuple[float, float, float]
    base_z_m: float
    shape: Shape
    blocks_motion: bool
    footprint: Polygon


@dataclass(frozen=True)
class DoorLeaf:
    """An open door panel: a box centred at centre_xy, yaw_rad along its width, hinged at hinge_xy.

    It stands flat beside the opening, parallel to the wall, `LEAF_GAP_M` off the wall face.
    """

    hinge_xy: XY
    centre_xy: XY
    yaw_rad: float
    size_m: tuple[float, float, float]  # width, thickness, height
    color_rgb: tuple[float, float, float]
    footprint: Polygon


@dataclass(frozen=True)
class Doorway:
    """An opening of width_m centred at centre_xy in a wall running along axis_xy (unit)."""

    index: int
    centre_xy: XY
    width_m: float
    axis_xy: XY
    yaw_rad: float
    height_m: float
    wall_thickness_m: float
    frame: PlacedObject
    leaf: DoorLeaf | None

    @property
    def jambs_xy(self) -> tuple[XY, XY]:
        """The two ends of the clear opening on the wall's centre line."""
        h = self.width_m / 2
        c, a = self.centre_xy, self.axis_xy
        return ((c[0] - a[0] * h, c[1] - a[1] * h), (c[0] + a[0] * h, c[1] + a[1] * h))


@dataclass(frozen=True)
class RoomRect:
    name: str
    min_xy: XY
    max_xy: XY

    def contains(self, xy: Sequence[float]) -> bool:
        return (
            self.min_xy[0] <= xy[0] <= self.max_xy[0] and self.min_xy[1] <= xy[1] <= self.max_xy[1]
        )


@dataclass(frozen=True)
class Layout:
    """Everything the world builder, the ground truth and the checks need, as plain geometry."""

    rooms: tuple[RoomRect, ...]
    walls: tuple[WallSegment, ...]
    doorways: tuple[Doorway, ...]
    objects: tuple[PlacedObject, ...]
    bounds_min_xy: XY
    bounds_max_xy: XY
    wall_height_m: float
    floor_color_rgb: tuple[float, float, float]

    @property
    def all_objects(self) -> tuple[PlacedObject, ...]:
        """Door frames first, then the scenario's objects: everything a detector can see."""
        return tuple(d.frame for d in self.doorways) + self.objects

    def object_named(self, name: str) -> PlacedObject:
        for obj in self.all_objects:
            if obj.name == name:
                return obj
        raise KeyError(f"no object named '{name}'")

    def obstacle_footprints(self, below_z_m: float = math.inf) -> list[tuple[str, Polygon]]:
        """(what, polygon) of everything that blocks motion and starts below `below_z_m`.

        Walls (headers above doorways start at the door height), open door leaves and the
        objects whose class blocks motion. `what` names it for messages.
        """
        out: list[tuple[str, Polygon]] = []
        for i, wall in enumerate(self.walls):
            if wall.base_z_m < below_z_m:
                out.append((f"wall {i} {_fmt(wall.start_xy)}-{_fmt(wall.end_xy)}", wall.footprint))
        for door in self.doorways:
            if door.leaf is not None:
                out.append((f"the leaf of {door.frame.name}", door.leaf.footprint))
        for obj in self.objects:
            if obj.blocks_motion and obj.base_z_m < below_z_m:
                out.append((obj.name, obj.footprint))
        return out

    def clearance_m(self, xy: Sequence[float], below_z_m: float = math.inf) -> tuple[float, str]:
        """Distance from xy to the nearest obstacle (0 inside one) and what that obstacle is."""
        best, what = math.inf, ""
        for name, poly in self.obstacle_footprints(below_z_m):
            d = polygon_distance((float(xy[0]), float(xy[1])), poly)
            if d < best:
                best, what = d, name
        return best, what

    def in_world(self, xy: Sequence[float]) -> bool:
        """Inside a room, or inside the bounds when the world has no rooms."""
        if self.rooms:
            return any(r.contains(xy) for r in self.rooms)
        return (
            self.bounds_min_xy[0] <= xy[0] <= self.bounds_max_xy[0]
            and self.bounds_min_xy[1] <= xy[1] <= self.bounds_max_xy[1]
        )


# ---------------------------------------------------------------------------------------------
# building


@dataclass(frozen=True)
class _Line:
    """A wall's line: unit direction (angle in [0, pi)), offset along the normal, wall kind."""

    direction: XY
    offset: float
    thickness_m: float
    top_z_m: float


def build_layout(world: World, catalogue: AssetCatalogue | None = None) -> Layout:
    """The geometry of a scenario's `world` (testbench.scenario.models.World).

    Raises LayoutError (with `where`, the key path) for a door on no wall, overlapping doors,
    duplicate object names and an unusable world.map. With a map, its occupied cells are the
    walls (testbench.world.ros_map) and rooms generate none.
    """
    catalogue = catalogue or default_catalogue()
    wall_height = float(world.wall_height)
    rooms = tuple(
        RoomRect(r.name or f"room_{i + 1}", _xy(r.min), _xy(r.max))
        for i, r in enumerate(world.rooms)
    )
    from_map = _map_walls(world, wall_height)
    raw: list[tuple[XY, XY, float, float]] = []
    for room in rooms if world.map is None else ():  # a map's rooms are regions: no walls
        (x0, y0), (x1, y1) = room.min_xy, room.max_xy
        corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
        for k in range(4):
            raw.append((corners[k], corners[(k + 1) % 4], 0.1, wall_height))
    for wall in world.walls:
        top = float(wall.height) if wall.height is not None else wall_height
        raw.append((_xy(wall.from_), _xy(wall.to), float(wall.thickness), top))

    # Per line: merged [t0, t1] intervals along it; door cuts keep their jambs unextended.
    lines: dict[tuple[float, ...], tuple[_Line, list[list[float]]]] = {}
    for a, b, thickness, top in raw:
        line, t0, t1 = _line_of(a, b, thickness, top)
        key = (
            round(line.direction[0], 6),
            round(line.direction[1], 6),
            round(line.offset, 6),
            round(thickness, 6),
            round(top, 6),
        )
        lines.setdefault(key, (line, []))[1].append([t0, t1])
    pieces: list[tuple[_Line, float, float]] = []
    for line, intervals in lines.values():
        for t0, t1 in _merge(intervals):
            half = line.thickness_m / 2
            pieces.append((line, t0 - half, t1 + half))

    door_cls = catalogue.get("door")
    doorways: list[Doorway] = []
    headers: list[WallSegment] = []
    for i, door in enumerate(world.doors):
        centre, width = _xy(door.at), float(door.width)
        hit = _find_wall(pieces, centre, width)
        if hit is None:
            raise LayoutError(_door_miss_message(pieces, centre, width), ("world", "doors", i))
        k, partial = hit
        if partial:
            raise LayoutError(
                f"door at {_fmt(centre)} (width {width:g} m) does not fit on its wall: the "
                "opening runs past the wall's end or into another door",
                ("world", "doors", i),
            )
        line, t0, t1 = pieces.pop(k)
        tc = _dot(centre, line.direction)
        lo, hi = tc - width / 2, tc + width / 2
        if lo - t0 > _EPS:
            pieces.append((line, t0, lo))
        if t1 - hi > _EPS:
            pieces.append((line, hi, t1))
        door_height = min(DOOR_HEIGHT_M, line.top_z_m)
        if line.top_z_m - door_height > _EPS:
            headers.append(_segment(line, lo, hi, base_z=door_height))
        on_line = _point(line, tc)
        yaw = math.atan2(line.direction[1], line.direction[0])
        frame = PlacedObject(
            class_name="door",
            name=f"door_{i + 1}",
            label=door_cls.label,
            centre_xy=on_line,
            yaw_rad=yaw,
            size_m=(width + 2 * DOOR_FRAME_POST_M, line.thickness_m + 0.04, door_height),
            color_rgb=door_cls.color_rgb,
            base_z_m=0.0,
            shape=Shape.DOOR_FRAME,
            blocks_motion=door_cls.blocks_motion,
            footprint=_rectangle(on_line, yaw, width + 2 * DOOR_FRAME_POST_M, line.thickness_m),
        )
        leaf = _leaf(line, t0, t1, lo, hi, door_height, door_cls.color_rgb) if door.leaf else None
        doorways.append(
            Doorway(
                i, on_line, width, line.direction, yaw, door_height, line.thickness_m, frame, leaf
            )
        )

    walls = [_segment(line, t0, t1, base_z=0.0) for line, t0, t1 in pieces] + from_map
    walls.sort(key=lambda w: (w.start_xy, w.end_xy))
    headers.sort(key=lambda w: (w.start_xy, w.end_xy))
    objects = _place_objects(world, catalogue, n_doors=len(doorways))
    bounds = _bounds(rooms, [*walls, *headers], objects)
    return Layout(
        rooms=rooms,
        walls=(*walls, *headers),
        doorways=tuple(doorways),
        objects=objects,
        bounds_min_xy=bounds[0],
        bounds_max_xy=bounds[1],
        wall_height_m=wall_height,
        floor_color_rgb=_rgb(world.floor_color),
    )


def _map_walls(world: World, wall_height_m: float) -> list[WallSegment]:
    """The walls of world.map (merged boxes of its occupied cells); [] without a map."""
    path = world.map_path()
    if path is None:
        return []
    from testbench.world.ros_map import RosMapError, load_ros_map, map_walls

    try:
        return map_walls(load_ros_map(path), wall_height_m)
    except RosMapError as exc:
        raise LayoutError(str(exc), ("world", "map")) from exc


def _place_objects(
    world: World, catalogue: AssetCatalogue, n_doors: int
) -> tuple[PlacedObject, ...]:
    counts: dict[str, int] = {"door": n_doors}
    names: set[str] = {f"door_{i + 1}" for i in range(n_doors)}
    placed: list[PlacedObject] = []
    for i, spec in enumerate(world.objects):
        cls = catalogue.get(spec.class_)
        counts[cls.name] = counts.get(cls.name, 0) + 1
        name = spec.id or f"{cls.name}_{counts[cls.name]}"
        if name in names:
            where: tuple[str | int, ...] = ("world", "objects", i, "id" if spec.id else "class")
            raise LayoutError(f"two objects are named '{name}': give each object its own id", where)
        names.add(name)
        size = tuple(float(v) for v in spec.size) if spec.size else cls.size_m
        size3 = (size[0], size[1], size[2])
        centre, yaw = _xy(spec.at), math.radians(float(spec.yaw))
        if cls.shape is Shape.CYLINDER:
            footprint = _ellipse(centre, yaw, size3[0], size3[1])
        else:
            footprint = _rectangle(centre, yaw, size3[0], size3[1])
        placed.append(
            PlacedObject(
                class_name=cls.name,
                name=name,
                label=spec.label or cls.label,
                centre_xy=centre,
                yaw_rad=yaw,
                size_m=size3,
                color_rgb=_rgb(spec.color) if spec.color else cls.color_rgb,
                base_z_m=cls.base_z_m,
                shape=cls.shape,
                blocks_motion=cls.blocks_motion,
                footprint=footprint,
            )
        )
    return tuple(placed)


def _leaf(
    line: _Line,
    t0: float,
    t1: float,
    lo: float,
    hi: float,
    height: float,
    color: tuple[float, float, float],
) -> DoorLeaf:
    """Open flat against the wall on its +normal side, beside the opening where the wall is."""
    width = hi - lo
    # Hinge at the low jamb when the wall continues far enough that way, else at the high one.
    if lo - width >= t0 - _EPS or t1 - hi < lo - t0:
        hinge_t, mid_t = lo, lo - width / 2
    else:
        hinge_t, mid_t = hi, hi + width / 2
    normal = (-line.direction[1], line.direction[0])
    off = line.thickness_m / 2 + LEAF_GAP_M + LEAF_THICKNESS_M / 2
    mid = _point(line, mid_t)
    centre = (mid[0] + normal[0] * off, mid[1] + normal[1] * off)
    hinge = _point(line, hinge_t)
    yaw = math.atan2(line.direction[1], line.direction[0])
    return DoorLeaf(
        hinge_xy=(hinge[0] + normal[0] * off, hinge[1] + normal[1] * off),
        centre_xy=centre,
        yaw_rad=yaw,
        size_m=(width, LEAF_THICKNESS_M, height - 0.01),
        color_rgb=color,
        footprint=_rectangle(centre, yaw, width, LEAF_THICKNESS_M),
    )


def _find_wall(
    pieces: list[tuple[_Line, float, float]], centre: XY, width: float
) -> tuple[int, bool] | None:
    """Index of the piece the door lies on and whether its opening only partly fits."""
    best: tuple[float, int, bool] | None = None
    for k, (line, t0, t1) in enumerate(pieces):
        normal = (-line.direction[1], line.direction[0])
        if abs(_dot(centre, normal) - line.offset) > line.thickness_m / 2 + _EPS:
            continue
        tc = _dot(centre, line.direction)
        if not (t0 - _EPS <= tc <= t1 + _EPS):
            continue
        fits = tc - width / 2 >= t0 - _EPS and tc + width / 2 <= t1 + _EPS
        score = abs(_dot(centre, normal) - line.offset) + (0.0 if fits else 1.0)
        if best is None or score < best[0]:
            best = (score, k, not fits)
    return None if best is None else (best[1], best[2])


def _door_miss_message(pieces: list[tuple[_Line, float, float]], centre: XY, width: float) -> str:
    near = ""
    best = math.inf
    for line, t0, t1 in pieces:
        seg = _segment(line, t0, t1, 0.0)
        d = polygon_distance(centre, seg.footprint)
        if d < best:
            best = d
            near = (
                f"; the nearest wall runs {_fmt(seg.start_xy)}-{_fmt(seg.end_xy)}, {d:.2f} m away"
            )
    return f"door at {_fmt(centre)} (width {width:g} m) is not on any wall{near}"


def _line_of(a: XY, b: XY, thickness: float, top: float) -> tuple[_Line, float, float]:
    dx, dy = b[0] - a[0], b[1] - a[1]
    n = math.hypot(dx, dy)
    ux, uy = dx / n, dy / n
    # Canonical direction: angle in [0, pi), so a->b and b->a give the same line.
    if uy < -_EPS or (abs(uy) <= _EPS and ux < 0):
        ux, uy = -ux, -uy
    if abs(uy) <= _EPS:
        ux, uy = 1.0, 0.0
    elif abs(ux) <= _EPS:
        ux, uy = 0.0, 1.0
    offset = -uy * a[0] + ux * a[1]
    ta, tb = a[0] * ux + a[1] * uy, b[0] * ux + b[1] * uy
    return _Line((ux, uy), offset, thickness, top), min(ta, tb), max(ta, tb)


def _merge(intervals: list[list[float]]) -> list[tuple[float, float]]:
    out: list[list[float]] = []
    for t0, t1 in sorted(intervals):
        if out and t0 <= out[-1][1] + _EPS:
            out[-1][1] = max(out[-1][1], t1)
        else:
            out.append([t0, t1])
    return [(a, b) for a, b in out]


def _point(line: _Line, t: float) -> XY:
    ux, uy = line.direction
    nx, ny = -uy, ux
    return (ux * t + nx * line.offset + 0.0, uy * t + ny * line.offset + 0.0)


def _segment(line: _Line, t0: float, t1: float, base_z: float) -> WallSegment:
    return WallSegment(_point(line, t0), _point(line, t1), line.thickness_m, base_z, line.top_z_m)


def _bounds(
    rooms: Sequence[RoomRect], walls: Sequence[WallSegment], objects: Sequence[PlacedObject]
) -> tuple[XY, XY]:
    pts: list[XY] = []
    for r in rooms:
        pts += [r.min_xy, r.max_xy]
    for w in walls:
        pts += list(w.footprint)
    for o in objects:
        pts += list(o.footprint)
    if not pts:
        return (0.0, 0.0), (0.0, 0.0)
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    return (min(xs), min(ys)), (max(xs), max(ys))


# ---------------------------------------------------------------------------------------------
# plane geometry


def _rectangle(centre: XY, yaw: float, length: float, depth: float) -> Polygon:
    c, s = math.cos(yaw), math.sin(yaw)
    hl, hd = length / 2, depth / 2
    local = ((-hl, -hd), (hl, -hd), (hl, hd), (-hl, hd))
    return tuple((centre[0] + c * x - s * y, centre[1] + s * x + c * y) for x, y in local)


def _ellipse(centre: XY, yaw: float, length: float, depth: float) -> Polygon:
    c, s = math.cos(yaw), math.sin(yaw)
    out = []
    for k in range(CYLINDER_SIDES):
        a = 2 * math.pi * k / CYLINDER_SIDES
        x, y = length / 2 * math.cos(a), depth / 2 * math.sin(a)
        out.append((centre[0] + c * x - s * y, centre[1] + s * x + c * y))
    return tuple(out)


def polygon_distance(p: XY, polygon: Polygon) -> float:
    """Distance from p to a simple polygon (0 when p is inside or on it), metres."""
    inside = False
    best = math.inf
    n = len(polygon)
    for k in range(n):
        a, b = polygon[k], polygon[(k + 1) % n]
        if (a[1] > p[1]) != (b[1] > p[1]):
            x_cross = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
            if p[0] < x_cross:
                inside = not inside
        best = min(best, _segment_distance(p, a, b))
    return 0.0 if inside else best


def _segment_distance(p: XY, a: XY, b: XY) -> float:
    dx, dy = b[0] - a[0], b[1] - a[1]
    n2 = dx * dx + dy * dy
    t = 0.0 if n2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / n2))
    return math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy)


def _dot(a: Sequence[float], b: Sequence[float]) -> float:
    return a[0] * b[0] + a[1] * b[1]


def _xy(v: Sequence[float]) -> XY:
    return (float(v[0]), float(v[1]))


def _rgb(v: Sequence[float]) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


def _fmt(p: Sequence[float]) -> str:
    return f"[{p[0]:g}, {p[1]:g}]"
