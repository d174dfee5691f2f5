"""Topological sort of the graph constraint K with the paper's three rules (appendix).

1. A parent comes before its children. 2. Among the children of one node, objects come before
waypoints. 3. Objects are taken in the order the instruction mentions them. Implemented as
Kahn's algorithm whose ready set is ordered by (objects first, mention order, then name), so
a waypoint is only taken when no object is ready. For K this gives w0, o1.1 .., w1, o2.1 ..,
w2, ...; with the rearranged ablation's graph (every object hanging off w0) it gives w0, all
objects, w1 .. wn.
"""

from __future__ import annotations

import heapq
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from gcvln.errors import GcvlnError
from gcvln.graph.constraint_graph import GraphConstraint, NodeKind


@dataclass(frozen=True)
class SortNode:
    """What the sort needs of a node: its name, whether it is an object, its mention order."""

    name: str
    is_object: bool
    mention: int = 0


def topological_sort(nodes: Sequence[SortNode], edges: Iterable[tuple[str, str]]) -> list[str]:
    """Names in solving order; raises GcvlnError on a cycle or an edge to an unknown node."""
    by_name = {n.name: n for n in nodes}
    indegree = {n.name: 0 for n in nodes}
    children: dict[str, list[str]] = {n.name: [] for n in nodes}
    for u, v in edges:
        if u not in by_name or v not in by_name:
            raise GcvlnError(f"edge {u} -> {v} names a node that is not in the graph")
        children[u].append(v)
        indegree[v] += 1
    position = {n.name: i for i, n in enumerate(nodes)}

    def key(name: str) -> tuple[int, int, int]:
        n = by_name[name]
        return (0 if n.is_object else 1, n.mention, position[name])

    ready = [(key(n), n) for n, d in indegree.items() if d == 0]
    heapq.heapify(ready)
    order: list[str] = []
    while ready:
        _, name = heapq.heappop(ready)
        order.append(name)
        for child in children[name]:
            indegree[child] -= 1
            if indegree[child] == 0:
                heapq.heappush(ready, (key(child), child))
    if len(order) != len(nodes):
        stuck = sorted(set(by_name) - set(order))
        raise GcvlnError(f"the graph has a cycle through {', '.join(stuck)}")
    return order


def sort_graph_constraint(k: GraphConstraint) -> list[str]:
    """The solving order of K (the rearranged ablation is already in K's edges)."""
    nodes = [SortNode(n.name, n.kind is NodeKind.OBJECT, n.mention) for n in k.nodes]
    return topological_sort(nodes, k.edges)
