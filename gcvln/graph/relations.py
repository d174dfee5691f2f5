"""How each object relation maps onto the constraint library (method.md section 3).

One `RelationRule` per relation: the constraint on the edge w_{t-1} -> o (how the object is
searched for from the stage's start) and, for relations that constrain where the stage ends,
the constraint on the edge o -> w_t. A new relation is one entry of `RELATION_RULES`.
"""

from __future__ import annotations

from dataclasses import dataclass

from gcvln.graph.library import ConstraintType
from gcvln.instruction.graph import Relation


@dataclass(frozen=True)
class RelationRule:
    """search_type/search_side_deg: the w_{t-1} -> o constraint, its angle relative to the
    stage's direction (None: no angle, the object may be anywhere in range); target_type: the
    o -> w_t constraint, None for landmarks; halfplane: add "beyond the object" to the target;
    paired: the relation takes two objects in one constraint (type 6)."""

    search_type: ConstraintType
    search_side_deg: float | None
    target_type: ConstraintType | None
    halfplane: bool = False
    paired: bool = False


RELATION_RULES: dict[Relation, RelationRule] = {
    # through: found in the stage's direction cone; the waypoint lies beyond it (type 3).
    Relation.THROUGH: RelationRule(ConstraintType.ANGLE, 0.0, ConstraintType.THROUGH),
    # weave: between two objects, one type 6 on the waypoint.
    Relation.WEAVE: RelationRule(ConstraintType.ANY, None, ConstraintType.BETWEEN, paired=True),
    Relation.NEAR: RelationRule(ConstraintType.ANY, None, ConstraintType.DISTANCE),
    # pass: near it and beyond it along the stage's direction (project choice).
    Relation.PASS: RelationRule(ConstraintType.ANY, None, ConstraintType.DISTANCE, halfplane=True),
    # Landmarks: searched for in their sector of the stage's start, no edge to w_t.
    Relation.LEFT: RelationRule(ConstraintType.ANGLE, 90.0, None),
    Relation.RIGHT: RelationRule(ConstraintType.ANGLE, -90.0, None),
    Relation.FRONT: RelationRule(ConstraintType.ANGLE, 0.0, None),
    Relation.BACK: RelationRule(ConstraintType.ANGLE, 180.0, None),
}


def rule_for(relation: Relation) -> RelationRule:
    return RELATION_RULES[relation]
