"""Rooms as graph nodes: where a named room is, inferred from the objects seen in it.

method.md section 3: a small documented prior of the objects that mark a room. A room with a
prior is solved as the centre of its marker objects on the map; a room the prior does not know
(hall, corridor, dining room ...) can never be seen by a detector and is relaxed to type 4 by
the agent, with a logged warning. Map frame (odom for the agent), metres.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from gcvln.solver.objects import ObjectCandidate

ROOM_PRIOR: dict[str, tuple[str, ...]] = {
    "kitchen": ("refrigerator", "sink", "counter"),
    "bedroom": ("bed",),
    "bathroom": ("toilet", "bathtub", "sink"),
    "living room": ("sofa", "tv"),
    "office": ("desk", "bookshelf"),
}


def room_key(name: str) -> str | None:
    """The prior's key for a room name ("the Kitchen" -> "kitchen"), None when unknown."""
    words = [w for w in name.lower().replace("_", " ").split() if w not in ("the", "a", "an")]
    text = " ".join(words)
    if text in ROOM_PRIOR:
        return text
    for key in ROOM_PRIOR:
        if text.endswith(key):
            return key
    return None


def room_markers(name: str) -> tuple[str, ...]:
    key = room_key(name)
    return ROOM_PRIOR[key] if key is not None else ()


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
