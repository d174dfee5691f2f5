"""Rooms as graph nodes: where a named room is, inferred from the objects seen in it.

method.md section 3: a documented prior of the objects that mark a room type, with the other
names of each type. With config rooms.segments the agent finds rooms as regions of its map
(gcvln.agent.room_segments) and names a region by the markers in it; a passage (hall,
corridor, foyer ...) is a region no marker names. Without it a room is the centre of its
marker objects, and one the prior does not know is relaxed to type 4. Map frame (odom for the
agent), metres.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from gcvln.solver.objects import ObjectCandidate

# The objects that mark a room type (common knowledge of homes and offices, as an LLM would
# list them). Only words a detector reports as a class of its own: a wardrobe is seen as a
# cabinet, which stands in any room, so it marks none.
ROOM_PRIOR: dict[str, tuple[str, ...]] = {
    "kitchen": ("refrigerator", "stove", "oven", "counter", "sink", "microwave"),
    "bedroom": ("bed", "nightstand"),
    "bathroom": ("toilet", "bathtub", "shower", "sink"),
    "living room": ("sofa", "tv", "armchair", "fireplace"),
    "dining room": ("table", "chair"),
    "office": ("desk", "bookshelf", "computer"),
    "meeting room": ("table", "chair", "whiteboard", "projector"),
    "laundry room": ("washing machine", "dryer"),
}

# Other names of those room types (lower case; matched whole, or as the name's last words).
ROOM_SYNONYMS: dict[str, str] = {
    "kitchenette": "kitchen",
    "bed room": "bedroom",
    "guest room": "bedroom",
    "guest bedroom": "bedroom",
    "master bedroom": "bedroom",
    "nursery": "bedroom",
    "bath room": "bathroom",
    "restroom": "bathroom",
    "rest room": "bathroom",
    "washroom": "bathroom",
    "lavatory": "bathroom",
    "toilet": "bathroom",
    "wc": "bathroom",
    "shower room": "bathroom",
    "en suite": "bathroom",
    "ensuite": "bathroom",
    "powder room": "bathroom",
    "sitting room": "living room",
    "lounge": "living room",
    "family room": "living room",
    "tv room": "living room",
    "den": "living room",
    "front room": "living room",
    "drawing room": "living room",
    "living area": "living room",
    "living": "living room",
    "openplan": "living room",
    "openplan room": "living room",
    "openplan area": "living room",
    "openplan living area": "living room",
    "dining area": "dining room",
    "study": "office",
    "home office": "office",
    "workroom": "office",
    "work room": "office",
    "conference room": "meeting room",
    "boardroom": "meeting room",
    "board room": "meeting room",
    "utility room": "laundry room",
    "laundry": "laundry room",
}

# Spaces one passes through, which no object marks: located by their shape on the map
# (gcvln.agent.room_segments), not by a prior of objects.
PASSAGE_ROOMS: tuple[str, ...] = (
    "hall", "hallway", "corridor", "foyer", "lobby", "entrance hall", "entrance", "entryway",
    "entry", "landing", "passage", "passageway", "vestibule", "reception", "reception area",
    "atrium", "hall way",
)  # fmt: skip


def _words(name: str) -> str:
    text = name.lower().replace("open-plan", "openplan").replace("open plan", "openplan")
    words = [w for w in text.replace("_", " ").replace("-", " ").split()
             if w not in ("the", "a", "an")]  # fmt: skip
    return " ".join(words)


def room_key(name: str) -> str | None:
    """The prior's key for a room name ("the Kitchen" -> "kitchen", "sitting room" ->
    "living room"), None when unknown (a passage room included)."""
    text = _words(name)
    if text in ROOM_PRIOR:
        return text
    if text in ROOM_SYNONYMS:
        return ROOM_SYNONYMS[text]
    names = sorted([*ROOM_PRIOR, *ROOM_SYNONYMS], key=len, reverse=True)
    for key in names:
        if text.endswith(" " + key):
            return ROOM_SYNONYMS.get(key, key)
    return None


# The passages one enters a building by: a room, not a corridor, in most floor plans, which
# may hold a chair or a cabinet (a marker of no room type but as a second thought).
ENTRY_ROOMS: tuple[str, ...] = (
    "foyer", "lobby", "entrance hall", "entrance", "entryway", "entry", "vestibule",
    "reception", "reception area", "atrium",
)  # fmt: skip


def _ends_in_one_of(name: str, kinds: tuple[str, ...]) -> bool:
    """Whether the name is one of `kinds` or ends in one ("the long hallway")."""
    text = _words(name)
    return any(text == p or text.endswith(" " + p) for p in kinds)


def is_entry(name: str) -> bool:
    """A foyer, lobby, entrance hall ...: a passage shaped like a room (see ENTRY_ROOMS)."""
    return is_passage(name) and _ends_in_one_of(name, ENTRY_ROOMS)


def is_passage(name: str) -> bool:
    """A hall, corridor, foyer ...: a space no object marks (see PASSAGE_ROOMS)."""
    return room_key(name) is None and _ends_in_one_of(name, PASSAGE_ROOMS)


def room_markers(name: str) -> tuple[str, ...]:
    key = room_key(name)
    return ROOM_PRIOR[key] if key is not None else ()


def marker_weights(name: str, secondary: float = 1.0, defining: float = 1.0) -> dict[str, float]:
    """Each marker of the room's type with how much it tells: 1 over the number of room types
    that list it (a toilet says bathroom, a sink says kitchen or bathroom), times `secondary`
    for all but the type's first, defining marker (a bed says bedroom more than an armchair
    says living room), and times `defining` for a defining marker no other type lists (a bed
    beside a TV and an armchair is still a bedroom)."""
    markers = room_markers(name)
    out = {}
    for i, m in enumerate(markers):
        listed = sum(1 for ms in ROOM_PRIOR.values() if m in ms)
        if i > 0:
            out[m] = secondary / listed
        else:
            out[m] = (defining if listed == 1 else 1.0) / listed
    return out


@dataclass(frozen=True)
class RoomExtent:
    """Where a room is: the centre of its marker objects, and their bounding box grown by the
    margin (x0, x1, y0, y1)."""

    centre_xy: tuple[float, float]
    box: tuple[float, float, float, float]

    def contains(self, xy: tuple[float, float]) -> bool:
        x0, x1, y0, y1 = self.box
        return x0 <= xy[0] <= x1 and y0 <= xy[1] <= y1


def room_region(
    name: str,
    objects: Sequence[ObjectCandidate],
    matches: Callable[[str, str], bool],
    margin_m: float,
) -> RoomExtent | None:
    """The extent of the room from its marker objects among `objects` (their centres; the box
    grown by margin_m, config.rooms.margin_m), or None when none is on the map yet."""
    markers = room_markers(name)
    found = [o for o in objects if any(matches(m, o.label) for m in markers)]
    if not found:
        return None
    pts = np.asarray([o.xy for o in found], dtype=float).reshape(-1, 2)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    centre = (float(pts[:, 0].mean()), float(pts[:, 1].mean()))
    box = (
        float(lo[0] - margin_m),
        float(hi[0] + margin_m),
        float(lo[1] - margin_m),
        float(hi[1] + margin_m),
    )
    return RoomExtent(centre, box)
