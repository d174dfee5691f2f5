"""An object's own front (or a bed's foot) read off the map, and the term that keeps a stop on it.

Map frame, metres. Furniture stands with its back to a wall: a face of the object's outline
with an obstacle just beyond it (within `wall_gap_m`, not the object itself) is its back, and
the front is the opposite face, provided one can stand there. Of several faces against walls
(an object in a corner) the longest is the back: a cabinet, a sofa or a TV is backed by its
long side. A bed's foot is the end of its long axis away from the end against a wall. When no
face is against a wall the side is unknown and the stop stays a plain near.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from gcvln.geometry.grid import GridFrame
from gcvln.geometry.outline import Outline
from gcvln.graph.library import BoundConstraint, ConstraintType, EdgeRole
from gcvln.graph.terms import Box
from gcvln.instruction.graph import ObjectSide
from gcvln.types import FloatArray

XY = tuple[float, float]

WALL_GAP_M = 0.3  # a face with an obstacle this close beyond it stands against a wall
STAND_ROOM_M = 0.6  # the front needs this much free or unseen room beyond it
STRIP_MARGIN_M = 0.2  # the stop may stand this far past either end of the face
_PROBE_STEP_M = 0.05


@dataclass(frozen=True)
class Face:
    """One face of an outline: its outward unit normal, its centre and its half-length (m)."""

    normal: XY
    centre: XY
    half_length_m: float

    def points(self, along_m: FloatArray, out_m: FloatArray) -> FloatArray:
        """(N, 2) map-frame points `along_m` along the face from its centre (to the left of
        the normal) and `out_m` out beyond its line (arrays of one shape, flattened)."""
        a, d = np.ravel(along_m), np.ravel(out_m)
        tx, ty = -self.normal[1], self.normal[0]
        return np.stack([
            self.centre[0] + tx * a + self.normal[0] * d,
            self.centre[1] + ty * a + self.normal[1] * d,
        ], 1)  # fmt: skip


def faces(outline: Outline) -> list[Face]:
    """The four faces of the outline's rectangle."""
    c, s = math.cos(outline.yaw_rad), math.sin(outline.yaw_rad)
    hx, hy = outline.half_size_m
    out = []
    for ax, ay, depth, half in ((c, s, hx, hy), (-s, c, hy, hx)):
        for sign in (1.0, -1.0):
            n = (sign * ax, sign * ay)
            centre = (outline.centre[0] + n[0] * depth, outline.centre[1] + n[1] * depth)
            out.append(Face(n, centre, half))
    return out


def gap_beyond(
    face: Face,
    outline: Outline,
    frame: GridFrame,
    occupied: npt.NDArray[np.bool_],
    unknown: npt.NDArray[np.bool_],
    reach_m: float,
) -> float | None:
    """Free distance beyond the face (m, the median over three lines across it) to the first
    obstacle cell that is not the object's own; reach_m when none is met; None when most lines
    run into unseen space first (nothing is known of what stands there)."""
    steps = np.arange(_PROBE_STEP_M, reach_m + 1e-9, _PROBE_STEP_M)
    gaps: list[float] = []
    for offset in (-0.5 * face.half_length_m, 0.0, 0.5 * face.half_length_m):
        pts = face.points(np.full_like(steps, offset), steps)
        own = _own(outline, frame, pts)
        occ = frame.sample(occupied, pts, False) & ~own
        unseen = frame.sample(unknown, pts, True) & ~own
        hit = int(np.argmax(occ)) if occ.any() else None
        blind = int(np.argmax(unseen)) if unseen.any() else None
        if blind is not None and (hit is None or blind < hit):
            continue
        gaps.append(float(steps[hit]) if hit is not None else reach_m)
    if len(gaps) < 2:
        return None
    return float(np.median(gaps))


def _own(outline: Outline, frame: GridFrame, pts: FloatArray) -> npt.NDArray[np.bool_]:
    """Points on the object itself (within a map cell of its outline): its own cells."""
    return np.asarray(outline.rectangle_distance(pts) <= frame.cell_m, dtype=bool)


def wall_continues(
    face: Face,
    outline: Outline,
    frame: GridFrame,
    occupied: npt.NDArray[np.bool_],
    band_m: float,
    past_m: float = 0.5,
) -> bool:
    """Whether obstacle cells run on past either end of the face, within band_m beyond its
    line (a wall the object stands against; its outline, fitted from detections, may reach
    into the wall, so that the space straight behind the face is unseen)."""
    along = np.arange(face.half_length_m + 0.1, face.half_length_m + past_m + 1e-9, 0.05)
    out_m = np.arange(-0.1, band_m + 1e-9, 0.05)
    for sign in (1.0, -1.0):
        a, d = np.meshgrid(sign * along, out_m)
        pts = face.points(a, d)
        hits = frame.sample(occupied, pts, False) & ~_own(outline, frame, pts)
        if hits.reshape(a.shape).any(axis=0).mean() >= 0.6:
            return True
    return False


def side_face(
    outline: Outline,
    side: ObjectSide,
    frame: GridFrame,
    occupied: npt.NDArray[np.bool_],
    unknown: npt.NDArray[np.bool_],
    wall_gap_m: float = WALL_GAP_M,
    stand_room_m: float = STAND_ROOM_M,
) -> Face | None:
    """The face a stop at the object's `side` stands before, or None when the map does not
    tell (no face against a wall, or no room before the opposite one)."""
    all_faces = faces(outline)
    long_first = outline.half_size_m[0] >= outline.half_size_m[1]
    # A bed's foot is across its long axis: only the two ends count.
    candidates = range(4) if side is ObjectSide.FRONT else ((0, 1) if long_first else (2, 3))
    backs = []
    for i in candidates:
        face = all_faces[i]
        gap = gap_beyond(face, outline, frame, occupied, unknown, wall_gap_m + 0.05)
        if gap is None and wall_continues(face, outline, frame, occupied, wall_gap_m):
            gap = wall_gap_m  # unseen behind it, and a wall runs on past its ends
        if gap is not None and gap <= wall_gap_m:
            backs.append((-face.half_length_m, gap, i))
    if not backs:
        return None
    back = min(backs)[2]
    front = back ^ 1  # faces come in opposite pairs: 0-1, 2-3
    room = gap_beyond(all_faces[front], outline, frame, occupied, unknown, stand_room_m)
    if room is not None and room < stand_room_m:
        return None
    return all_faces[front]


@dataclass(frozen=True)
class BeyondFaceTerm:
    """A feasibility term (gcvln.graph.terms.Term): v stands in the strip before the face, out
    along its normal and at most half_width_m to either side of its centre line; 0 there, the
    shortfall (negative, m) elsewhere."""

    centre: XY
    normal: XY
    half_width_m: float
    kind: str = "object_side"

    def evaluate(self, points: npt.ArrayLike) -> FloatArray:
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        dx, dy = p[:, 0] - self.centre[0], p[:, 1] - self.centre[1]
        along = dx * self.normal[0] + dy * self.normal[1]
        across = np.abs(-dx * self.normal[1] + dy * self.normal[0])
        return np.asarray(np.minimum(0.0, np.minimum(along, self.half_width_m - across)))

    def gradient(self, point: npt.ArrayLike) -> FloatArray:
        return np.zeros(2)  # piecewise linear feasibility: the raster solver needs none

    def bounds(self) -> Box | None:
        return None

    def slack(self, points: npt.ArrayLike, radius_m: float) -> FloatArray:
        return np.full(np.asarray(points).reshape(-1, 2).shape[0], radius_m)


def add_side_terms(
    constraints: Sequence[BoundConstraint],
    outlines: Mapping[str, Outline],
    frame: GridFrame,
    occupied: npt.NDArray[np.bool_],
    unknown: npt.NDArray[np.bool_],
) -> tuple[BoundConstraint, ...]:
    """The waypoint's constraints with a BeyondFaceTerm on each near constraint whose object's
    side is named ("in front of the TV") and readable from the map; others unchanged."""
    out = []
    for c in constraints:
        spec = c.spec
        target = spec.parents[0] if spec.parents else None
        outline = outlines.get(target) if target is not None else None
        if (
            spec.side is None
            or spec.ctype is not ConstraintType.DISTANCE
            or spec.role is not EdgeRole.OBJECT
            or outline is None
            or not c.terms
        ):
            out.append(c)
            continue
        face = side_face(outline, spec.side, frame, occupied, unknown)
        if face is None:
            out.append(c)
            continue
        strip = BeyondFaceTerm(face.centre, face.normal, face.half_length_m + STRIP_MARGIN_M)
        out.append(BoundConstraint(spec, (*c.terms, strip)))
    return tuple(out)


__all__ = [
    "BeyondFaceTerm",
    "Face",
    "add_side_terms",
    "faces",
    "gap_beyond",
    "side_face",
    "wall_continues",
]
