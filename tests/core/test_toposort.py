"""The topological sort obeys the paper's three rules, on K and on random DAGs."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gcvln.config import AgentConfig
from gcvln.errors import GcvlnError
from gcvln.graph import (
    NodeKind,
    SortNode,
    build_graph_constraint,
    sort_graph_constraint,
    topological_sort,
)
from gcvln.instruction.graph import Direction, InstructionGraph, ObjectRef, Relation, Stage

relations = st.sampled_from([r for r in Relation if r is not Relation.WEAVE])


@st.composite
def instruction_graphs(draw: st.DrawFn) -> InstructionGraph:
    stages = []
    for _ in range(draw(st.integers(1, 5))):
        nodes = [ObjectRef(f"x{i}", draw(relations)) for i in range(draw(st.integers(0, 3)))]
        if draw(st.booleans()):
            nodes.insert(draw(st.integers(0, len(nodes))), ObjectRef("a", Relation.WEAVE))
            nodes.append(ObjectRef("b", Relation.WEAVE))
        stages.append(Stage(draw(st.sampled_from(list(Direction))), tuple(nodes)))
    return InstructionGraph(tuple(stages))


@settings(max_examples=60, deadline=None)
@given(instruction_graphs())
def test_k_sorts_as_stage_blocks(g: InstructionGraph) -> None:
    k = build_graph_constraint(g, AgentConfig())
    order = sort_graph_constraint(k)
    expected = ["w0"]
    for t, s in enumerate(g.stages, start=1):
        expected += [f"o{t}.{j}" for j in range(1, len(s.nodes) + 1)] + [f"w{t}"]
    assert order == expected
    pos = {n: i for i, n in enumerate(order)}
    for u, v in k.edges:  # rule 1
        assert pos[u] < pos[v]
    for n in k.nodes:  # rules 2 and 3 among each node's children
        kids = k.children(n.name)
        objs = [c for c in kids if k.node(c).kind is NodeKind.OBJECT]
        ways = [c for c in kids if k.node(c).kind is NodeKind.WAYPOINT]
        assert all(pos[o] < pos[w] for o in objs for w in ways)
        assert [pos[o] for o in objs] == sorted(pos[o] for o in objs)
        assert [k.node(o).mention for o in objs] == sorted(k.node(o).mention for o in objs)


@st.composite
def random_dags(draw: st.DrawFn) -> tuple[list[SortNode], list[tuple[str, str]]]:
    n = draw(st.integers(1, 12))
    nodes = [SortNode(f"n{i}", draw(st.booleans()), draw(st.integers(0, 20))) for i in range(n)]
    edges = [
        (f"n{i}", f"n{j}") for i in range(n) for j in range(i + 1, n) if draw(st.floats(0, 1)) < 0.3
    ]
    perm = draw(st.permutations(nodes))
    return list(perm), edges


@settings(max_examples=150, deadline=None)
@given(random_dags())
def test_random_dags_obey_the_rules(dag: tuple[list[SortNode], list[tuple[str, str]]]) -> None:
    nodes, edges = dag
    order = topological_sort(nodes, edges)
    assert sorted(order) == sorted(n.name for n in nodes)
    pos = {n: i for i, n in enumerate(order)}
    by = {n.name: n for n in nodes}
    parents: dict[str, list[str]] = {n.name: [] for n in nodes}
    for u, v in edges:
        parents[v].append(u)
        assert pos[u] < pos[v]  # rule 1
    for u in by:
        kids = [v for a, v in edges if a == u]
        for a in kids:
            for b in kids:
                # A sibling that comes first while the other was already available (all its
                # parents placed) must win rules 2 then 3: objects first, then mention order.
                if pos[a] < pos[b] and all(pos[p] < pos[a] for p in parents[b]):
                    ka = (not by[a].is_object, by[a].mention)
                    kb = (not by[b].is_object, by[b].mention)
                    assert ka <= kb, (a, b)


def test_cycle_and_unknown_node_are_errors() -> None:
    nodes = [SortNode("a", False), SortNode("b", True)]
    with pytest.raises(GcvlnError, match="cycle"):
        topological_sort(nodes, [("a", "b"), ("b", "a")])
    with pytest.raises(GcvlnError, match="not in the graph"):
        topological_sort(nodes, [("a", "c")])
