"""The library end to end, as an agent drives it: K, sort, tree, solve_node, frontiers."""

from __future__ import annotations

import numpy as np

from gcvln.config import Ablation, AgentConfig
from gcvln.graph import NodeKind, build_graph_constraint, sort_graph_constraint
from gcvln.solver import (
    ObjectCandidate,
    direction_frontiers,
    make_waypoint_solver,
    solve_node,
)
from gcvln.tree import Advance, Backtrack, Done, NavigationTree

from .helpers import graph, stage


def _reachable(points: np.ndarray) -> np.ndarray:
    # A wall at x = 4 with a door gap for 1.5 < y < 2.5; the world is 0 < x, y < 10.
    x, y = points[:, 0], points[:, 1]
    inside = (x > 0) & (x < 10) & (y > 0) & (y < 10)
    wall = (np.abs(x - 4.0) < 0.2) & ~((y > 1.5) & (y < 2.5))
    return inside & ~wall


def _drive(cfg: AgentConfig, objects: list[ObjectCandidate], g: object) -> tuple[Done, list]:
    k = build_graph_constraint(g, cfg)  # type: ignore[arg-type]
    order = sort_graph_constraint(k)
    tree = NavigationTree(order, lambda n: k.node(n).kind is NodeKind.WAYPOINT, (1.0, 2.0), cfg)
    solver = make_waypoint_solver(cfg)
    decisions: list = []
    for _ in range(100):
        name = tree.current_node_to_solve()
        if name is not None:
            coords, robot = tree.path_coords(), tree.drive_point()
            result = solve_node(k, name, coords, 0.0, robot, cfg, solver, _reachable, objects)
            frontiers = []
            if not result.solutions and k.node(name).kind is NodeKind.OBJECT:
                frontiers = direction_frontiers(
                    k, k.node(name).stage, coords, 0.0, robot, cfg, _reachable
                )
            tree.add_solutions(tree.level_to_solve, result.solutions, frontiers)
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
    far_sofa = ObjectCandidate((9.5, 9.5), "sofa", 0.9, 1, "far")
    cfg = AgentConfig(r_max_m=4.0)
    done, decisions = _drive(cfg, [DOOR, far_sofa], G)
    assert any(isinstance(d, Advance) and d.exploration for d in decisions)
    assert done.reason == "reached_goal"


def test_a_missing_object_backtracks_then_ends_exhausted() -> None:
    done, decisions = _drive(AgentConfig(exploration_branches=0), [DOOR], G)
    assert done.reason == "exhausted"
    assert any(isinstance(d, Backtrack) for d in decisions)
    # With no_backtracking the same dead end ends the search at once.
    done2, decisions2 = _drive(
        AgentConfig(exploration_branches=0, ablation=Ablation.NO_BACKTRACKING), [DOOR], G
    )
    assert done2.reason == "exhausted" and not any(isinstance(d, Backtrack) for d in decisions2)
    assert len(decisions2) < len(decisions)
