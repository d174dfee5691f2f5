"""Which region of the map a named room is, and where a stage that names it may end.

The node solver's rooms (config rooms.segments): the map is cut into regions at its doorways
(gcvln.agent.room_segments), with the cells of the objects on it counted as room space (rooms
are walled, not furnished, apart). A region is named by the marker objects standing in it
(gcvln.agent.rooms, each weighed by how much it tells); a passage (hall, corridor, foyer) is a
region shaped like one (narrow and long, whatever stands in it), else one no room type's
marker stands in, the narrower the likelier. A stage that names a room:
- enters it when it starts elsewhere: its waypoint at least enter_depth_m inside the region;
- leaves it when it starts inside it and the relation is "through" ("exit the kitchen"): its
  waypoint leave_min_m to leave_max_m outside the region, just past a doorway;
- stays in it otherwise ("in the bedroom, walk 2 metres");
- goes along a passage one stands in ("walk down the hall", "follow the corridor"): no
  bound at all, the stage's direction leads, as for a room without markers.
Map frame, metres.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from gcvln.agent.room_segments import (
    Region,
    RegionBandTerm,
    Segmentation,
    outside_other_regions,
    region_band,
    segment_rooms,
)
from gcvln.agent.rooms import ROOM_PRIOR, is_entry, is_passage, marker_weights, room_key
from gcvln.config import AgentConfig
from gcvln.geometry.outline import Outline
from gcvln.graph.library import XY
from gcvln.instruction.graph import Relation
from gcvln.mapping.occupancy import OccupancyGrid
from gcvln.solver.objects import ObjectCandidate

_DOOR_WORDS = ("door",)
# An object's centre on no region (against a wall, in a doorway) counts in the nearest region
# within this (wider than Segmentation.label_at's 0.5 m).
OBJECT_SNAP_M = 0.8


class RoomLocator:
    """Rooms on a map view's grid and objects; the segmentation is computed once per map
    version. `matches(word, label)`: the label matcher."""

    def __init__(self, config: AgentConfig, matches: Callable[[str, str], bool]) -> None:
        self.config = config
        self.matches = matches
        self._cache: tuple[tuple[int, int, bool, tuple[XY, ...]], Segmentation] | None = None
        # (segmentation, the objects' labels and places, their scores)
        self._scores_of: tuple[Segmentation, tuple[tuple[str, XY], ...],
                               dict[int, dict[str, float]]] | None = None  # fmt: skip

    def segmentation(
        self,
        grid: OccupancyGrid,
        objects: Sequence[ObjectCandidate],
        known: bool = False,
        stood_xy: Sequence[XY] = (),
    ) -> Segmentation:
        """The map's regions. known: a fully known map, whose free space runs round the
        building to the map's edge (regions touching the edge are that outside, not rooms).
        stood_xy: where the robot has stood; the unknown floor within rooms.stood_free_m of
        those places (below the camera's view) counts as free, so the room the robot stands
        in is a region around it."""
        key = (grid.version, len(objects), known, tuple(stood_xy))
        if self._cache is not None and self._cache[0] == key:
            return self._cache[1]
        occupied = grid.occupied
        furniture = _outline_cells(grid, [o for o in objects if not is_door(o.label)])
        walls = occupied & ~furniture
        free = grid.free | (occupied & furniture)
        if stood_xy and not known and self.config.rooms.stood_free_m > 0.0:
            free |= grid.unknown & _discs(grid, stood_xy, self.config.rooms.stood_free_m)
        seg = segment_rooms(
            grid.frame, free, walls, self.config.rooms.door_max_width_m, drop_edge=known
        )
        self._cache = (key, seg)
        return seg

    def regions_named(
        self,
        name: str,
        seg: Segmentation,
        objects: Sequence[ObjectCandidate],
        dominant_only: bool = False,
    ) -> list[Region]:
        """The regions that may be room `name`, best first: those whose markers say `name`
        more than any other room type, then (unless dominant_only) the others with a marker
        of it. A passage: the regions no marker of any room type stands in, narrowest first;
        a foyer (rooms.entry_rooms_by_shape): the regions whose markers weigh less than 1 (a
        shared defining marker, as a dining room's table, weighs 0.5), room-shaped before
        narrow and long, the least marked first."""
        table = self._scores(seg, objects)
        if is_entry(name) and self.config.rooms.entry_rooms_by_shape:
            # A foyer may hold a chair or a plant: regions whose markers weigh less than 1,
            # room-shaped before narrow ones, the least marked first.
            def weight(r: Region) -> float:
                return max(table.get(r.label, {}).values(), default=0.0)

            weak = [r for r in seg.regions if weight(r) < 1.0 - 1e-9]
            return sorted(
                weak, key=lambda r: (self._passage_shaped(r), weight(r), r.width_m, r.label)
            )
        if is_passage(name):
            free = [r for r in seg.regions if not table.get(r.label)]
            long = [r for r in seg.regions if self._passage_shaped(r) and r not in free]
            return sorted(free, key=lambda r: (r.width_m, r.label)) + sorted(
                long, key=lambda r: (r.width_m, r.label)
            )
        key = room_key(name)
        if key is None:
            return []

        def rank(r: Region) -> tuple[bool, float, int]:
            scores = table.get(r.label, {})
            own = scores.get(key, 0.0)
            best = max(scores.values(), default=0.0)
            return (own < best - 1e-9, -own, r.label)

        found = [r for r in seg.regions if table.get(r.label, {}).get(key, 0.0) > 0.0]
        found.sort(key=rank)
        if dominant_only:
            found = [r for r in found if not rank(r)[0]]
        return found

    def named_otherwise(
        self, name: str, label: int, seg: Segmentation, objects: Sequence[ObjectCandidate]
    ) -> bool:
        """True when region `label` is, by its markers, another room type than `name`: some
        type's markers there weigh at least 1 (a defining marker no other type lists, such as a
        toilet or a bed, or three secondary ones) and more than `name`'s own."""
        key = room_key(name)
        scores = self._scores(seg, objects).get(label, {})
        if key is None or not scores:
            return False
        best = max(scores.values())
        return best >= 1.0 - 1e-9 and scores.get(key, 0.0) < best - 1e-9

    def marked(self, label: int, seg: Segmentation, objects: Sequence[ObjectCandidate]) -> bool:
        """True when a marker of some room type stands in region `label`."""
        return bool(self._scores(seg, objects).get(label))

    def _passage_shaped(self, r: Region) -> bool:
        """Narrow and long: at most passage_max_width_m wide and passage_min_elongation times
        as long as wide (its area over its width squared)."""
        cfg = self.config.rooms
        return r.width_m <= cfg.passage_max_width_m and (
            r.area_m2 >= cfg.passage_min_elongation * r.width_m**2
        )

    def _scores(
        self, seg: Segmentation, objects: Sequence[ObjectCandidate]
    ) -> dict[int, dict[str, float]]:
        """region -> room type -> how strongly the markers standing in it say that type (each
        object label counted once per region and type, weighed by
        gcvln.agent.rooms.marker_weights). Computed once per segmentation and objects."""
        placed = tuple((o.label, o.xy) for o in objects)
        cached = self._scores_of
        if cached is not None and cached[0] is seg and cached[1] == placed:
            return cached[2]
        secondary = self.config.rooms.secondary_marker_weight
        defining = self.config.rooms.defining_marker_weight
        weights = {
            room_type: marker_weights(room_type, secondary, defining) for room_type in ROOM_PRIOR
        }
        out: dict[int, dict[str, float]] = {}
        seen: set[tuple[int, str, str]] = set()
        for o in objects:
            label = 0
            for room_type, marks in weights.items():
                hit = [marks[m] for m in marks if self.matches(m, o.label)]
                if not hit:
                    continue
                if label == 0:
                    label = seg.label_at(o.xy, snap_m=OBJECT_SNAP_M)
                    if label == 0:
                        break
                if (label, room_type, o.label) in seen:
                    continue
                seen.add((label, room_type, o.label))
                scores = out.setdefault(label, {})
                scores[room_type] = scores.get(room_type, 0.0) + max(hit)
        self._scores_of = (seg, placed, out)
        return out

    def inside(
        self, name: str, xy: XY, seg: Segmentation, objects: Sequence[ObjectCandidate]
    ) -> bool:
        """True when xy stands in a region that is room `name` by its markers."""
        label = seg.label_at(xy)
        if label == 0:
            return False
        if is_passage(name):
            region = seg.region(label)
            table = self._scores(seg, objects)
            return region is not None and (not table.get(label) or self._passage_shaped(region))
        return any(
            r.label == label for r in self.regions_named(name, seg, objects, dominant_only=True)
        )

    def waypoint_term(
        self,
        seg: Segmentation,
        room_xy: XY,
        origin_xy: XY,
        relation: Relation,
        name: str = "",
        leaving: bool = False,
    ) -> tuple[RegionBandTerm | None, str]:
        """Where a stage that starts at origin_xy and names the room solved at room_xy may end,
        and how: "enter", "leave", "stay" or "along" (a passage one stands in: no term, the
        stage's direction leads); no term either when room_xy is on no region. leaving: the
        words say the stage goes out of the room ("exit the hall"), a passage too."""
        cfg = self.config.rooms
        label = seg.label_at(room_xy)
        if label == 0 and leaving:
            # The room one leaves is not a region yet (a small room seen in pieces): the
            # stage ends just inside the region nearest to where it starts, past its doorway.
            near = seg.label_at(origin_xy, snap_m=cfg.leave_max_m)
            if near == 0:
                return None, "stay"
            return region_band(seg, near, cfg.object_room_depth_m, cfg.leave_max_m), "leave"
        if label == 0:
            return None, "stay"
        if label != seg.label_at(origin_xy):
            return region_band(seg, label, cfg.enter_depth_m, np.inf), "enter"
        if leaving:
            return region_band(seg, label, -cfg.leave_max_m, -cfg.leave_min_m), "leave"
        if is_passage(name):
            # "Down the hall": the stage's direction leads; with rooms.along_stays_out, it
            # does not end inside another region (a room off the hall).
            if not cfg.along_stays_out:
                return None, "along"
            return outside_other_regions(seg, label, cfg.along_depth_m), "along"
        if relation is Relation.THROUGH:
            return region_band(seg, label, -cfg.leave_max_m, -cfg.leave_min_m), "leave"
        return region_band(seg, label, 0.3, np.inf), "stay"


def _discs(grid: OccupancyGrid, centres_xy: Sequence[XY], radius_m: float) -> np.ndarray:
    """The grid's cells within radius_m of any of the centres."""
    frame = grid.frame
    out = np.zeros(frame.shape, dtype=bool)
    k = int(np.ceil(radius_m / frame.cell_m))
    offsets = np.arange(-k, k + 1)
    disc = offsets[:, None] ** 2 + offsets[None, :] ** 2 <= (radius_m / frame.cell_m) ** 2
    for xy in centres_xy:
        r, c = (int(v) for v in frame.to_cell(np.asarray([xy], dtype=float))[0])
        r0, r1 = max(r - k, 0), min(r + k + 1, frame.shape[0])
        c0, c1 = max(c - k, 0), min(c + k + 1, frame.shape[1])
        if r0 >= r1 or c0 >= c1:
            continue
        out[r0:r1, c0:c1] |= disc[r0 - (r - k) : r1 - (r - k), c0 - (c - k) : c1 - (c - k)]
    return out


def is_door(label: str) -> bool:
    """Whether a label or an instruction's name is a door ("door", "doorway", "front door")."""
    return any(w in label.lower() for w in _DOOR_WORDS)


def _outline_cells(grid: OccupancyGrid, objects: Sequence[ObjectCandidate]) -> np.ndarray:
    """The cells under the objects' outlines (a cell's width beyond them)."""
    frame = grid.frame
    out = np.zeros(frame.shape, dtype=bool)
    pad = 1.5 * frame.cell_m
    for o in objects:
        outline: Outline | None = o.outline
        if outline is None:
            continue
        reach = float(np.hypot(*outline.half_size_m)) + pad
        lo = frame.to_cell(np.asarray([[outline.centre[0] - reach, outline.centre[1] - reach]]))[0]
        hi = frame.to_cell(np.asarray([[outline.centre[0] + reach, outline.centre[1] + reach]]))[0]
        r0, c0 = max(int(lo[0]), 0), max(int(lo[1]), 0)
        r1, c1 = min(int(hi[0]) + 1, frame.shape[0]), min(int(hi[1]) + 1, frame.shape[1])
        if r0 >= r1 or c0 >= c1:
            continue
        rows, cols = np.mgrid[r0:r1, c0:c1]
        pts = frame.to_xy(np.stack([rows.ravel(), cols.ravel()], axis=-1))
        near = outline.rectangle_distance(pts) <= pad
        out[r0:r1, c0:c1] |= near.reshape(rows.shape)
    return out
