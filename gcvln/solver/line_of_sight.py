"""Line of sight between a waypoint and the object that places it (project choice).

Type 5 and type 3 measure straight-line distances and angles, so the paper's feasible sets
reach through walls: "stop by the stairs" is satisfied in the next room, 1.5 m from the stairs
behind a wall, and "go through the door" beyond a door continues into the room next door.
`SightTerm` is a feasibility-only term: 0 where the straight segment from v to the object is
free of known obstacle cells, -1 where a known obstacle cuts it (the last `skip_m` next to the
object is not looked at: the object's own cells and the wall a door stands in).
`add_line_of_sight` attaches one to every near, pass and through constraint of a waypoint whose
object is an instance (not a room). Map frame, metres.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from gcvln.geometry.outline import Outline
from gcvln.graph.constraint_graph import GraphConstraint, NodeKind
from gcvln.graph.library import XY, BoundConstraint, ConstraintType
from gcvln.graph.terms import Box
from gcvln.instruction.graph import Relation
from gcvln.solver.open_space import ClearanceField
from gcvln.types import FloatArray

# The segment is looked at every this fraction of a map cell (a one-cell wall is never skipped).
_STEP_CELLS = 0.5
# Points handled per batch (samples per point times this bounds the memory of one call).
_BATCH = 2048
# The relations whose object must be in sight of the waypoint it places.
SIGHT_RELATIONS = frozenset({Relation.NEAR, Relation.PASS, Relation.THROUGH, Relation.WEAVE})


@dataclass(frozen=True, eq=False)
class SightTerm:
    """0 where nothing known blocks the segment from v to `target`, -1 where something does.

    field: the map's clearance field (an obstacle cell has clearance 0; outside the grid counts
    as open); outline: the object's footprint, whose `skip_m` margin is not looked at (a disc of
    `skip_m` around the target without one).
    """

    field: ClearanceField
    target: XY
    outline: Outline | None = None
    skip_m: float = 0.15
    kind: str = "line_of_sight"

    def _near_target(self, samples: FloatArray) -> npt.NDArray[np.bool_]:
        if self.outline is not None:
            return np.asarray(self.outline.rectangle_distance(samples) <= self.skip_m)
        d = np.hypot(samples[:, 0] - self.target[0], samples[:, 1] - self.target[1])
        return np.asarray(d <= self.skip_m)

    def blocked(self, points: npt.ArrayLike) -> npt.NDArray[np.bool_]:
        """(N,) whether a known obstacle cuts each point's segment to the target."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        out = np.zeros(p.shape[0], dtype=bool)
        if p.shape[0] == 0 or self.field.distance_m.size == 0:
            return out
        frame = self.field.frame
        half_cell = 0.5 * frame.cell_m
        target = np.asarray(self.target, dtype=float)
        for lo in range(0, p.shape[0], _BATCH):
            chunk = p[lo : lo + _BATCH]
            span = target[None, :] - chunk
            length = np.hypot(span[:, 0], span[:, 1])
            step = _STEP_CELLS * frame.cell_m
            n = max(int(np.ceil(float(length.max()) / step)), 1)
            # The same samples for a point whatever its batch: every `step` from it, then the
            # target itself.
            along = np.minimum(np.arange(n + 1)[None, :] * step, length[:, None])
            s = (along / np.maximum(length, 1e-9)[:, None])[:, :, None]
            samples = (chunk[:, None, :] + s * span[:, None, :]).reshape(-1, 2)
            wall = frame.sample(self.field.distance_m, samples, np.inf) < half_cell
            wall &= ~self._near_target(samples)
            out[lo : lo + _BATCH] = wall.reshape(chunk.shape[0], n + 1).any(axis=1)
        return out

    def evaluate(self, points: npt.ArrayLike) -> FloatArray:
        return np.where(self.blocked(points), -1.0, 0.0)

    def gradient(self, point: npt.ArrayLike) -> FloatArray:
        return np.zeros(2)  # piecewise constant

    def bounds(self) -> Box | None:
        return None

    def slack(self, points: npt.ArrayLike, radius_m: float) -> FloatArray:
        # A step from -1 to 0 can happen within any radius.
        return np.ones(np.asarray(points).reshape(-1, 2).shape[0])


def add_line_of_sight(
    k: GraphConstraint,
    constraints: Sequence[BoundConstraint],
    coords: Mapping[str, XY],
    field: ClearanceField | None,
    outlines: Mapping[str, Outline] | None = None,
    skip_m: float = 0.15,
) -> tuple[BoundConstraint, ...]:
    """The waypoint's constraints with a SightTerm on each near, pass and through constraint
    from an object instance (rooms have no point to see); unchanged without a field."""
    if field is None:
        return tuple(constraints)
    out = []
    for c in constraints:
        spec = c.spec
        targets = _sighted_objects(k, spec.parents, spec.relation, spec.ctype)
        if not targets or not c.terms:
            out.append(c)
            continue
        terms = [SightTerm(field, coords[t], (outlines or {}).get(t), skip_m) for t in targets]
        out.append(BoundConstraint(spec, (*c.terms, *terms)))
    return tuple(out)


def _sighted_objects(
    k: GraphConstraint,
    parents: tuple[str, ...],
    relation: Relation | None,
    ctype: ConstraintType,
) -> list[str]:
    """The objects the waypoint must see: the first object parent, or every one of a weave
    ("between the bed and the wardrobe": both in sight)."""
    if relation not in SIGHT_RELATIONS or ctype is ConstraintType.ANY:
        return []
    found = []
    for name in parents:
        node = k.node(name)
        if node.kind is NodeKind.OBJECT and node.ref is not None and not node.ref.room:
            found.append(name)
            if relation is not Relation.WEAVE:
                break
    return found


__all__ = ["SIGHT_RELATIONS", "SightTerm", "add_line_of_sight"]
