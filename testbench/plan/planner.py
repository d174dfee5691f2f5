"""GC-VLN on a scenario's fully known map: no driving, no perception (`testbench plan`).

The method runs unchanged (graph constraint K, topological sort, P1 per waypoint, object
nodes from candidates, the navigation tree with backtracking), with ground truth in place of
perception: every object of the layout is a candidate (label matched by the agent's label
matcher), rooms are candidates at their rectangle's centre, and a point is reachable when its
cell is free on the inflated ground-truth grid and connected to the start. r_max applies as in
a run, measured from where the robot stands (the deepest waypoint or frontier on the branch)
to a candidate's outline (its centre when it has none):
objects farther away are not "seen", and the tree explores toward them along the stage's
direction (frontier branches: P1 of the stage's own direction constraint), as the agent
would. The goal distance is geodesic on that grid (Euclidean only if the grid has no path).
World frame, metres.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy import ndimage

from gcvln.agent_rooms import room_key
from gcvln.config import AgentConfig
from gcvln.geometry.outline import Outline
from gcvln.graph import (
    BoundConstraint,
    ConstraintType,
    GraphConstraint,
    NodeKind,
    build_graph_constraint,
    sort_graph_constraint,
)
from gcvln.instruction.graph import InstructionGraph
from gcvln.perception import make_label_matcher
from gcvln.ports import LabelMatcher
from gcvln.solver import (
    ClearanceField,
    ObjectCandidate,
    direction_frontiers,
    make_waypoint_solver,
    solve_node,
)
from gcvln.tree import BranchKind, Done, NavigationTree
from testbench.errors import BadInputError
from testbench.scenario import Scenario
from testbench.world.ground_truth import GroundTruth
from testbench.world.layout import Layout

log = logging.getLogger(__name__)

XY = tuple[float, float]


@dataclass(frozen=True)
class SolveRecord:
    """One solve: the graph node, the tree branch it was solved from, its bound constraints."""

    node: str
    from_tree_id: int
    constraints: tuple[BoundConstraint, ...]
    solutions: tuple[XY, ...]
    origin_xy: XY = (0.0, 0.0)  # where the robot stood: r_max is measured from here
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


def object_candidates(layout: Layout) -> list[ObjectCandidate]:
    """Every object a detector could see (door frames included), with its true label."""
    return [
        ObjectCandidate(
            o.centre_xy,
            o.label,
            1.0,
            1,
            o.name,
            Outline(o.centre_xy, (0.5 * o.size_m[0], 0.5 * o.size_m[1]), o.yaw_rad),
        )
        for o in layout.all_objects
    ]


def room_candidates(layout: Layout) -> list[ObjectCandidate]:
    """Rooms as candidates at their centres, labelled with their names, outlined by their
    rectangles (the search range reaches a room's near side)."""
    out = []
    for room in layout.rooms:
        rect = Outline.from_box(room.min_xy[0], room.max_xy[0], room.min_xy[1], room.max_xy[1])
        name = room.name.replace("_", " ")
        out.append(ObjectCandidate(rect.centre, name, 1.0, 1, room.name, rect))
    return out


def reachable_predicate(truth: GroundTruth, start_xy: XY) -> Any:
    """(N, 2) points -> free on the inflated grid and connected to the start's cell."""
    labels, _ = ndimage.label(truth.free)
    cell = truth.snap(start_xy)
    if cell is None:
        raise BadInputError(f"the start {start_xy} is not in free space on the ground-truth grid")
    component = labels == labels[cell]

    def reachable(points: np.ndarray) -> np.ndarray:
        return truth.frame.sample(component, points, False)

    return reachable


def plan_scenario(
    scenario: Scenario,
    graph: InstructionGraph,
    config: AgentConfig | None = None,
    matcher: LabelMatcher | None = None,
) -> PlanResult:
    """Run the method on the scenario's known map for an instruction graph."""
    cfg = config or scenario.agent_config()
    layout = scenario.layout()
    truth = scenario.ground_truth()
    match = matcher or make_label_matcher(cfg)
    start = (float(scenario.robot.start.at[0]), float(scenario.robot.start.at[1]))
    yaw = math.radians(float(scenario.robot.start.yaw))
    reachable = reachable_predicate(truth, start)
    clearance = ClearanceField.from_obstacles(truth.frame, truth.occupied)
    objects, rooms = object_candidates(layout), room_candidates(layout)

    k = build_graph_constraint(graph, cfg)
    unseen = _unseen_nodes(k, objects, rooms, match)
    if unseen:
        k = _relax_unseen(k, unseen)
    order = sort_graph_constraint(k)
    tree = NavigationTree(order, lambda n: k.node(n).kind is NodeKind.WAYPOINT, start, cfg)
    solver = make_waypoint_solver(cfg)
    solves: list[SolveRecord] = []
    calls = 0
    while True:
        name = tree.current_node_to_solve()
        if name is not None:
            coords = tree.path_coords()
            node = k.node(name)
            robot = tree.drive_point()
            frontiers: list[Any] = []
            if name in unseen:
                # Nothing in this world can ever be seen as it: stand it where the robot is.
                bound = k.bind(name, coords, yaw)
                found: list[Any] = [robot]
            else:
                result = solve_node(
                    k,
                    name,
                    coords,
                    yaw,
                    robot,
                    cfg,
                    solver,
                    reachable,
                    objects,
                    rooms,
                    match,
                    cfg.seed + calls,
                    tree.path_outlines(),
                    clearance if tree.level_to_solve == len(order) - 1 else None,
                    clearance,
                )
                calls += 1
                bound, found = result.constraints, list(result.solutions)
                if not found and node.kind is NodeKind.OBJECT:
                    frontiers = direction_frontiers(
                        k, node.stage, coords, yaw, robot, cfg, reachable, cfg.seed + calls
                    )
                    calls += 1
            solves.append(
                SolveRecord(
                    name,
                    tree.current.id,
                    bound,
                    tuple(_xy(s) for s in found),
                    origin_xy=robot,
                    relaxed=name in unseen,
                )
            )
            tree.add_solutions(tree.level_to_solve, found, frontiers)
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
        k=k,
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
    )


def _xy(solution: Any) -> XY:
    xy = getattr(solution, "xy", solution)
    return (float(xy[0]), float(xy[1]))


def _unseen_nodes(
    k: GraphConstraint,
    objects: list[ObjectCandidate],
    rooms: list[ObjectCandidate],
    match: LabelMatcher,
) -> set[str]:
    out = set()
    for node in k.nodes:
        if node.kind is not NodeKind.OBJECT or node.ref is None:
            continue
        if node.ref.room and room_key(node.ref.name) is None:
            # As in a run: a room the marker prior does not know (hall, corridor ...) cannot be
            # located from what a detector sees, whatever the layout calls its rooms.
            log.warning(
                "%s ('%s'): no marker objects locate this room; its constraints are relaxed "
                "to type 4",
                node.name,
                node.ref.name,
            )
            out.add(node.name)
            continue
        pool = rooms if node.ref.room else objects
        if not any(match.matches(node.ref.name, c.label) for c in pool):
            log.warning(
                "%s ('%s'): nothing in this world can be seen as it; its constraints are "
                "relaxed to type 4",
                node.name,
                node.ref.name,
            )
            out.add(node.name)
    return out


def _relax_unseen(k: GraphConstraint, unseen: set[str]) -> GraphConstraint:
    """K with every constraint on or from an unseen node replaced by type 4."""
    constraints = tuple(
        c.with_type(ConstraintType.ANY)
        if c.ctype is not ConstraintType.ANY and (c.child in unseen or set(c.parents) & unseen)
        else c
        for c in k.constraints
    )
    return GraphConstraint(k.graph, k.nodes, k.edges, constraints, k.ablation)


def _goal_distance(truth: GroundTruth, final: XY, goal: XY) -> tuple[float, str]:
    d = truth.geodesic_distance(final, goal)
    if math.isfinite(d):
        return d, "geodesic"
    return math.hypot(final[0] - goal[0], final[1] - goal[1]), "euclidean"
