"""The navigation tree: depth-first order, backtracking, bounds, exploration and the ablations."""

from __future__ import annotations

import pytest

from gcvln.config import Ablation, AgentConfig
from gcvln.errors import GcvlnError
from gcvln.tree import Advance, Backtrack, BranchKind, Done, NavigationTree

ORDER = ["w0", "o1.1", "w1", "w2", "w3"]


def _tree(**cfg: object) -> NavigationTree:
    return NavigationTree(
        ORDER, lambda n: n.startswith("w"), (0.0, 0.0), AgentConfig().with_params(cfg)
    )


def _solve(tree: NavigationTree, *xys: tuple[float, float], frontiers=()) -> None:
    tree.add_solutions(tree.level_to_solve, list(xys), frontiers)


def _run_script(tree: NavigationTree) -> list[object]:
    """o1.1 -> {A, B}; under A, w1 -> {A1, A2}, both with no w2; under B the path succeeds."""
    decisions: list[object] = []
    _solve(tree, (1, 0), (0, 1))  # A, B
    decisions.append(tree.next_target())
    _solve(tree, (2, 0), (2, 1))  # A1, A2
    decisions.append(tree.next_target())
    _solve(tree)  # no w2 from A1
    decisions.append(tree.next_target())
    if isinstance(decisions[-1], Done):
        return decisions
    _solve(tree)  # no w2 from A2
    decisions.append(tree.next_target())
    if isinstance(decisions[-1], Done):
        return decisions
    _solve(tree, (0, 2))  # B1
    decisions.append(tree.next_target())
    _solve(tree, (0, 3))  # w2
    decisions.append(tree.next_target())
    _solve(tree, (0, 4))  # w3
    decisions.append(tree.next_target())
    decisions.append(tree.next_target())
    return decisions


def test_backtracks_to_the_deepest_unexplored_sibling_in_order() -> None:
    tree = _tree()
    d = _run_script(tree)
    assert isinstance(d[0], Advance) and d[0].node.xy == (1, 0) and d[0].drive_xy is None
    assert isinstance(d[1], Advance) and d[1].drive_xy == (2, 0)
    # First dead end: the deepest level with an unexplored sibling is w1's (A2).
    assert isinstance(d[2], Backtrack) and d[2].node.xy == (2, 1) and d[2].node.level == 2
    assert d[2].drive_xy == (2, 1) and d[2].from_node.xy == (2, 0)
    # Second dead end: back up to the object level (B); the robot returns to w0 to go on.
    assert isinstance(d[3], Backtrack) and d[3].node.xy == (0, 1) and d[3].node.level == 1
    assert d[3].drive_xy == (0.0, 0.0)
    assert [type(x).__name__ for x in d[4:7]] == ["Advance"] * 3
    assert isinstance(d[7], Done) and d[7].reason == "reached_goal" and d[7].node.xy == (0, 4)
    assert tree.path_coords() == {
        "w0": (0, 0),
        "o1.1": (0, 1),
        "w1": (0, 2),
        "w2": (0, 3),
        "w3": (0, 4),
    }
    assert tree.current_node_to_solve() is None
    assert tree.next_target() is d[7]
    kinds = [e.kind for e in tree.events]
    assert kinds == [
        "solved",
        "advance",
        "solved",
        "advance",
        "solved",
        "dead_end",
        "backtrack",
        "solved",
        "dead_end",
        "backtrack",
        "solved",
        "advance",
        "solved",
        "advance",
        "solved",
        "advance",
        "done",
    ]
    dead = [e for e in tree.events if e.kind == "dead_end"]
    assert dead[0].detail["reason"] == "no solution for w2"
    back = [e for e in tree.events if e.kind == "backtrack"]
    assert [b.level for b in back] == [2, 1]


def test_no_backtracking_stops_at_the_best_leaf() -> None:
    tree = _tree(ablation=Ablation.NO_BACKTRACKING)
    d = _run_script(tree)
    assert len(d) == 3
    assert isinstance(d[2], Done) and d[2].reason == "exhausted"
    assert d[2].node.xy == (2, 0)  # the deepest waypoint reached
    assert any(e.kind == "dropped" for e in tree.events)


def test_simplified_tree_keeps_only_the_current_levels_siblings() -> None:
    tree = _tree(ablation=Ablation.SIMPLIFY_TREE)
    d = _run_script(tree)
    assert isinstance(d[2], Backtrack) and d[2].node.xy == (2, 1)  # a sibling: kept
    assert isinstance(d[3], Done) and d[3].reason == "exhausted"  # B was dropped


def test_random_solution_order_permutes_branches_deterministically() -> None:
    orders = []
    for seed in range(6):
        for _ in range(2):
            tree = _tree(ablation=Ablation.RANDOM_SOLUTION_ORDER, seed=seed)
            _solve(tree, (1, 0), (2, 0), (3, 0))
            orders.append(tuple(n.xy for n in tree.children(tree.root)))
    assert all(orders[i] == orders[i + 1] for i in range(0, len(orders), 2))
    assert len(set(orders)) > 1
    tree = _tree()
    _solve(tree, (1, 0), (2, 0), (3, 0))
    assert [n.xy for n in tree.children(tree.root)] == [(1, 0), (2, 0), (3, 0)]


def test_search_bound_and_budget_end_at_the_best_leaf() -> None:
    tree = _tree(max_expansions=2)
    _solve(tree, (1, 0))
    tree.next_target()
    _solve(tree, (2, 0), (2, 1))
    tree.next_target()
    _solve(tree, (3, 0))
    done = tree.next_target()
    assert isinstance(done, Done) and done.reason == "search_bound" and done.node.xy == (2, 0)
    tree = _tree()
    _solve(tree, (1, 0))
    done = tree.next_target(budget_exceeded=True)
    assert isinstance(done, Done) and done.reason == "search_bound" and done.node is tree.root


def test_exploration_branches_are_bounded_and_resolve_the_same_node() -> None:
    tree = _tree(exploration_branches=2)
    _solve(tree, frontiers=[(5, 5), (6, 6), (7, 7)])
    assert len(tree.children(tree.root)) == 2
    d = tree.next_target()
    assert isinstance(d, Advance) and d.exploration and d.drive_xy == (5, 5)
    assert tree.current_node_to_solve() == "o1.1" and tree.level_to_solve == 1
    _solve(tree, frontiers=[(8, 8), (9, 9)])  # one exploration left on this path
    assert [n.kind for n in tree.children(tree.current)] == [BranchKind.EXPLORATION]
    d = tree.next_target()
    _solve(tree, (9, 0))
    d = tree.next_target()
    assert isinstance(d, Advance) and not d.exploration and d.node.node == "o1.1"
    assert tree.path_coords() == {"w0": (0.0, 0.0), "o1.1": (9, 0)}
    assert tree.current_node_to_solve() == "w1"


def test_failed_branch_backtracks() -> None:
    tree = _tree()
    _solve(tree, (1, 0))
    tree.next_target()
    _solve(tree, (2, 0), (2, 1))
    tree.next_target()
    tree.fail_current("unreachable")
    d = tree.next_target()
    assert isinstance(d, Backtrack) and d.node.xy == (2, 1) and d.reason == "branch failed"
    assert tree.best_leaf().xy == (2, 1)


def test_misuse_is_a_clear_error() -> None:
    tree = _tree()
    with pytest.raises(GcvlnError, match="level 2 given"):
        tree.add_solutions(2, [(1, 1)])
    with pytest.raises(GcvlnError, match="call add_solutions first"):
        tree.next_target()
    _solve(tree, (1, 0))
    with pytest.raises(GcvlnError, match="already solved"):
        tree.add_solutions(1, [(1, 1)])
    data = tree.to_json()
    assert [n["status"] for n in data["nodes"]] == ["visited", "unexplored"]


def test_failing_back_to_an_object_tries_its_next_candidate_not_the_waypoints_siblings() -> None:
    """A room entered turned out to be another room: the waypoint's siblings (A2) are in the
    same wrong room, so the search goes on from the object's next candidate (B)."""
    tree = _tree()
    _solve(tree, (1, 0), (0, 1))  # A, B for o1.1
    tree.next_target()
    _solve(tree, (2, 0), (2, 1))  # A1, A2 for w1
    advanced = tree.next_target()
    assert isinstance(advanced, Advance) and advanced.drive_xy == (2, 0)
    room = next(n for n in tree.path() if n.xy == (1, 0))
    tree.fail_back_to(room, "the region entered is another room")
    d = tree.next_target()
    assert isinstance(d, Backtrack) and d.node.xy == (0, 1) and d.node.level == 1
    with pytest.raises(GcvlnError, match="not on the current branch"):
        tree.fail_back_to(room, "it failed already")


def test_failing_back_to_a_room_found_while_exploring_keeps_the_frontiers_beside_it() -> None:
    """The room was not seen from the start: the robot explored toward frontier E1, took the
    region R seen from there for it, and R turned out to be another room. The frontier F found
    beside R at E1 is tried next, not the start's other frontier E2 (the exploration to E1 was
    not wrong, only R was)."""
    tree = _tree()
    _solve(tree, frontiers=[(3, 0), (0, 3)])  # E1, E2
    explored = tree.next_target()
    assert isinstance(explored, Advance) and explored.exploration and explored.drive_xy == (3, 0)
    _solve(tree, (4, 0), frontiers=[(5, 1)])  # R, F
    tree.next_target()
    _solve(tree, (4, 1))  # w1 inside R
    advanced = tree.next_target()
    assert isinstance(advanced, Advance) and advanced.drive_xy == (4, 1)
    room = next(n for n in tree.path() if n.xy == (4, 0))
    tree.fail_back_to(room, "the region entered is another room")
    d = tree.next_target()
    assert isinstance(d, Backtrack) and d.node.xy == (5, 1)
    assert d.node.kind is BranchKind.EXPLORATION and d.node.level == 1
