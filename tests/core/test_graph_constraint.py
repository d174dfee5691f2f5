"""G and K: nodes, edges, the constraint of each edge, the direction rule and the ablations."""

from __future__ import annotations

import math

import pytest

from gcvln.config import Ablation, AgentConfig
from gcvln.graph import (
    RELATION_RULES,
    ConstraintType,
    EdgeRole,
    build_graph_constraint,
    sort_graph_constraint,
)
from gcvln.instruction.graph import Relation

from .helpers import graph, stage

CFG = AgentConfig()


def _example() -> object:
    return graph(
        stage("front", ("door", "through"), ("sofa", "left")),
        stage("left", ("chair", "weave"), ("table", "weave"), distance=3.0),
        stage("unknown", ("bed", "near"), ("lamp", "pass")),
    )


def test_nodes_and_edges_follow_method_section_3() -> None:
    k = build_graph_constraint(_example(), CFG)  # type: ignore[arg-type]
    names = [n.name for n in k.nodes]
    assert names == ["w0", "o1.1", "o1.2", "w1", "o2.1", "o2.2", "w2", "o3.1", "o3.2", "w3"]
    edges = set(k.edges)
    for t in (1, 2, 3):
        assert (f"w{t - 1}", f"w{t}") in edges
    assert {("w0", "o1.1"), ("w0", "o1.2"), ("o1.1", "w1")} <= edges
    assert ("o1.2", "w1") not in edges  # landmark on the left: searched, not constraining
    assert {("o2.1", "w2"), ("o2.2", "w2"), ("o3.1", "w3"), ("o3.2", "w3")} <= edges
    assert len(edges) == len(k.edges) == 3 + 6 + 5
    assert k.final_waypoint == "w3"


def test_every_edge_maps_to_one_library_constraint() -> None:
    k = build_graph_constraint(_example(), CFG)  # type: ignore[arg-type]
    expected = {
        ("w0", "w1"): ConstraintType.ANGLE,
        ("w0", "o1.1"): ConstraintType.ANGLE,
        ("w0", "o1.2"): ConstraintType.ANGLE,
        ("o1.1", "w1"): ConstraintType.THROUGH,
        ("w1", "w2"): ConstraintType.ANGLE_DISTANCE,
        ("w1", "o2.1"): ConstraintType.ANY,
        ("o2.1", "w2"): ConstraintType.BETWEEN,
        ("o2.2", "w2"): ConstraintType.BETWEEN,
        ("w2", "w3"): ConstraintType.ANY,
        ("o3.1", "w3"): ConstraintType.DISTANCE,
        ("o3.2", "w3"): ConstraintType.DISTANCE,
    }
    for edge, ctype in expected.items():
        assert k.constraint_for_edge(*edge).ctype is ctype, edge
    between = k.constraint_for_edge("o2.1", "w2")
    assert between is k.constraint_for_edge("o2.2", "w2")
    assert between.parents == ("w1", "o2.1", "o2.2")
    assert k.constraint_for_edge("o3.2", "w3").halfplane
    assert not k.constraint_for_edge("o3.1", "w3").halfplane
    stated = k.constraint_for_edge("w1", "w2")
    assert (stated.distance_m, stated.distance_tolerance_m) == (3.0, 1.5)
    assert len({id(c) for e in k.edges for c in [k.constraint_for_edge(*e)]}) == len(k.constraints)


def test_relation_registry_agrees_with_constrains_waypoint() -> None:
    assert set(RELATION_RULES) == set(Relation)
    for relation, rule in RELATION_RULES.items():
        assert (rule.target_type is not None) == relation.constrains_waypoint


def test_unknown_direction_with_distance_is_type5() -> None:
    k = build_graph_constraint(graph(stage("unknown", distance=2.0)), CFG)
    c = k.constraint_for_edge("w0", "w1")
    assert c.ctype is ConstraintType.DISTANCE and c.distance_m == 2.0


def test_front_is_previous_displacement_and_turn_replaces_angle() -> None:
    g = graph(stage("front"), stage("left", turn=45.0), stage("right"))
    k = build_graph_constraint(g, CFG)
    coords = {"w0": (0.0, 0.0), "w1": (0.0, 2.0), "w2": (-1.0, 3.0)}
    yaw = 0.3
    assert k.reference_heading_rad(1, coords, yaw) == pytest.approx(yaw)
    assert k.reference_heading_rad(2, coords, yaw) == pytest.approx(math.pi / 2)
    assert k.reference_heading_rad(3, coords, yaw) == pytest.approx(3 * math.pi / 4)
    (c2,) = k.bind("w2", coords, yaw)
    assert c2.terms[0].phi_rad == pytest.approx(math.pi / 2 + math.radians(45))  # type: ignore[attr-defined]
    (c3,) = k.bind("w3", coords, yaw)
    assert c3.terms[0].phi_rad == pytest.approx(3 * math.pi / 4 - math.pi / 2)  # type: ignore[attr-defined]
    # A zero displacement keeps the previous heading.
    still = {"w0": (0.0, 0.0), "w1": (0.0, 0.0)}
    assert k.reference_heading_rad(2, still, yaw) == pytest.approx(yaw)


def test_landmark_sector_is_relative_to_the_stage_direction() -> None:
    k = build_graph_constraint(graph(stage("left", ("tv", "right"), ("plant", "back"))), CFG)
    (tv,) = k.bind("o1.1", {"w0": (0.0, 0.0)}, 0.0)
    (plant,) = k.bind("o1.2", {"w0": (0.0, 0.0)}, 0.0)
    assert tv.terms[0].phi_rad == pytest.approx(0.0)  # type: ignore[attr-defined]
    assert plant.terms[0].phi_rad == pytest.approx(math.radians(270))  # type: ignore[attr-defined]


def _types(ablation: Ablation) -> dict[tuple[str, str], ConstraintType]:
    k = build_graph_constraint(_example(), AgentConfig(ablation=ablation))  # type: ignore[arg-type]
    return {e: k.constraint_for_edge(*e).ctype for e in k.edges}


def test_constraint_ablations_replace_the_named_constraints_by_type4() -> None:
    full = _types(Ablation.NONE)
    k = build_graph_constraint(_example(), CFG)  # type: ignore[arg-type]
    role = {e: k.constraint_for_edge(*e).role for e in k.edges}
    cases = {
        Ablation.NO_WAYPOINT_CONSTRAINTS: lambda e: role[e] is EdgeRole.WAYPOINT,
        Ablation.NO_OBJECT_CONSTRAINTS: lambda e: role[e] is EdgeRole.OBJECT,
        Ablation.NO_UNARY: lambda e: full[e].is_unary,
        Ablation.NO_MULTI: lambda e: full[e].is_multi,
    }
    for ablation, named in cases.items():
        ablated = _types(ablation)
        changed = 0
        for edge, ctype in full.items():
            if named(edge):
                assert ablated[edge] is ConstraintType.ANY, (ablation, edge)
                changed += ctype is not ConstraintType.ANY
            else:
                assert ablated[edge] is ctype, (ablation, edge)
        assert changed > 0, ablation


def test_relax_marks_every_constraint() -> None:
    k = build_graph_constraint(_example(), AgentConfig(ablation=Ablation.RELAX_CONSTRAINTS))  # type: ignore[arg-type]
    assert all(c.relaxed for c in k.constraints)
    coords = {"w0": (0.0, 0.0), "o1.1": (2.0, 0.0)}
    waypoint, through = k.bind("w1", coords, 0.0)
    assert waypoint.terms == ()  # type 1 relaxed: no angle, no distance
    assert [t.kind for t in through.terms] == ["upper_distance"]


def test_rearranged_sort_detaches_objects_from_their_stage() -> None:
    g = _example()
    full = sort_graph_constraint(build_graph_constraint(g, CFG))  # type: ignore[arg-type]
    k = build_graph_constraint(g, AgentConfig(ablation=Ablation.REARRANGE_TOPOLOGICAL_SORT))  # type: ignore[arg-type]
    order = sort_graph_constraint(k)
    assert full == ["w0", "o1.1", "o1.2", "w1", "o2.1", "o2.2", "w2", "o3.1", "o3.2", "w3"]
    assert order == ["w0", "o1.1", "o1.2", "o2.1", "o2.2", "o3.1", "o3.2", "w1", "w2", "w3"]
    assert all(k.parents(n) == ["w0"] for n in order if n.startswith("o"))
