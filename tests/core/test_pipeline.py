"""The library end to end, as an agent drives it: K, sort, tree, the node solver, frontiers."""

from __future__ import annotations

import numpy as np

from gcvln.config import Ablation, AgentConfig
from gcvln.geometry.grid import GridFrame
from gcvln.graph import NodeKind, build_graph_constraint, sort_graph_constraint
from gcvln.solver import ObjectCandidate
from gcvln.tree import Advance, Backtrack, Done, NavigationTree

from .helpers import GridView, graph, node_solver, stage

# A 10 m x 10 m room (0 < x, y < 10) with a wall at x = 4 and a door gap for 1.5 < y < 2.5.
FRAME = GridFrame((-0.5, -0.5), 0.05, (220, 220))


def _occupied() -> np.ndarray:
    x, y = FRAME.cell_centres()
    outside = (x <= 0.0) | (x >= 10.0) | (y <= 0.0) | (y >= 10.0)
    wall = (np.abs(x - 4.0) < 0.2) & ~((y > 1.5) & (y < 2.5))
    return np.asarray(outside | wall)


def _reachable(points: np.ndarray) -> np.ndarray:
    return ~FRAME.sample(_occupied(), points, True)


def _drive(cfg: AgentConfig, objects: list[ObjectCandidate], g: object) -> tuple[Done, list]:
    k = build_graph_constraint(g, cfg)  # type: ignore[arg-type]
    order = sort_graph_constraint(k)
    tree = NavigationTree(order, lambda n: k.node(n).kind is NodeKind.WAYPOINT, (1.0, 2.0), cfg)
    solver = node_solver(k, cfg, GridView(FRAME, _occupied(), objects))
    decisions: list = []
    for _ in range(100):
        name = tree.current_node_to_solve()
        if name is not None:
            got = solver.solve(name, tree, tree.drive_point())
            tree.add_solutions(tree.level_to_solve, got.solutions, got.frontiers)
        decision = tree.next_target()
        decisions.append(decision)
        if isinstance(decision, Done):
            return decision, decisions
    raise AssertionError("the tree did not finish")


DOOR = ObjectCandidate((4.0, 2.0), "door", 0.9, 3, "door")
SOFA = ObjectCandidate((7.0, 6.0), "sofa", 0.9, 3, "sofa")
G = graph(stage("front", ("door", "through")), stage("left", ("sofa", "near")))


def test_through_the_door_then_near_the_sofa() -> None:
    done, decisions = _drive(AgentConfig(), [DOOR, SOFA], G)
    assert done.reason == "reached_goal"
    path = done.node
    assert abs(path.xy[0] - 7.0) ** 2 + abs(path.xy[1] - 6.0) ** 2 <= 3.0**2 + 1e-9
    drives = [d.drive_xy for d in decisions if isinstance(d, Advance) and d.drive_xy]
    assert drives[0][0] > 4.0  # w1 lies beyond the door
    assert _reachable(np.array(drives)).all()


def test_an_object_out_of_range_is_explored_toward() -> None:
    """The sofa is 4.7 m from w1 (5, 2), beyond r_max = 4 m: not seen from there, found from a
    point explored toward the stage's direction; w2 next to it is still within r_max of its
    stage's start, where P1's range is measured from."""
    far_sofa = ObjectCandidate((7.0, 6.2), "sofa", 0.9, 1, "far")
    cfg = AgentConfig().with_params(r_max_m=4.0)
    done, decisions = _drive(cfg, [DOOR, far_sofa], G)
    explored = [i for i, d in enumerate(decisions) if isinstance(d, Advance) and d.exploration]
    found = [i for i, d in enumerate(decisions) if isinstance(d, Advance) and d.node.node == "o2.1"
             and not d.exploration]  # fmt: skip
    assert explored and found and explored[0] < found[0]
    assert done.reason == "reached_goal"
    assert np.hypot(done.node.xy[0] - 7.0, done.node.xy[1] - 6.2) <= 1.0 + 0.3
    assert np.hypot(done.node.xy[0] - 5.0, done.node.xy[1] - 2.0) <= 4.0 + 1e-9


def test_a_missing_object_backtracks_then_ends_exhausted() -> None:
    done, decisions = _drive(AgentConfig().with_params(exploration_branches=0), [DOOR], G)
    assert done.reason == "exhausted"
    assert any(isinstance(d, Backtrack) for d in decisions)
    # With no_backtracking the same dead end ends the search at once.
    done2, decisions2 = _drive(
        AgentConfig(ablation=Ablation.NO_BACKTRACKING).with_params(exploration_branches=0),
        [DOOR],
        G,
    )
    assert done2.reason == "exhausted" and not any(isinstance(d, Backtrack) for d in decisions2)
    assert len(decisions2) < len(decisions)
