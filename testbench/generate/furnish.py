"""Furniture by room use from the asset library: against walls, in the open, never overlapping,
never in front of a door, and never cutting a room's doors off from each other.

Every object is turned by a multiple of 90 degrees, so footprints are axis-aligned rectangles
(testbench.generate.geometry.Rect). A wall object stands with its back to the wall and its
front (local +y, yaw + 90 degrees) into the room; a bed stands with its head to the wall.
Passability is checked on a 5 cm raster of the room, its obstacles grown by the robot's
footprint radius plus a margin: every doorway's approach point must stay in one free region.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from testbench.generate.draw import Draw
from testbench.generate.geometry import OPPOSITE, SIDE_NORMAL, XY, Rect, r2
from testbench.generate.layout import Building, Room
from testbench.world.assets import default_catalogue
from testbench.world.layout import Layout

WALL_HALF_M = 0.05
WALL_GAP_M = 0.02  # between a wall's face and the back of what stands against it
OBJECT_GAP_M = 0.05  # between two objects
PICTURE_OFFSET_M = 0.075  # from the wall's centre line to a hanging picture's centre
APPROACH_M = 0.55  # a doorway's approach point: this far into the room from the wall line
DOOR_KEEPOUT_M = 1.1  # nothing stands closer than this in front of a doorway
CELL_M = 0.05
PASS_MARGIN_M = 0.03  # added to the robot's footprint radius for the raster check
CORRIDOR_CLEAR_M = 1.0  # clear width a hallway keeps beside anything standing in it

# Yaw (degrees) of an object standing against each wall, front into the room.
WALL_YAW = {"south": 0, "north": 180, "west": 270, "east": 90}


@dataclass(frozen=True)
class Item:
    """One object to place: class, centre, yaw (degrees, a multiple of 90), size or the
    class default, colour or the class default, and the room it stands in."""

    cls: str
    at: XY
    yaw_deg: int
    size: tuple[float, float, float] | None
    room: str
    color: tuple[float, float, float] | None = None
    wall: str | None = None  # the wall it stands against, if any

    @property
    def dims(self) -> tuple[float, float, float]:
        return self.size or default_catalogue().get(self.cls).size_m

    @property
    def footprint(self) -> Rect:
        length, depth, _ = self.dims
        if self.yaw_deg % 180 == 90:
            length, depth = depth, length
        return Rect(
            self.at[0] - length / 2, self.at[1] - depth / 2,
            self.at[0] + length / 2, self.at[1] + depth / 2,
        )

    @property
    def blocks(self) -> bool:
        return default_catalogue().get(self.cls).blocks_motion

    @property
    def front_xy(self) -> XY:
        """Unit vector of the direction its front faces (yaw + 90 degrees)."""
        a = math.radians(self.yaw_deg + 90)
        return (round(math.cos(a), 9), round(math.sin(a), 9))


# Colour variants people would tell apart (the class default stays the most common).
PALETTES: dict[str, tuple[tuple[float, float, float], ...]] = {
    "sofa": ((0.55, 0.55, 0.58), (0.45, 0.30, 0.22), (0.20, 0.35, 0.30)),
    "armchair": ((0.60, 0.45, 0.30), (0.50, 0.50, 0.52)),
    "table": ((0.85, 0.85, 0.82), (0.35, 0.25, 0.18)),
    "cabinet": ((0.92, 0.92, 0.90), (0.40, 0.28, 0.18)),
    "chair": ((0.15, 0.15, 0.15), (0.80, 0.78, 0.72)),
    "rug": ((0.30, 0.35, 0.55), (0.75, 0.70, 0.55)),
}


class RoomFurnisher:
    """Places objects in one room, checking overlaps, doorways and passability as it goes."""

    def __init__(
        self,
        room: Room,
        layout: Layout,
        draw: Draw,
        robot_radius_m: float,
        items: list[Item],
    ) -> None:
        self.room = room
        self.draw = draw
        self.items = items  # the building's list: this room's objects are appended to it
        self.radius_m = robot_radius_m
        r = room.rect
        inset = WALL_HALF_M + WALL_GAP_M
        self.interior = Rect(r.x0 + inset, r.y0 + inset, r.x1 - inset, r.y1 - inset)
        self.keepouts: list[Rect] = []
        self.approach: list[XY] = []
        self.leaves: list[Rect] = []
        for door in layout.doorways:
            side = _door_side(r, door.centre_xy)
            if side is None:
                continue
            inward = tuple(-v for v in SIDE_NORMAL[side])
            cx, cy = door.centre_xy
            half = door.width_m / 2 + 0.25
            far = (cx + inward[0] * DOOR_KEEPOUT_M, cy + inward[1] * DOOR_KEEPOUT_M)
            if side in ("south", "north"):
                self.keepouts.append(Rect(cx - half, min(cy, far[1]), cx + half, max(cy, far[1])))
            else:
                self.keepouts.append(Rect(min(cx, far[0]), cy - half, max(cx, far[0]), cy + half))
            self.approach.append((cx + inward[0] * APPROACH_M, cy + inward[1] * APPROACH_M))
            if door.leaf is not None and r.contains(door.leaf.centre_xy):
                xs = [p[0] for p in door.leaf.footprint]
                ys = [p[1] for p in door.leaf.footprint]
                leaf = Rect(min(xs), min(ys), max(xs), max(ys))
                self.leaves.append(leaf)
                self.keepouts.append(leaf.grown(0.08))

    # -- queries -------------------------------------------------------------------------

    @property
    def mine(self) -> list[Item]:
        return [i for i in self.items if i.room == self.room.name]

    def count(self, cls: str) -> int:
        return sum(1 for i in self.mine if i.cls == cls)

    def fits(self, item: Item, gap_m: float = OBJECT_GAP_M) -> bool:
        box = item.footprint
        if item.cls == "picture":
            if not self.room.rect.contains_rect(box):
                return False
        elif not self.interior.contains_rect(box):
            return False
        if any(box.overlaps(k) for k in self.keepouts):
            return False
        return not any(box.overlaps(o.footprint, gap_m) for o in self.items)

    def passable(self, extra: Item | None = None) -> bool:
        """Every doorway's approach point in one free region of the room's raster."""
        r = self.room.rect
        x0, y0 = r.x0 + WALL_HALF_M, r.y0 + WALL_HALF_M
        cols = max(1, round((r.x1 - r.x0 - 2 * WALL_HALF_M) / CELL_M))
        rows = max(1, round((r.y1 - r.y0 - 2 * WALL_HALF_M) / CELL_M))
        blocked = np.zeros((rows + 2, cols + 2), dtype=bool)
        blocked[0, :] = blocked[-1, :] = blocked[:, 0] = blocked[:, -1] = True
        boxes = [i.footprint for i in self.mine if i.blocks]
        if extra is not None and extra.blocks:
            boxes.append(extra.footprint)
        boxes += self.leaves
        for b in boxes:
            c0 = max(0, math.floor((b.x0 - x0) / CELL_M)) + 1
            c1 = min(cols, math.ceil((b.x1 - x0) / CELL_M)) + 1
            r0 = max(0, math.floor((b.y0 - y0) / CELL_M)) + 1
            r1 = min(rows, math.ceil((b.y1 - y0) / CELL_M)) + 1
            blocked[r0:r1, c0:c1] = True
        clearance = ndimage.distance_transform_edt(~blocked) * CELL_M
        free = clearance >= self.radius_m + PASS_MARGIN_M
        labels, _ = ndimage.label(free)
        seen: set[int] = set()
        for ax, ay in self.approach:
            col = int((ax - x0) / CELL_M) + 1
            row = int((ay - y0) / CELL_M) + 1
            if not (0 <= row < rows + 2 and 0 <= col < cols + 2) or not free[row, col]:
                return False
            seen.add(int(labels[row, col]))
        return len(seen) <= 1

    def accept(self, item: Item, gap_m: float = OBJECT_GAP_M) -> Item | None:
        item = Item(
            item.cls, (r2(item.at[0]), r2(item.at[1])), item.yaw_deg % 360, item.size,
            item.room, item.color, item.wall,
        )
        if not self.fits(item, gap_m):
            return None
        if self.room.is_corridor and item.blocks and not self._corridor_clear(item):
            return None
        if item.blocks and not self.passable(item):
            return None
        self.items.append(item)
        return item

    def _corridor_clear(self, item: Item) -> bool:
        box = item.footprint
        across = self.interior.depth_m if self.interior.width_m >= self.interior.depth_m else (
            self.interior.width_m
        )
        depth = box.depth_m if self.interior.width_m >= self.interior.depth_m else box.width_m
        return across - depth >= CORRIDOR_CLEAR_M

    # -- placements ----------------------------------------------------------------------

    def _colour(self, cls: str) -> tuple[float, float, float] | None:
        palette = PALETTES.get(cls)
        if palette and self.draw.chance(0.35):
            return self.draw.choice(palette)
        return None

    def wall(
        self,
        cls: str,
        size: tuple[float, float, float] | None = None,
        p: float = 1.0,
        sides: Sequence[str] | None = None,
        near: Item | None = None,
        region: Rect | None = None,
        tries: int = 14,
    ) -> Item | None:
        """Back to a wall (one of `sides`), front into the room; beside `near` when given."""
        if not self.draw.chance(p):
            return None
        length, depth, _ = size or default_catalogue().get(cls).size_m
        colour = self._colour(cls)
        area = region or self.interior
        candidates = list(sides) if sides else list(WALL_YAW)
        for k in range(tries):
            if near is not None and near.wall and k < 4:
                side = near.wall
                nb = near.footprint
                lo, hi = (nb.x0, nb.x1) if side in ("south", "north") else (nb.y0, nb.y1)
                t = hi + OBJECT_GAP_M + length / 2 if k % 2 == 0 else lo - OBJECT_GAP_M - length / 2
            else:
                side = self.draw.choice(candidates)
                lo, hi = _span(area, side)
                if hi - lo < length:
                    continue
                t = self.draw.uniform(lo + length / 2, hi - length / 2)
            at = self._against(side, t, depth)
            if at is None:
                continue
            candidate = Item(cls, at, WALL_YAW[side], size, self.room.name, colour, side)
            if region is not None and not region.contains_rect(candidate.footprint):
                continue
            item = self.accept(candidate)
            if item is not None:
                return item
        return None

    def _against(self, side: str, t: float, depth: float) -> XY | None:
        i = self.interior
        if side == "south":
            return (t, i.y0 + depth / 2)
        if side == "north":
            return (t, i.y1 - depth / 2)
        if side == "west":
            return (i.x0 + depth / 2, t)
        return (i.x1 - depth / 2, t)

    def corner(self, cls: str, p: float = 1.0, region: Rect | None = None) -> Item | None:
        """A small round object (plant, lamp, bin) in a corner of the room or near one."""
        if not self.draw.chance(p):
            return None
        length, depth, _ = default_catalogue().get(cls).size_m
        area = region or self.interior
        i = self.interior
        corners = [
            (x, y) for x, y in
            [(area.x0, area.y0), (area.x1, area.y0), (area.x0, area.y1), (area.x1, area.y1)]
            if x in (i.x0, i.x1) and y in (i.y0, i.y1)  # a zone's inner edges have no walls
        ]
        corners = self.draw.shuffled(corners)
        for cx, cy in corners:
            for slide in (0.0, 0.6, 1.2):
                sx = 1 if cx == area.x0 else -1
                sy = 1 if cy == area.y0 else -1
                along_x = self.draw.chance(0.5)
                x = cx + sx * (length / 2 + (slide if along_x else 0.0))
                y = cy + sy * (depth / 2 + (0.0 if along_x else slide))
                item = self.accept(Item(cls, (x, y), 0, None, self.room.name))
                if item is not None:
                    return item
        return None

    def bed(self, size: tuple[float, float, float]) -> Item | None:
        """Head against a wall, length into the room."""
        length, width, _ = size
        for side in self.draw.shuffled(list(WALL_YAW)):
            lo, hi = _span(self.interior, side)
            if hi - lo < width:
                continue
            for _ in range(5):
                t = self.draw.uniform(lo + width / 2, hi - width / 2)
                inward = tuple(-v for v in SIDE_NORMAL[side])
                base = self._against(side, t, 0.0)
                assert base is not None
                at = (base[0] + inward[0] * length / 2, base[1] + inward[1] * length / 2)
                yaw = round(math.degrees(math.atan2(inward[1], inward[0])))
                item = self.accept(Item("bed", at, yaw, size, self.room.name, None, side))
                if item is not None:
                    return item
        return None

    def beside_bed(self, bed: Item, size: tuple[float, float, float]) -> Item | None:
        """A bedside cabinet against the head wall, next to the bed."""
        assert bed.wall is not None
        side = bed.wall
        fb = bed.footprint
        lo, hi = (fb.x0, fb.x1) if side in ("south", "north") else (fb.y0, fb.y1)
        for t in self.draw.shuffled([lo - 0.05 - size[0] / 2, hi + 0.05 + size[0] / 2]):
            at = self._against(side, t, size[1])
            assert at is not None
            item = self.accept(Item("cabinet", at, WALL_YAW[side], size, self.room.name, None,
                                    side))
            if item is not None:
                return item
        return None

    def free(
        self,
        cls: str,
        size: tuple[float, float, float] | None = None,
        p: float = 1.0,
        region: Rect | None = None,
        margin_m: float = 0.9,
        tries: int = 12,
    ) -> Item | None:
        """In the open, at least margin_m from the walls (a table, a rug)."""
        if not self.draw.chance(p):
            return None
        length, depth, _ = size or default_catalogue().get(cls).size_m
        area = region or self.interior
        colour = self._colour(cls)
        for _ in range(tries):
            yaw = 0 if self.draw.chance(0.5) else 90
            lx, ly = (length, depth) if yaw == 0 else (depth, length)
            x_lo, x_hi = area.x0 + margin_m + lx / 2, area.x1 - margin_m - lx / 2
            y_lo, y_hi = area.y0 + margin_m + ly / 2, area.y1 - margin_m - ly / 2
            if x_hi < x_lo or y_hi < y_lo:
                continue
            at = (self.draw.uniform(x_lo, x_hi), self.draw.uniform(y_lo, y_hi))
            item = self.accept(Item(cls, at, yaw, size, self.room.name, colour))
            if item is not None:
                return item
        return None

    def around(self, table: Item, n: int) -> list[Item]:
        """Up to n chairs around a table, facing it."""
        fb = table.footprint
        length = max(fb.width_m, fb.depth_m)
        along_x = fb.width_m >= fb.depth_m
        per_side = max(1, min(3, int(length / 0.6)))
        spots: list[tuple[XY, int]] = []
        off = 0.03 + 0.25
        for k in range(per_side):
            t = (k + 0.5) / per_side
            if along_x:
                x = fb.x0 + t * fb.width_m
                spots += [((x, fb.y0 - off), 0), ((x, fb.y1 + off), 180)]
            else:
                y = fb.y0 + t * fb.depth_m
                spots += [((fb.x0 - off, y), 270), ((fb.x1 + off, y), 90)]
        if along_x:
            spots += [((fb.x0 - off, fb.centre[1]), 270), ((fb.x1 + off, fb.centre[1]), 90)]
        else:
            spots += [((fb.centre[0], fb.y0 - off), 0), ((fb.centre[0], fb.y1 + off), 180)]
        colour = self._colour("chair")
        placed: list[Item] = []
        for at, yaw in spots:
            if len(placed) >= n:
                break
            item = self.accept(Item("chair", at, yaw, None, self.room.name, colour), gap_m=0.02)
            if item is not None:
                placed.append(item)
        return placed

    def in_front(
        self, anchor: Item, cls: str, size: tuple[float, float, float], gap_m: float
    ) -> Item | None:
        """Centred in front of anchor (a coffee table before a sofa, a chair at a desk)."""
        fx, fy = anchor.front_xy
        _, depth, _ = anchor.dims
        reach = depth / 2 + gap_m + size[1] / 2
        at = (anchor.at[0] + fx * reach, anchor.at[1] + fy * reach)
        yaw = anchor.yaw_deg if cls != "chair" else anchor.yaw_deg + 180
        return self.accept(Item(cls, at, yaw, size, self.room.name), gap_m=min(gap_m, 0.02))

    def facing(self, anchor: Item, cls: str, size: tuple[float, float, float] | None = None
               ) -> Item | None:
        """Against the wall opposite anchor's, roughly in line with it (a tv across a sofa)."""
        if anchor.wall is None:
            return None
        side = OPPOSITE[anchor.wall]
        along = anchor.at[0] if side in ("south", "north") else anchor.at[1]
        depth = (size or default_catalogue().get(cls).size_m)[1]
        for shift in (0.0, 0.3, -0.3, 0.6, -0.6):
            at = self._against(side, along + shift, depth)
            assert at is not None
            item = self.accept(Item(cls, at, WALL_YAW[side], size, self.room.name, None, side))
            if item is not None:
                return item
        return None

    def picture(self, p: float = 1.0, region: Rect | None = None) -> Item | None:
        """A picture hanging on a wall (above the robot; the format's picture class)."""
        if not self.draw.chance(p):
            return None
        r = self.room.rect
        area = region or self.interior
        for _ in range(8):
            side = self.draw.choice(list(WALL_YAW))
            lo, hi = _span(area, side)
            if hi - lo < 0.8:
                continue
            t = self.draw.uniform(lo + 0.4, hi - 0.4)
            off = PICTURE_OFFSET_M
            at = {
                "south": (t, r.y0 + off),
                "north": (t, r.y1 - off),
                "west": (r.x0 + off, t),
                "east": (r.x1 - off, t),
            }[side]
            item = self.accept(Item("picture", at, WALL_YAW[side], None, self.room.name))
            if item is not None:
                return item
        return None


def _span(area: Rect, side: str) -> tuple[float, float]:
    return (area.x0, area.x1) if side in ("south", "north") else (area.y0, area.y1)


def _door_side(rect: Rect, door_xy: XY) -> str | None:
    """Which side of rect a doorway lies on (None if it is not in this room's walls)."""
    x, y = door_xy
    eps = 1e-6
    if rect.x0 - eps <= x <= rect.x1 + eps:
        if abs(y - rect.y0) < eps:
            return "south"
        if abs(y - rect.y1) < eps:
            return "north"
    if rect.y0 - eps <= y <= rect.y1 + eps:
        if abs(x - rect.x0) < eps:
            return "west"
        if abs(x - rect.x1) < eps:
            return "east"
    return None


# ---------------------------------------------------------------------------------------------
# recipes by room use


def _size(draw: Draw, lengths: tuple[float, float], depth: float, height: float
          ) -> tuple[float, float, float]:
    return (draw.step(lengths[0], lengths[1], 0.1), depth, height)


def _kitchen(f: RoomFurnisher, region: Rect | None = None) -> None:
    d = f.draw
    counter = f.wall("counter", _size(d, (1.2, 2.4), 0.6, 0.9), region=region)
    f.wall("sink", (d.choice((0.6, 0.8)), 0.6, 0.9), p=0.9, near=counter, region=region)
    f.wall("refrigerator", p=0.95, near=counter if d.chance(0.5) else None, region=region)
    f.wall("counter", _size(d, (1.0, 1.8), 0.6, 0.9), p=0.4, region=region)
    f.wall("cabinet", (d.choice((0.6, 0.8, 1.0)), 0.45, 0.9), p=0.3, region=region)
    if region is None:
        table = f.free("table", _size(d, (1.0, 1.4), d.choice((0.7, 0.8)), 0.75), p=0.45,
                       margin_m=0.8)
        if table is not None:
            f.around(table, d.integer(2, 4))
    f.corner("trash_can", p=0.6, region=region)
    f.corner("plant", p=0.15, region=region)
    f.picture(p=0.25, region=region)


def _dining_room(f: RoomFurnisher, region: Rect | None = None) -> None:
    d = f.draw
    table = f.free("table", _size(d, (1.4, 2.0), d.choice((0.8, 0.9, 1.0)), 0.75),
                   region=region, margin_m=0.75)
    if table is not None:
        f.around(table, d.integer(4, 6))
    f.wall("cabinet", (d.step(1.2, 1.8, 0.2), 0.45, 0.9), p=0.6, region=region)
    f.corner("plant", p=0.5, region=region)
    f.corner("lamp", p=0.25, region=region)
    f.wall("fireplace", p=0.12, region=region)
    f.picture(p=0.6, region=region)


def _living_room(f: RoomFurnisher, region: Rect | None = None) -> None:
    d = f.draw
    sofa = f.wall("sofa", _size(d, (1.8, 2.4), 0.9, 0.85), region=region)
    if sofa is not None:
        f.in_front(sofa, "table", (d.choice((0.9, 1.0, 1.2)), d.choice((0.5, 0.6)), 0.45),
                   gap_m=d.choice((0.4, 0.5)))
        f.facing(sofa, "tv", (d.choice((1.0, 1.2, 1.4)), 0.45, 1.2))
    f.wall("armchair", p=0.6, region=region)
    f.wall("armchair", p=0.25, region=region)
    f.wall("bookshelf", (d.choice((0.8, 0.9, 1.2)), 0.35, 1.9), p=0.4, region=region)
    f.wall("fireplace", p=0.2, region=region)
    f.wall("piano", p=0.12, region=region)
    f.corner("lamp", p=0.5, region=region)
    f.corner("plant", p=0.55, region=region)
    f.free("rug", (d.choice((1.6, 2.0, 2.4)), d.choice((1.2, 1.4, 1.6)), 0.01), p=0.35,
           region=region, margin_m=0.6)
    f.picture(p=0.6, region=region)


def _bedroom(f: RoomFurnisher, region: Rect | None = None) -> None:
    d = f.draw
    double = d.chance(0.65)
    bed = f.bed((2.0, d.choice((1.4, 1.6)) if double else 0.9, 0.55))
    if bed is not None:
        if d.chance(0.6):
            f.beside_bed(bed, (0.45, 0.4, 0.55))
        if double and d.chance(0.4):
            f.beside_bed(bed, (0.45, 0.4, 0.55))
    f.wall("cabinet", (d.step(1.0, 1.6, 0.2), 0.6, 2.0), p=0.7)  # a wardrobe
    f.wall("cabinet", (d.choice((0.8, 1.0)), 0.45, 0.8), p=0.3)  # a chest of drawers
    desk = f.wall("desk", p=0.25)
    if desk is not None:
        f.in_front(desk, "chair", (0.5, 0.5, 0.9), gap_m=0.05)
    f.wall("armchair", p=0.15)
    f.corner("lamp", p=0.3)
    f.corner("plant", p=0.2)
    f.free("rug", (d.choice((1.4, 1.6)), d.choice((0.8, 1.0)), 0.01), p=0.25, margin_m=0.5)
    f.picture(p=0.5)
    del region


def _bathroom(f: RoomFurnisher, region: Rect | None = None) -> None:
    d = f.draw
    f.wall("toilet")
    f.wall("sink", (d.choice((0.5, 0.6, 0.8)), 0.5, 0.9))
    long_side = max(f.interior.width_m, f.interior.depth_m)
    if long_side >= 2.6:
        f.wall("bathtub", p=0.6)
    f.wall("cabinet", (0.6, 0.35, 0.8), p=0.3)
    f.corner("trash_can", p=0.4)
    del region


def _study(f: RoomFurnisher, region: Rect | None = None) -> None:
    d = f.draw
    desk = f.wall("desk", _size(d, (1.2, 1.6), 0.6, 0.75))
    if desk is not None:
        f.in_front(desk, "chair", (0.5, 0.5, 0.9), gap_m=0.05)
    f.wall("bookshelf", (d.choice((0.8, 0.9, 1.2)), 0.35, 1.9))
    f.wall("bookshelf", (d.choice((0.8, 0.9)), 0.35, 1.9), p=0.4)
    f.wall("armchair", p=0.4)
    f.wall("cabinet", (0.8, 0.45, 0.9), p=0.25)
    f.corner("lamp", p=0.45)
    f.corner("plant", p=0.3)
    f.picture(p=0.4)
    del region


def _office(f: RoomFurnisher, region: Rect | None = None) -> None:
    d = f.draw
    desks = d.integer(1, 1 + int(f.interior.area_m2 // 6))
    for _ in range(min(desks, 4)):
        desk = f.wall("desk", _size(d, (1.2, 1.6), d.choice((0.6, 0.7)), 0.75))
        if desk is not None:
            f.in_front(desk, "chair", (0.5, 0.5, 0.9), gap_m=0.05)
    f.wall("bookshelf", (d.choice((0.8, 0.9, 1.2)), 0.35, 1.9), p=0.5)
    f.wall("cabinet", (d.choice((0.8, 1.0, 1.2)), 0.45, 1.0), p=0.5)
    f.corner("plant", p=0.6)
    f.corner("trash_can", p=0.5)
    f.picture(p=0.5)
    del region


def _meeting_room(f: RoomFurnisher, region: Rect | None = None) -> None:
    d = f.draw
    table = f.free("table", _size(d, (1.8, 3.0), d.choice((1.0, 1.2)), 0.75), margin_m=0.8)
    if table is not None:
        f.around(table, d.integer(4, 8))
    f.wall("tv", (d.choice((1.2, 1.4)), 0.45, 1.2), p=0.6)
    f.wall("cabinet", (d.choice((1.0, 1.2)), 0.45, 0.9), p=0.3)
    f.corner("plant", p=0.5)
    f.picture(p=0.4)
    del region


def _entrance_hall(f: RoomFurnisher, region: Rect | None = None) -> None:
    d = f.draw
    f.wall("staircase", p=0.3)
    f.wall("cabinet", (d.choice((0.8, 1.0, 1.2)), 0.45, 1.0), p=0.6)
    f.corner("plant", p=0.5)
    f.wall("chair", p=0.25)
    f.free("rug", (d.choice((1.2, 1.6)), d.choice((0.8, 1.0)), 0.01), p=0.4, margin_m=0.3)
    f.picture(p=0.5)
    del region


def _lobby(f: RoomFurnisher, region: Rect | None = None) -> None:
    d = f.draw
    f.wall("counter", _size(d, (1.6, 2.4), 0.6, 1.0), p=0.6)  # a reception desk
    sofa = f.wall("sofa", _size(d, (1.8, 2.2), 0.9, 0.85), p=0.8)
    if sofa is not None:
        f.in_front(sofa, "table", (1.0, 0.6, 0.45), gap_m=0.45)
    f.wall("armchair", p=0.6)
    f.wall("armchair", p=0.4)
    f.corner("plant")
    f.corner("plant", p=0.5)
    f.picture(p=0.5)
    del region


def _hallway(f: RoomFurnisher, region: Rect | None = None) -> None:
    d = f.draw
    for _ in range(d.integer(0, 2)):
        f.picture()
    f.corner("plant", p=0.45)
    f.wall("cabinet", (d.choice((0.8, 1.0, 1.2)), 0.4, 0.9), p=0.3)
    f.wall("bookshelf", (0.9, 0.35, 1.9), p=0.15)
    f.corner("trash_can", p=0.15)
    f.wall("lamp", p=0.1)
    del region


def _open_plan(f: RoomFurnisher, region: Rect | None = None) -> None:
    """Kitchen, dining and living zones along the room's long axis, in a random order."""
    d = f.draw
    i = f.interior
    along_x = i.width_m >= i.depth_m
    total = i.width_m if along_x else i.depth_m
    kitchen_m = d.uniform(2.2, 2.8)
    living_m = d.uniform(2.8, max(2.8, total - kitchen_m - 2.2))
    order = ["kitchen", "dining", "living"] if d.chance(0.5) else ["living", "dining", "kitchen"]
    lengths = {"kitchen": kitchen_m, "living": living_m,
               "dining": max(0.0, total - kitchen_m - living_m)}
    start = i.x0 if along_x else i.y0
    zones: dict[str, Rect] = {}
    for name in order:
        end = start + lengths[name]
        zones[name] = Rect(start, i.y0, end, i.y1) if along_x else Rect(i.x0, start, i.x1, end)
        start = end
    _kitchen(f, zones["kitchen"])
    _living_room(f, zones["living"])
    dining = zones["dining"]
    if min(dining.width_m, dining.depth_m) >= 1.8:
        table = f.free("table", _size(d, (1.2, 1.6), 0.8, 0.75), region=dining, margin_m=0.4)
        if table is not None:
            f.around(table, d.integer(2, 6))


RECIPES: dict[str, Callable[[RoomFurnisher, Rect | None], None]] = {
    "kitchen": _kitchen,
    "dining_room": _dining_room,
    "living_room": _living_room,
    "bedroom": _bedroom,
    "bathroom": _bathroom,
    "study": _study,
    "office": _office,
    "meeting_room": _meeting_room,
    "entrance_hall": _entrance_hall,
    "lobby": _lobby,
    "hallway": _hallway,
    "open_plan": _open_plan,
}

# Where a second instance of a class may stand (for look-alikes away from the goal's room).
PLAUSIBLE_ROOMS: dict[str, tuple[str, ...]] = {
    "sofa": ("living_room", "lobby", "study", "open_plan", "office"),
    "armchair": ("living_room", "lobby", "study", "bedroom", "open_plan", "office"),
    "table": ("kitchen", "dining_room", "living_room", "meeting_room", "open_plan", "lobby"),
    "bed": ("bedroom",),
    "tv": ("living_room", "bedroom", "meeting_room", "study", "open_plan", "lobby"),
    "desk": ("study", "office", "bedroom"),
    "bookshelf": ("study", "office", "living_room", "bedroom", "hallway", "open_plan"),
    "cabinet": tuple(RECIPES),
    "plant": tuple(RECIPES),
    "lamp": ("living_room", "bedroom", "study", "dining_room", "lobby", "open_plan"),
    "trash_can": ("kitchen", "office", "bathroom", "hallway", "study"),
    "sink": ("kitchen", "bathroom", "open_plan"),
    "refrigerator": ("kitchen", "open_plan", "office"),
    "counter": ("kitchen", "open_plan", "lobby"),
    "fireplace": ("living_room", "dining_room", "study", "open_plan"),
    "toilet": ("bathroom",),
    "bathtub": ("bathroom",),
    "piano": ("living_room", "open_plan", "lobby"),
    "chair": tuple(RECIPES),
}


# Classes that get a look-alike in another room when only one room has them.
LOOKALIKE_CLASSES = (
    "sofa", "armchair", "table", "tv", "bookshelf", "plant", "cabinet", "lamp", "desk", "sink",
    "refrigerator", "counter", "fireplace", "bed", "trash_can",
)


def furnish(building: Building, layout: Layout, draw: Draw, robot_radius_m: float) -> list[Item]:
    """Objects for every room of the building by its use (layout: its rooms and doors only)."""
    items: list[Item] = []
    for room in building.rooms:
        f = RoomFurnisher(room, layout, draw, robot_radius_m, items)
        RECIPES[room.use](f, None)
    return items


def add_lookalike(
    building: Building,
    layout: Layout,
    items: list[Item],
    cls: str,
    away_from: str,
    draw: Draw,
    robot_radius_m: float,
) -> Item | None:
    """A second `cls` in a room other than `away_from` where one plausibly stands (or None)."""
    rooms = [
        r for r in building.rooms
        if r.name != away_from and r.use in PLAUSIBLE_ROOMS.get(cls, ())
    ]
    for room in draw.shuffled(rooms):
        f = RoomFurnisher(room, layout, draw, robot_radius_m, items)
        if cls in ("plant", "lamp", "trash_can"):
            placed = f.corner(cls)
        elif cls == "bed":
            placed = f.bed((2.0, 0.9, 0.55))
        elif cls in ("table", "rug"):
            placed = f.free(cls, margin_m=0.7)
        else:
            placed = f.wall(cls)
        if placed is not None:
            return placed
    return None
