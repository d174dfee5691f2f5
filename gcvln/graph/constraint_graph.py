"""The DAG G of an instruction and its graph constraint K (method.md section 3).

Nodes: waypoints w0 (the start) .. wn (the end of stage t is wt) and object nodes "o{t}.{j}"
(the j-th object mentioned in stage t, 1-based). Edges: w_{t-1} -> w_t; w_{t-1} -> o_tj;
o_tj -> w_t for relations that constrain the waypoint. Each edge maps to one constraint of
the library; a type 6 constraint stands for the edges of both its weave objects.
Coordinates are in the map frame (metres); headings in radians, counter-clockwise.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from gcvln.config import Ablation, AgentConfig
from gcvln.errors import GcvlnError
from gcvln.graph.library import XY, BoundConstraint, Constraint, ConstraintType, EdgeRole
from gcvln.graph.relations import rule_for
from gcvln.graph.terms import Outline
from gcvln.instruction.graph import InstructionGraph, ObjectRef, Relation, Stage

# A displacement shorter than this (m) has no usable heading; the previous one is kept.
_MIN_DISPLACEMENT_M = 1e-6


class NodeKind(str, enum.Enum):
    WAYPOINT = "waypoint"
    OBJECT = "object"


@dataclass(frozen=True)
class GraphNode:
    """A node of G. stage: 0 for w0; mention: global order of mention for objects."""

    name: str
    kind: NodeKind
    stage: int
    mention: int = 0
    ref: ObjectRef | None = None

    @property
    def label(self) -> str:
        return self.ref.name if self.ref is not None else self.name

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"name": self.name, "kind": self.kind.value, "stage": self.stage}
        if self.ref is not None:
            out.update(self.ref.to_json())
        return out


def waypoint_name(t: int) -> str:
    return f"w{t}"


def _displacements(t: int, coords: Mapping[str, XY]) -> Iterator[tuple[int, XY, XY]]:
    """(s, w_{s-2}, w_{s-1}) for s = 2..t while both are solved: the travel before stage t."""
    for s in range(2, t + 1):
        a, b = coords.get(waypoint_name(s - 2)), coords.get(waypoint_name(s - 1))
        if a is None or b is None:
            return
        yield s, a, b


def object_name(t: int, j: int) -> str:
    return f"o{t}.{j}"


@dataclass(frozen=True)
class GraphConstraint:
    """K = (V, C): the nodes, edges of G and one library constraint per edge."""

    graph: InstructionGraph
    nodes: tuple[GraphNode, ...]
    edges: tuple[tuple[str, str], ...]
    constraints: tuple[Constraint, ...]
    ablation: Ablation = Ablation.NONE
    _by_name: dict[str, GraphNode] = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self) -> None:
        self._by_name.update({n.name: n for n in self.nodes})

    def node(self, name: str) -> GraphNode:
        try:
            return self._by_name[name]
        except KeyError:
            raise GcvlnError(f"no node '{name}' in the graph constraint") from None

    @property
    def final_waypoint(self) -> str:
        return waypoint_name(len(self.graph.stages))

    def parents(self, name: str) -> list[str]:
        return [u for u, v in self.edges if v == name]

    def children(self, name: str) -> list[str]:
        return [v for u, v in self.edges if u == name]

    def constraints_on(self, name: str) -> list[Constraint]:
        return [c for c in self.constraints if c.child == name]

    def constraint_for_edge(self, parent: str, child: str) -> Constraint:
        for c in self.constraints:
            if (parent, child) in c.edges:
                return c
        raise GcvlnError(f"no constraint for edge {parent} -> {child}")

    def stage(self, t: int) -> Stage:
        return self.graph.stages[t - 1]

    def reference_heading_rad(
        self, t: int, coords: Mapping[str, XY], start_yaw_rad: float
    ) -> float:
        """ "front" of stage t: the heading of w_{t-2} -> w_{t-1}, the start yaw for stage 1.

        When stage t-1 went through an object ("through the door"), the heading of w_{t-2} ->
        that object instead: the passage's axis, which type 3's wide cone lets w_{t-1} stray
        from (project choice). A zero displacement (or an unsolved waypoint) keeps the previous
        stage's heading.
        """
        heading = start_yaw_rad
        for s, a, b in _displacements(t, coords):
            passage = self._through_object(s - 1, coords)
            if passage is not None and math.dist(a, passage) > _MIN_DISPLACEMENT_M:
                b = passage
            dx, dy = b[0] - a[0], b[1] - a[1]
            if math.hypot(dx, dy) > _MIN_DISPLACEMENT_M:
                heading = math.atan2(dy, dx)
        return heading

    def _through_object(self, t: int, coords: Mapping[str, XY]) -> XY | None:
        """Where the object stage t goes through is, when it has one solved (type 3 on w_t)."""
        for c in self.constraints_on(waypoint_name(t)):
            if c.ctype is ConstraintType.THROUGH and c.parents[1] in coords:
                return coords[c.parents[1]]
        return None

    def reference_segment_start(self, t: int, coords: Mapping[str, XY]) -> XY | None:
        """Where the travel that sets stage t's "front" began: w_{s-1} of the latest nonzero
        displacement w_{s-1} -> w_s before stage t (as reference_heading_rad walks them),
        w0 when none has moved yet; None when w0 is not solved."""
        start = coords.get(waypoint_name(0))
        for _, a, b in _displacements(t, coords):
            if math.hypot(b[0] - a[0], b[1] - a[1]) > _MIN_DISPLACEMENT_M:
                start = a
        return start

    def stage_direction_rad(
        self, t: int, coords: Mapping[str, XY], start_yaw_rad: float
    ) -> float | None:
        """The direction stage t moves in, or None when the instruction leaves it unknown."""
        offset = self.stage(t).heading_offset_deg if 1 <= t <= len(self.graph.stages) else None
        if offset is None:
            return None
        return self.reference_heading_rad(t, coords, start_yaw_rad) + math.radians(offset)

    def bind(
        self,
        name: str,
        coords: Mapping[str, XY],
        start_yaw_rad: float,
        outlines: Mapping[str, Outline] | None = None,
    ) -> tuple[BoundConstraint, ...]:
        """Every constraint on node `name` with numbers, from its solved parents' coordinates
        (and the outlines of object parents that have one)."""
        out = []
        for c in self.constraints_on(name):
            ref = self.reference_heading_rad(c.stage, coords, start_yaw_rad)
            out.append(c.bind(coords, ref, outlines))
        return tuple(out)

    def to_json(self) -> dict[str, Any]:
        return {
            "instruction_graph": self.graph.to_json(),
            "nodes": [n.to_json() for n in self.nodes],
            "edges": [list(e) for e in self.edges],
            "constraints": [c.to_json() for c in self.constraints],
            "ablation": self.ablation.value,
        }


def build_graph_constraint(graph: InstructionGraph, config: AgentConfig) -> GraphConstraint:
    """G and K for an instruction graph, with the config's constraint ablation applied."""
    rearranged = config.ablation is Ablation.REARRANGE_TOPOLOGICAL_SORT
    nodes: list[GraphNode] = [GraphNode(waypoint_name(0), NodeKind.WAYPOINT, 0)]
    edges: list[tuple[str, str]] = []
    constraints: list[Constraint] = []
    mention = 0
    for t, stage in enumerate(graph.stages, start=1):
        w_prev, w = waypoint_name(t - 1), waypoint_name(t)
        objects: list[tuple[str, ObjectRef]] = []
        for j, ref in enumerate(stage.nodes, start=1):
            mention += 1
            name = object_name(t, j)
            nodes.append(GraphNode(name, NodeKind.OBJECT, t, mention, ref))
            objects.append((name, ref))
        nodes.append(GraphNode(w, NodeKind.WAYPOINT, t))

        edges.append((w_prev, w))
        constraints.append(_waypoint_constraint(t, stage, w_prev, w, config))
        for name, ref in objects:
            # Rearranged sort (ablation): objects belong to no stage and hang off the start.
            source = waypoint_name(0) if rearranged else w_prev
            edges.append((source, name))
            constraints.append(_search_constraint(t, stage, ref, source, name, config, rearranged))
        paired_done = False
        for name, ref in objects:
            rule = rule_for(ref.relation)
            if rule.target_type is None:
                continue
            edges.append((name, w))
            if rule.paired:
                if paired_done:
                    continue
                paired_done = True
                pair = tuple(n for n, r in objects if rule_for(r.relation).paired)
                constraints.append(
                    Constraint(
                        ConstraintType.BETWEEN,
                        w,
                        (w_prev, *pair),
                        t,
                        EdgeRole.OBJECT,
                        ref.relation,
                        heading_offset_deg=stage.heading_offset_deg,
                        distance_m=config.solver.weave_extra_distance_m,
                        distance_tolerance_m=config.solver.weave_distance_tolerance_m,
                        in_gap=config.solver.stop_in_gap and t == len(graph.stages),
                    )
                )
                continue
            constraints.append(_target_constraint(t, stage, ref, name, w_prev, w, config))
    constraints = [_ablate(c, config.ablation) for c in constraints]
    return GraphConstraint(graph, tuple(nodes), tuple(edges), tuple(constraints), config.ablation)


def _waypoint_constraint(
    t: int, stage: Stage, w_prev: str, w: str, config: AgentConfig
) -> Constraint:
    offset = stage.heading_offset_deg
    d, dd = config.solver.distance_m, config.solver.distance_tolerance_m
    if stage.distance_m is not None:
        d, dd = stage.distance_m, config.solver.stated_distance_tolerance_ratio * stage.distance_m
    if offset is not None:
        ctype = (
            ConstraintType.ANGLE_DISTANCE if stage.distance_m is not None else ConstraintType.ANGLE
        )
    else:
        ctype = ConstraintType.DISTANCE if stage.distance_m is not None else ConstraintType.ANY
    return Constraint(
        ctype,
        w,
        (w_prev,),
        t,
        EdgeRole.WAYPOINT,
        heading_offset_deg=offset,
        angle_tolerance_deg=config.solver.angle_tolerance_deg,
        distance_m=d,
        distance_tolerance_m=dd,
    )


def _search_constraint(
    t: int,
    stage: Stage,
    ref: ObjectRef,
    source: str,
    name: str,
    config: AgentConfig,
    rearranged: bool,
) -> Constraint:
    rule = rule_for(ref.relation)
    ctype, side = rule.search_type, rule.search_side_deg
    offset: float | None = None
    if rearranged:
        ctype = ConstraintType.ANY
    elif ctype is not ConstraintType.ANY and side is not None:
        stage_offset = stage.heading_offset_deg
        if stage_offset is None and ref.relation is Relation.THROUGH:
            ctype = ConstraintType.ANY  # no direction to look in: anywhere in range
        else:
            offset = (stage_offset or 0.0) + side
    return Constraint(
        ctype,
        name,
        (source,),
        t,
        EdgeRole.SEARCH,
        ref.relation,
        heading_offset_deg=offset,
        angle_tolerance_deg=config.solver.angle_tolerance_deg,
        distance_m=config.solver.distance_m,
        distance_tolerance_m=config.solver.distance_tolerance_m,
    )


def _target_constraint(
    t: int, stage: Stage, ref: ObjectRef, name: str, w_prev: str, w: str, config: AgentConfig
) -> Constraint:
    rule = rule_for(ref.relation)
    assert rule.target_type is not None
    ctype = rule.target_type
    if ref.room and ctype is ConstraintType.THROUGH and config.rooms.through_as_near:
        # "into the kitchen": a room's centre (from its marker objects, which stand along its
        # walls) is no passage to continue through; type 3 beyond it lands behind the far wall.
        ctype = ConstraintType.DISTANCE
    parents = (w_prev, name) if ctype is ConstraintType.THROUGH else (name, w_prev)
    outline = (
        config.solver.near_from_outline
        and ctype is ConstraintType.DISTANCE
        and not ref.room
        and ref.relation in (Relation.NEAR, Relation.PASS)
    )
    return Constraint(
        ctype,
        w,
        parents,
        t,
        EdgeRole.OBJECT,
        ref.relation,
        heading_offset_deg=stage.heading_offset_deg,
        angle_tolerance_deg=config.solver.angle_tolerance_deg,
        # "stop next to X": near objects take their own d (solver.near_distance_m; paper 1.5 m).
        distance_m=_target_distance_m(ref, outline, config),
        distance_tolerance_m=config.solver.distance_tolerance_m,
        halfplane=rule.halfplane,
        from_outline=outline,
        side=ref.side if ctype is ConstraintType.DISTANCE and not ref.room else None,
    )


def _target_distance_m(ref: ObjectRef, from_outline: bool, config: AgentConfig) -> float:
    if ref.relation is not Relation.NEAR:
        return config.solver.distance_m
    return config.solver.near_outline_distance_m if from_outline else config.solver.near_distance_m


def _ablate(c: Constraint, ablation: Ablation) -> Constraint:
    """The paper's constraint ablations: relax, or replace the named constraints by type 4."""
    if ablation is Ablation.RELAX_CONSTRAINTS:
        return replace(c, relaxed=True)
    replace_it = (
        (ablation is Ablation.NO_WAYPOINT_CONSTRAINTS and c.role is EdgeRole.WAYPOINT)
        or (ablation is Ablation.NO_OBJECT_CONSTRAINTS and c.role is EdgeRole.OBJECT)
        or (ablation is Ablation.NO_UNARY and c.ctype.is_unary)
        or (ablation is Ablation.NO_MULTI and c.ctype.is_multi)
    )
    if replace_it and c.ctype is not ConstraintType.ANY:
        return c.with_type(ConstraintType.ANY)
    return c
