"""GC-VLN on a scenario's fully known map: no driving, no perception (`testbench plan`).

The method runs unchanged: the graph constraint K, the topological sort, the navigation tree
with backtracking and the agent's own `NodeSolver` (gcvln.agent.node_solver), on a known map
(testbench.plan.known_map) in place of the agent's perception: every object of the layout is a
candidate, rooms are inferred from their marker objects, a point is reachable as on the agent's
map (free, clear of the inflated obstacles, connected to the robot, within the travel bound).
The robot stands where the tree's branch puts it (the deepest waypoint or frontier on it); a
node nothing in this world can be seen as is relaxed, as the agent relaxes a node its
detector's vocabulary cannot name. So the plan shows what the agent would solve on a map where
everything is seen. The goal distance is geodesic on the ground-truth grid (Euclidean only if
the grid has no path). World frame, metres.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field
from typing import Any

from gcvln.agent.events import EventLog
from gcvln.agent.node_solver import NodeSolver, Outcome, unlocatable_nodes
from gcvln.config import AgentConfig
from gcvln.graph import (
    BoundConstraint,
    GraphConstraint,
    NodeKind,
    build_graph_constraint,
    sort_graph_constraint,
)
from gcvln.instruction.graph import InstructionGraph
from gcvln.perception import make_label_matcher
from gcvln.ports import LabelMatcher
from gcvln.tree import BranchKind, Done, NavigationTree
from testbench.errors import BadInputError
from testbench.plan.known_map import KnownMapView, object_candidates
from testbench.scenario import Scenario
from testbench.world.ground_truth import GroundTruth

log = logging.getLogger(__name__)

XY = tuple[float, float]


@dataclass(frozen=True)
class SolveRecord:
    """One solve: the graph node, the tree branch it was solved from, its bound constraints."""

    node: str
    from_tree_id: int
    constraints: tuple[BoundConstraint, ...]
    solutions: tuple[XY, ...]
    origin_xy: XY = (0.0, 0.0)  # the node's parent (a waypoint's stage start): r_max's centre
    relaxed: bool = False


@dataclass
class PlanResult:
    """What `testbench plan` reports and draws."""

    scenario: str
    graph: InstructionGraph
    k: GraphConstraint
    order: list[str]
    tree: NavigationTree
    done: Done
    waypoints: list[XY]
    goal_xy: XY
    goal_radius_m: float
    goal_distance_m: float
    goal_distance_kind: str
    solves: list[SolveRecord] = field(default_factory=list)
    unseen: list[str] = field(default_factory=list)
    relaxed: dict[str, str] = field(default_factory=dict)  # node -> why, as the solver logs it

    @property
    def final_xy(self) -> XY:
        return self.waypoints[-1]

    @property
    def success(self) -> bool:
        return self.goal_distance_m <= self.goal_radius_m

    def to_json(self) -> dict[str, Any]:
        return {
            "scenario": self.scenario,
            "graph": self.graph.to_json(),
            "order": self.order,
            "waypoints": [[round(x, 4), round(y, 4)] for x, y in self.waypoints],
            "final": [round(self.final_xy[0], 4), round(self.final_xy[1], 4)],
            "goal_distance": round(self.goal_distance_m, 4)
            if math.isfinite(self.goal_distance_m)
            else None,
            "goal_distance_kind": self.goal_distance_kind,
            "goal_radius": self.goal_radius_m,
            "success": self.success,
            "stop_reason": self.done.reason,
            "unseen": self.unseen,
            "tree": self.tree.to_json(),
        }


def plan_scenario(
    scenario: Scenario,
    graph: InstructionGraph,
    config: AgentConfig | None = None,
    matcher: LabelMatcher | None = None,
) -> PlanResult:
    """Run the method on the scenario's known map for an instruction graph."""
    cfg = config or scenario.agent_config()
    truth = scenario.ground_truth()
    match = matcher or make_label_matcher(cfg)
    start = (float(scenario.robot.start.at[0]), float(scenario.robot.start.at[1]))
    if truth.snap(start) is None:
        raise BadInputError(f"the start {start} is not in free space on the ground-truth grid")
    yaw = math.radians(float(scenario.robot.start.yaw))
    view = KnownMapView(truth, object_candidates(scenario.layout()), match, cfg.rooms.margin_m)

    k = build_graph_constraint(graph, cfg)
    order = sort_graph_constraint(k)
    unseen = unlocatable_nodes(
        k, match, view.labels, passages_located=cfg.rooms.locate_passages,
        left_rooms_located=cfg.rooms.segments and cfg.rooms.trust_motion,
    )  # fmt: skip
    solver = NodeSolver(
        k, cfg, match, view, truth.footprint_radius_m, EventLog(), unseen, start_yaw_rad=yaw
    )
    tree = NavigationTree(order, lambda n: solver.k.node(n).kind is NodeKind.WAYPOINT, start, cfg)
    solves: list[SolveRecord] = []
    while True:
        name = tree.current_node_to_solve()
        if name is not None:
            got = solver.solve(name, tree, tree.drive_point())
            solves.append(
                SolveRecord(
                    name,
                    tree.current.id,
                    got.constraints,
                    tuple(_xy(s) for s in got.solutions),
                    origin_xy=got.origin_xy,
                    relaxed=got.outcome in (Outcome.RELAXED, Outcome.INSIDE_ROOM),
                )
            )
            tree.add_solutions(tree.level_to_solve, got.solutions, got.frontiers)
        decision = tree.next_target()
        if isinstance(decision, Done):
            break
    # The points the robot drives through: the path's waypoints and any frontier it explored.
    waypoints = [
        n.xy for n in tree.path(decision.node) if n.is_waypoint or n.kind is BranchKind.EXPLORATION
    ]
    goal = (float(scenario.goal.at[0]), float(scenario.goal.at[1]))
    distance, kind = _goal_distance(truth, waypoints[-1], goal)
    return PlanResult(
        scenario=scenario.name,
        graph=graph,
        k=solver.k,
        order=order,
        tree=tree,
        done=decision,
        waypoints=waypoints,
        goal_xy=goal,
        goal_radius_m=float(scenario.goal.radius),
        goal_distance_m=distance,
        goal_distance_kind=kind,
        solves=solves,
        unseen=sorted(unseen),
        relaxed=dict(solver.relaxed),
    )


def _xy(solution: Any) -> XY:
    xy = getattr(solution, "xy", solution)
    return (float(xy[0]), float(xy[1]))


def _goal_distance(truth: GroundTruth, final: XY, goal: XY) -> tuple[float, str]:
    d = truth.geodesic_distance(final, goal)
    if math.isfinite(d):
        return d, "geodesic"
    return math.hypot(final[0] - goal[0], final[1] - goal[1]), "euclidean"
