"""Rooms as graph nodes: where a named room is, inferred from the objects seen in it.

method.md section 3: a small documented prior of the objects that mark a room. A room with a
prior is solved as the centre of its marker objects on the map; a room the prior does not know
(hall, corridor, dining room ...) can never be seen by a detector and is relaxed to type 4 by
the agent, with a logged warning. Odom frame, metres.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from gcvln.mapping.objects import ObjectInstance

ROOM_PRIOR: dict[str, tuple[str, ...]] = {
    "kitchen": ("refrigerator", "sink", "counter"),
    "bedroom": ("bed",),
    "bathroom": ("toilet", "bathtub", "sink"),
    "living room": ("sofa", "tv"),
    "office": ("desk", "bookshelf"),
}

# A room's extent is its marker objects' bounding box grown by this much (m; about half a room,
# markers stand along its walls): the robot standing
# inside it is already "in" the room.
ROOM_MARGIN_M = 2.5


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


def room_region(
    name: str,
    instances: Sequence[ObjectInstance],
    matches: Callable[[str, str], bool],
) -> tuple[tuple[float, float], tuple[float, float, float, float]] | None:
    """(centre, box x0, x1, y0, y1 grown by ROOM_MARGIN_M) of the room's marker objects seen,
    or None when none is on the map yet."""
    markers = room_markers(name)
    found = [i for i in instances if any(matches(m, i.label) for m in markers)]
    if not found:
        return None
    pts = np.stack([i.footprint_centre_xy for i in found])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    centre = (float(pts[:, 0].mean()), float(pts[:, 1].mean()))
    box = (
        float(lo[0] - ROOM_MARGIN_M),
        float(hi[0] + ROOM_MARGIN_M),
        float(lo[1] - ROOM_MARGIN_M),
        float(hi[1] + ROOM_MARGIN_M),
    )
    return centre, box
