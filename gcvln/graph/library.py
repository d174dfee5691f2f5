"""The constraint library: the paper's six constraint types, symbolic and bound to coordinates.

A `Constraint` is one entry of the graph constraint K: a type, the child node it restricts,
its parent nodes and its numeric parameters (angles in degrees relative to the stage's
reference heading, distances in metres). `Constraint.bind(coords, reference_heading_rad)`
turns it into a `BoundConstraint` of sub-constraint terms once its parents' map-frame
coordinates are known. Each type's geometry is one entry of `TYPE_BUILDERS`.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import numpy.typing as npt

from gcvln.errors import GcvlnError
from gcvln.graph.terms import (
    AngleTerm,
    Box,
    DistanceTerm,
    HalfPlaneTerm,
    Outline,
    Term,
    UpperDistanceTerm,
)
from gcvln.instruction.graph import ObjectSide, Relation
from gcvln.types import FloatArray

XY = tuple[float, float]


class ConstraintType(enum.IntEnum):
    """The six types of the paper's constraint library (figure 3)."""

    ANGLE = 1  # v given u: angle ("turn left and walk")
    ANGLE_DISTANCE = 2  # v given u: angle + distance ("move forward 3 meters")
    THROUGH = 3  # v given u1 (waypoint), u2 (object): angle + distance around u2
    ANY = 4  # v given u: none, the weakest (any reachable point)
    DISTANCE = 5  # v given u: distance ("stop near the sofa")
    BETWEEN = 6  # v given u1 (waypoint), u2, u3 (objects): angle + distance around u1

    @property
    def is_unary(self) -> bool:
        return self in _UNARY

    @property
    def is_multi(self) -> bool:
        return not self.is_unary


_UNARY = frozenset(
    {
        ConstraintType.ANGLE,
        ConstraintType.ANGLE_DISTANCE,
        ConstraintType.ANY,
        ConstraintType.DISTANCE,
    }
)


class EdgeRole(str, enum.Enum):
    """What an edge of G connects: w_{t-1}->w_t, w_{t-1}->o_tj, or o_tj->w_t."""

    WAYPOINT = "waypoint"
    SEARCH = "search"
    OBJECT = "object"


@dataclass(frozen=True)
class Constraint:
    """c(child | parents): one constraint of K, before its parents' coordinates are known.

    heading_offset_deg: angle baseline relative to the stage's reference heading (types 1, 2
    and the pass half-plane); None when the type takes phi from geometry (3, 6) or has none.
    distance_m: the distance baseline d; for type 6 the extra beyond the farther object
    (project choice, method.md), since d there follows from the objects' positions.
    from_outline: type 5 measures its distance from the object's outline when one is given to
    `bind` (project choice for near and pass), else from its centre.
    in_gap: type 6 of the last stage ("wait between the bed and the wardrobe"): the waypoint
    stands in the gap, near its middle, rather than just beyond it (project choice).
    side: the object's own side a near stop is at ("in front of the TV"); the agent places
    it from the map (gcvln.solver.object_side); the library's terms do not use it.
    """

    ctype: ConstraintType
    child: str
    parents: tuple[str, ...]
    stage: int
    role: EdgeRole
    relation: Relation | None = None
    heading_offset_deg: float | None = None
    angle_tolerance_deg: float = 45.0
    distance_m: float = 1.5
    distance_tolerance_m: float = 1.5
    halfplane: bool = False
    relaxed: bool = False
    replaced_from: ConstraintType | None = None
    from_outline: bool = False
    in_gap: bool = False
    side: ObjectSide | None = None

    @property
    def edges(self) -> tuple[tuple[str, str], ...]:
        """The edges of G this constraint stands for (type 3 and 6: the object edges only)."""
        if self.ctype in (ConstraintType.THROUGH, ConstraintType.BETWEEN) or (
            self.replaced_from in (ConstraintType.THROUGH, ConstraintType.BETWEEN)
        ):
            return tuple((p, self.child) for p in self.parents[1:])
        return ((self.parents[0], self.child),)

    def with_type(self, ctype: ConstraintType) -> Constraint:
        """The same edge(s) under another type (the ablations' replacement by type 4)."""
        return replace(self, ctype=ctype, replaced_from=self.replaced_from or self.ctype)

    def bind(
        self,
        coords: Mapping[str, XY],
        reference_heading_rad: float,
        outlines: Mapping[str, Outline] | None = None,
    ) -> BoundConstraint:
        """Numeric terms once every parent's (x, y) is in `coords` (map frame, metres);
        `outlines`: the footprints of object parents that have one."""
        missing = [p for p in self.parents if p not in coords]
        if missing:
            raise GcvlnError(
                f"constraint on {self.child}: parents {', '.join(missing)} are not solved yet"
            )
        points = [(float(coords[p][0]), float(coords[p][1])) for p in self.parents]
        shapes = [(outlines or {}).get(p) if self.from_outline else None for p in self.parents]
        terms = TYPE_BUILDERS[self.ctype](self, points, reference_heading_rad, shapes)
        if self.relaxed:
            terms = _relax(terms)
        return BoundConstraint(self, tuple(terms))

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "type": int(self.ctype),
            "child": self.child,
            "parents": list(self.parents),
            "stage": self.stage,
            "role": self.role.value,
        }
        if self.relation is not None:
            out["relation"] = self.relation.value
        if self.replaced_from is not None:
            out["replaced_from"] = int(self.replaced_from)
        if self.relaxed:
            out["relaxed"] = True
        if self.side is not None:
            out["side"] = self.side.value
        return out


@dataclass(frozen=True)
class BoundConstraint:
    """A constraint with numeric terms: sum(c) and min(c) over the terms present.

    A constraint without terms (type 4) has sum 0 and min 0: satisfied everywhere.
    """

    spec: Constraint
    terms: tuple[Term, ...]

    def values(self, points: npt.ArrayLike) -> FloatArray:
        """Every term at every point: shape (N, number of terms)."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        if not self.terms:
            return np.zeros((p.shape[0], 0))
        return np.stack([t.evaluate(p) for t in self.terms], axis=1)

    def sum(self, points: npt.ArrayLike) -> FloatArray:
        return np.asarray(self.values(points).sum(axis=1), dtype=float)

    def min(self, points: npt.ArrayLike) -> FloatArray:
        v = self.values(points)
        if v.shape[1] == 0:
            return np.zeros(v.shape[0])
        return np.asarray(v.min(axis=1), dtype=float)

    def satisfied(self, points: npt.ArrayLike) -> npt.NDArray[np.bool_]:
        """(N,) min(c) >= 0, each term evaluated only where the earlier ones hold (a costly
        term such as line of sight comes last and sees few points)."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        ok = np.ones(p.shape[0], dtype=bool)
        for term in self.terms:
            idx = np.flatnonzero(ok)
            if idx.size == 0:
                break
            ok[idx] = term.evaluate(p[idx]) >= 0.0
        return ok

    def bounds(self) -> Box | None:
        """A box holding the satisfied set (intersection of the terms' boxes), or None."""
        box: Box | None = None
        for term in self.terms:
            b = term.bounds()
            if b is None:
                continue
            box = b if box is None else intersect_boxes(box, b)
        return box


def intersect_boxes(a: Box, b: Box) -> Box:
    return (max(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), min(a[3], b[3]))


Shapes = list[Outline | None]
"""Per parent of a constraint: its outline, or None (a point)."""


def _heading(spec: Constraint, reference_heading_rad: float) -> float:
    offset = spec.heading_offset_deg or 0.0
    return reference_heading_rad + math.radians(offset)


def _angle_of(vec: npt.ArrayLike) -> float:
    x, y = np.asarray(vec, dtype=float)
    return math.atan2(y, x)


def _type1(spec: Constraint, pts: list[XY], ref: float, _: Shapes) -> list[Term]:
    return [AngleTerm(pts[0], _heading(spec, ref), math.radians(spec.angle_tolerance_deg))]


def _type2(spec: Constraint, pts: list[XY], ref: float, _: Shapes) -> list[Term]:
    return [
        AngleTerm(pts[0], _heading(spec, ref), math.radians(spec.angle_tolerance_deg)),
        DistanceTerm(pts[0], spec.distance_m, spec.distance_tolerance_m),
    ]


def _type3(spec: Constraint, pts: list[XY], ref: float, _: Shapes) -> list[Term]:
    u1, u2 = np.asarray(pts[0]), np.asarray(pts[1])
    # phi from u1 to u2: continue through the object; degenerate (u1 on u2): stage heading.
    phi = _angle_of(u2 - u1) if np.hypot(*(u2 - u1)) > 1e-9 else _heading(spec, ref)
    return [
        AngleTerm(pts[1], phi, math.radians(spec.angle_tolerance_deg)),
        DistanceTerm(pts[1], spec.distance_m, spec.distance_tolerance_m),
    ]


def _type4(spec: Constraint, pts: list[XY], ref: float, _: Shapes) -> list[Term]:
    return []


def _type5(spec: Constraint, pts: list[XY], ref: float, shapes: Shapes) -> list[Term]:
    outline = shapes[0] if shapes else None
    terms: list[Term] = [
        DistanceTerm(pts[0], spec.distance_m, spec.distance_tolerance_m, outline=outline)
    ]
    if spec.halfplane:
        if spec.heading_offset_deg is not None or len(pts) < 2 or spec.stage >= 2:
            # Unknown direction after stage 1: "beyond" along the direction of travel (the
            # previous displacement's heading, which `ref` is), not from the stage's start
            # through the object (that points sideways when the stage starts beside it).
            phi = _heading(spec, ref)
        else:
            # Stage 1 with no direction: "beyond" means away from the start.
            phi = _angle_of(np.asarray(pts[0]) - np.asarray(pts[1]))
        terms.append(HalfPlaneTerm(pts[0], phi))
    return terms


def _type6(spec: Constraint, pts: list[XY], ref: float, _: Shapes) -> list[Term]:
    u1, u2, u3 = (np.asarray(p) for p in pts[:3])
    a, b = u2 - u1, u3 - u1
    na, nb = float(np.hypot(*a)), float(np.hypot(*b))
    if na < 1e-9 or nb < 1e-9:
        raise GcvlnError(f"type 6 on {spec.child}: the waypoint coincides with a weave object")
    total = a / na + b / nb
    cos_ab = float(np.clip(a.dot(b) / (na * nb), -1.0, 1.0))
    # Objects exactly on both sides of u1: the gap direction is undefined, take the stage's.
    phi = _angle_of(total) if np.hypot(*total) > 1e-9 else _heading(spec, ref)
    dphi = 0.5 * math.acos(cos_ab)
    if spec.in_gap:
        middle = 0.5 * (u2 + u3)
        gap = float(np.hypot(*(u3 - u2)))
        reach = 0.3 * gap + spec.distance_tolerance_m * 0.5
        return [UpperDistanceTerm((float(middle[0]), float(middle[1])), reach)]
    # Project choice (method.md): the waypoint lies just beyond the gap.
    d = max(na, nb) + spec.distance_m
    return [AngleTerm(pts[0], phi, dphi), DistanceTerm(pts[0], d, spec.distance_tolerance_m)]


TypeBuilder = Callable[[Constraint, list[XY], float, "Shapes"], list[Term]]

TYPE_BUILDERS: dict[ConstraintType, TypeBuilder] = {
    ConstraintType.ANGLE: _type1,
    ConstraintType.ANGLE_DISTANCE: _type2,
    ConstraintType.THROUGH: _type3,
    ConstraintType.ANY: _type4,
    ConstraintType.DISTANCE: _type5,
    ConstraintType.BETWEEN: _type6,
}


def _relax(terms: list[Term]) -> list[Term]:
    """relax_constraints (paper): drop angle terms; of a distance term keep r <= d + dd."""
    out: list[Term] = []
    for term in terms:
        if isinstance(term, DistanceTerm):
            out.append(UpperDistanceTerm(term.centre, term.d_m + term.dd_m))
        elif isinstance(term, UpperDistanceTerm):
            out.append(term)
    return out
