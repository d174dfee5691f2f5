"""The DAG G, the constraint library, the graph constraint K and its topological sort."""

from gcvln.graph.constraint_graph import (
    GraphConstraint,
    GraphNode,
    NodeKind,
    build_graph_constraint,
    object_name,
    waypoint_name,
)
from gcvln.graph.library import (
    TYPE_BUILDERS,
    BoundConstraint,
    Constraint,
    ConstraintType,
    EdgeRole,
)
from gcvln.graph.relations import RELATION_RULES, RelationRule
from gcvln.graph.terms import AngleTerm, DistanceTerm, HalfPlaneTerm, Term, UpperDistanceTerm
from gcvln.graph.toposort import SortNode, sort_graph_constraint, topological_sort

__all__ = [
    "RELATION_RULES",
    "TYPE_BUILDERS",
    "AngleTerm",
    "BoundConstraint",
    "Constraint",
    "ConstraintType",
    "DistanceTerm",
    "EdgeRole",
    "GraphConstraint",
    "GraphNode",
    "HalfPlaneTerm",
    "NodeKind",
    "RelationRule",
    "SortNode",
    "Term",
    "UpperDistanceTerm",
    "build_graph_constraint",
    "object_name",
    "sort_graph_constraint",
    "topological_sort",
    "waypoint_name",
]
