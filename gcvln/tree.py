"""The navigation tree (paper 3.3, method.md section 6): depth-first search with backtracking.

Level i holds the solutions of the i-th node of the topological sort; a root-to-leaf path is a
path in the world. The tree is step-driven and owns no loop: the agent asks
`current_node_to_solve()`, solves it from `path_coords()`, hands the solutions (and, for an
object not seen yet, frontier points to explore) to `add_solutions(level, ...)`, then asks
`next_target()` for an `Advance`, `Backtrack` or `Done` decision. Every decision is recorded
as a `TreeEvent`. Coordinates are map-frame (x, y) in metres.

Ablations: random_solution_order shuffles each level's branches; simplify_tree drops the
unexplored branches of earlier levels whenever it advances; no_backtracking keeps no
unexplored branch at all (a dead end then ends the search at the best leaf).
"""

from __future__ import annotations

import enum
import logging
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from gcvln.config import Ablation, AgentConfig
from gcvln.errors import GcvlnError
from gcvln.graph.library import XY

log = logging.getLogger(__name__)


class BranchKind(str, enum.Enum):
    ROOT = "root"
    SOLUTION = "solution"
    EXPLORATION = "exploration"


class Status(str, enum.Enum):
    UNEXPLORED = "unexplored"
    VISITED = "visited"
    DEAD_END = "dead_end"  # reached, but nothing below it leads on
    FAILED = "failed"  # could not be used (e.g. not reachable)
    DROPPED = "dropped"


@dataclass(frozen=True)
class TreeNode:
    """One branch: the solution `xy` of graph node `node` (level = its index in the order).

    An exploration branch stands at a frontier point on the way to solving `node` again.
    """

    id: int
    level: int
    node: str
    xy: XY
    parent: int | None
    kind: BranchKind
    score: float
    is_waypoint: bool
    rank: int = 0
    outline: Any = None  # an object solution's footprint (gcvln.graph.terms.Outline), if any

    def to_json(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "level": self.level,
            "node": self.node,
            "xy": [round(self.xy[0], 4), round(self.xy[1], 4)],
            "parent": self.parent,
            "kind": self.kind.value,
            "score": round(self.score, 4),
            "rank": self.rank,
        }


@dataclass(frozen=True)
class Advance:
    """Take `node`; drive to `drive_xy` (None for an object: nothing to drive to)."""

    node: TreeNode
    drive_xy: XY | None
    exploration: bool = False


@dataclass(frozen=True)
class Backtrack:
    """Dead end at `from_node`: go back to the unexplored sibling `node` at `node.level`."""

    node: TreeNode
    from_node: TreeNode
    drive_xy: XY
    reason: str


@dataclass(frozen=True)
class Done:
    """The search is over: stop at `node` (reason: reached_goal, search_bound, exhausted)."""

    node: TreeNode
    drive_xy: XY
    reason: str


Decision = Advance | Backtrack | Done


@dataclass(frozen=True)
class TreeEvent:
    """One recorded decision or input: kind is solved, advance, explore, dead_end, backtrack,
    dropped, failed or done."""

    step: int
    kind: str
    level: int
    node: str
    tree_id: int | None
    detail: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {
            "step": self.step,
            "kind": self.kind,
            "level": self.level,
            "node": self.node,
            "tree_id": self.tree_id,
            **self.detail,
        }


def _xy_of(solution: Any) -> XY:
    xy = getattr(solution, "xy", solution)
    return (float(xy[0]), float(xy[1]))


def _score_of(solution: Any) -> float:
    for name in ("objective", "score"):
        value = getattr(solution, name, None)
        if value is not None:
            return float(value)
    return 0.0


class NavigationTree:
    """Depth-first navigation tree over the solving order `order` (order[0] is the root)."""

    def __init__(
        self,
        order: Sequence[str],
        is_waypoint: Callable[[str], bool],
        root_xy: XY,
        config: AgentConfig,
    ) -> None:
        if not order:
            raise GcvlnError("the navigation tree needs a non-empty solving order")
        self.order = list(order)
        self.is_waypoint = is_waypoint
        self.config = config
        self._rng = np.random.default_rng(config.seed)
        root = TreeNode(0, 0, self.order[0], _xy_of(root_xy), None, BranchKind.ROOT, 0.0, True)
        self._nodes: dict[int, TreeNode] = {0: root}
        self._children: dict[int, list[int]] = {0: []}
        self._status: dict[int, Status] = {0: Status.VISITED}
        self._solved: set[int] = set()
        self.current: TreeNode = root
        self.expansions = 0
        self.events: list[TreeEvent] = []
        self._done: Done | None = None

    # -- queries -----------------------------------------------------------------------
    @property
    def root(self) -> TreeNode:
        return self._nodes[0]

    @property
    def nodes(self) -> list[TreeNode]:
        return list(self._nodes.values())

    @property
    def finished(self) -> Done | None:
        return self._done

    def status(self, node: TreeNode) -> Status:
        return self._status[node.id]

    def children(self, node: TreeNode) -> list[TreeNode]:
        return [self._nodes[i] for i in self._children[node.id]]

    def path(self, node: TreeNode | None = None) -> list[TreeNode]:
        """Root ... node (default: the current node)."""
        out = []
        cursor: TreeNode | None = node or self.current
        while cursor is not None:
            out.append(cursor)
            cursor = self._nodes[cursor.parent] if cursor.parent is not None else None
        return out[::-1]

    def path_coords(self, node: TreeNode | None = None) -> dict[str, XY]:
        """Graph node name -> solved (x, y) along the path to `node` (explorations skipped)."""
        return {n.node: n.xy for n in self.path(node) if n.kind is not BranchKind.EXPLORATION}

    def path_outlines(self, node: TreeNode | None = None) -> dict[str, Any]:
        """Graph node name -> outline of the object solutions along the path that have one."""
        return {
            n.node: n.outline
            for n in self.path(node)
            if n.outline is not None and n.kind is not BranchKind.EXPLORATION
        }

    def move_current(self, xy: XY, reason: str) -> None:
        """Re-place the current waypoint branch at `xy` (its solution re-solved on a map that
        now shows the first one out of reach); later levels are solved from the new point."""
        node = self.current
        if not node.is_waypoint or node.kind is not BranchKind.SOLUTION:
            raise GcvlnError(f"only a waypoint solution can be moved, not {node.node}")
        if node.id in self._solved:
            raise GcvlnError(f"{node.node} was already solved on from; it cannot move now")
        moved = replace(node, xy=(float(xy[0]), float(xy[1])))
        self._nodes[node.id] = moved
        self.current = moved
        self._record(
            "moved", node.level, node.node, node.id, reason=reason, xy=[round(v, 4) for v in xy]
        )

    def _next_index(self, node: TreeNode) -> int:
        # An exploration branch solves the same graph node again from its frontier point.
        return node.level if node.kind is BranchKind.EXPLORATION else node.level + 1

    def current_node_to_solve(self) -> str | None:
        """The graph node to solve next from the current branch; None when the search is over
        or the current branch has been solved already (ask next_target)."""
        if self._done is not None or self.current.id in self._solved:
            return None
        index = self._next_index(self.current)
        return self.order[index] if index < len(self.order) else None

    @property
    def level_to_solve(self) -> int:
        return self._next_index(self.current)

    def best_leaf(self) -> TreeNode:
        """The deepest waypoint reached (visited), the better-scored one on a tie."""
        reached = [
            n
            for n in self._nodes.values()
            if n.is_waypoint
            and n.kind is not BranchKind.EXPLORATION
            and self._status[n.id] in (Status.VISITED, Status.DEAD_END)
        ]
        return max(reached, key=lambda n: (n.level, n.score, -n.id))

    # -- inputs ------------------------------------------------------------------------
    def add_solutions(
        self, level: int, solutions: Sequence[Any], frontiers: Sequence[Any] = ()
    ) -> list[TreeNode]:
        """Attach the solutions of order[level] (best first; anything with .xy or an (x, y))
        and frontier points to explore, as children of the current branch."""
        expected = self.level_to_solve
        if self._done is not None:
            raise GcvlnError("the navigation search is over; no more solutions can be added")
        if level != expected:
            raise GcvlnError(
                f"solutions for level {level} given, the current branch solves level {expected}"
            )
        if self.current.id in self._solved:
            raise GcvlnError(f"level {level} was already solved from this branch")
        self._solved.add(self.current.id)
        name = self.order[level]
        items = list(solutions)
        if self.config.ablation is Ablation.RANDOM_SOLUTION_ORDER and len(items) > 1:
            items = [items[i] for i in self._rng.permutation(len(items))]
        allowed = max(0, self.config.tree.exploration_branches - self._explorations_on_path(level))
        added: list[TreeNode] = []
        for rank, sol in enumerate(items):
            added.append(
                self._attach(
                    level,
                    name,
                    _xy_of(sol),
                    BranchKind.SOLUTION,
                    _score_of(sol),
                    rank,
                    getattr(sol, "outline", None),
                )
            )
        for rank, frontier in enumerate(list(frontiers)[:allowed]):
            added.append(
                self._attach(level, name, _xy_of(frontier), BranchKind.EXPLORATION, 0.0, rank)
            )
        self._record(
            "solved",
            level,
            name,
            self.current.id,
            solutions=len(items),
            explorations=len(added) - len(items),
            branches=[n.id for n in added],
        )
        return added

    def fail_current(self, reason: str) -> None:
        """The current branch cannot be used (e.g. the robot cannot reach it): back off it."""
        node = self.current
        self._status[node.id] = Status.FAILED
        for child in self._children[node.id]:
            if self._status[child] is Status.UNEXPLORED:
                self._status[child] = Status.DROPPED
        self._solved.add(node.id)
        self._record("failed", node.level, node.node, node.id, reason=reason)

    def fail_back_to(self, branch: TreeNode, reason: str) -> None:
        """The current branch is wrong from `branch` (a node on it) down: a room it entered
        turned out to be another room. That node and the ones below it fail, and the search
        goes on from its siblings (the room's next candidate, or the frontiers found beside
        it: an exploration above it on the path stays)."""
        path = self.path()
        target = next((n for n in path if n.id == branch.id), None)
        if target is None:
            raise GcvlnError(f"branch {branch.id} ({branch.node}) is not on the current branch")
        for n in path[path.index(target) :]:
            self._status[n.id] = Status.FAILED
            for child in self._children[n.id]:
                if self._status[child] is Status.UNEXPLORED:
                    self._status[child] = Status.DROPPED
            self._solved.add(n.id)
        self.current = target
        self._record("failed", target.level, target.node, target.id, reason=reason)

    # -- decisions ---------------------------------------------------------------------
    def next_target(self, budget_exceeded: bool = False) -> Decision:
        """The next decision; a Done is final and repeated on later calls."""
        if self._done is not None:
            return self._done
        here = self.current
        if self._status[here.id] is Status.VISITED and self._next_index(here) >= len(self.order):
            return self._finish(here, "reached_goal")
        if budget_exceeded or self.expansions >= self.config.tree.max_expansions:
            return self._finish(self.best_leaf(), "search_bound")
        if self._status[here.id] is Status.VISITED:
            if here.id not in self._solved:
                raise GcvlnError(
                    f"level {self.level_to_solve} ({self.order[self.level_to_solve]}) has not "
                    "been solved from the current branch: call add_solutions first"
                )
            child = self._first_unexplored(here)
            if child is not None:
                return self._advance(child)
            no_solution = not self._children[here.id]
            reason = (
                f"no solution for {self.order[self._next_index(here)]}"
                if no_solution
                else "every branch below failed"
            )
            self._status[here.id] = Status.DEAD_END
            self._record("dead_end", here.level, here.node, here.id, reason=reason)
        else:
            reason = "branch failed"
        return self._backtrack(here, reason)

    # -- internals ---------------------------------------------------------------------
    def _attach(
        self,
        level: int,
        name: str,
        xy: XY,
        kind: BranchKind,
        score: float,
        rank: int,
        outline: Any = None,
    ) -> TreeNode:
        node = TreeNode(
            len(self._nodes),
            level,
            name,
            xy,
            self.current.id,
            kind,
            score,
            self.is_waypoint(name),
            rank,
            outline,
        )
        self._nodes[node.id] = node
        self._children[node.id] = []
        self._children[self.current.id].append(node.id)
        self._status[node.id] = Status.UNEXPLORED
        return node

    def _explorations_on_path(self, level: int) -> int:
        return sum(1 for n in self.path() if n.kind is BranchKind.EXPLORATION and n.level == level)

    def _first_unexplored(self, node: TreeNode) -> TreeNode | None:
        for i in self._children[node.id]:
            if self._status[i] is Status.UNEXPLORED:
                return self._nodes[i]
        return None

    def _advance(self, node: TreeNode) -> Advance:
        self._status[node.id] = Status.VISITED
        self.current = node
        self.expansions += 1
        self._prune(node)
        exploring = node.kind is BranchKind.EXPLORATION
        drive = node.xy if node.is_waypoint or exploring else None
        self._record(
            "explore" if exploring else "advance",
            node.level,
            node.node,
            node.id,
            xy=[round(node.xy[0], 4), round(node.xy[1], 4)],
            rank=node.rank,
        )
        return Advance(node, drive, exploring)

    def _backtrack(self, dead: TreeNode, reason: str) -> Decision:
        cursor = self._nodes[dead.parent] if dead.parent is not None else None
        while cursor is not None:
            sibling = self._first_unexplored(cursor)
            if sibling is not None:
                self._status[sibling.id] = Status.VISITED
                self.current = sibling
                self.expansions += 1
                self._prune(sibling)
                drive = self.drive_point(sibling)
                self._record(
                    "backtrack",
                    sibling.level,
                    sibling.node,
                    sibling.id,
                    from_id=dead.id,
                    from_level=dead.level,
                    reason=reason,
                    xy=[round(drive[0], 4), round(drive[1], 4)],
                )
                return Backtrack(sibling, dead, drive, reason)
            cursor = self._nodes[cursor.parent] if cursor.parent is not None else None
        return self._finish(self.best_leaf(), "exhausted")

    def drive_point(self, node: TreeNode | None = None) -> XY:
        """Where the robot stands for `node` (default: the current branch): the node itself if
        a waypoint or frontier, else the deepest waypoint on its path (objects are not driven
        to). The place to search from and to measure r_max from."""
        for n in reversed(self.path(node)):
            if n.is_waypoint or n.kind is BranchKind.EXPLORATION:
                return n.xy
        return self.root.xy

    def _prune(self, node: TreeNode) -> None:
        ablation = self.config.ablation
        if ablation is Ablation.NO_BACKTRACKING:
            keep_level = None  # drop every unexplored branch, siblings too
        elif ablation is Ablation.SIMPLIFY_TREE:
            keep_level = node.level  # siblings of the new branch survive, earlier levels not
        else:
            return
        dropped = [
            i
            for i, s in self._status.items()
            if s is Status.UNEXPLORED and (keep_level is None or self._nodes[i].level < keep_level)
        ]
        for i in dropped:
            self._status[i] = Status.DROPPED
        if dropped:
            self._record("dropped", node.level, node.node, node.id, dropped=dropped)

    def _finish(self, node: TreeNode, reason: str) -> Done:
        self._done = Done(node, node.xy, reason)
        self._record("done", node.level, node.node, node.id, reason=reason)
        return self._done

    def _record(self, kind: str, level: int, node: str, tree_id: int | None, **detail: Any) -> None:
        event = TreeEvent(len(self.events), kind, level, node, tree_id, detail)
        self.events.append(event)
        log.debug("tree %s", event.to_json())

    def to_json(self) -> dict[str, Any]:
        return {
            "nodes": [{**n.to_json(), "status": self._status[n.id].value} for n in self.nodes],
            "events": [e.to_json() for e in self.events],
            "expansions": self.expansions,
            "result": None
            if self._done is None
            else {"reason": self._done.reason, "node": self._done.node.id},
        }
