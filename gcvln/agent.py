"""GC-VLN as a step-able agent (paper, Algorithm 1): observations in, velocity commands out.

At construction the instruction is decomposed once into stages, the graph constraint K is built
(with the config's ablation) and sorted. Then, driven by `step(Observation)` at the control rate:
scan 360 degrees at each waypoint (every frame goes into the BEV map and its object instances),
solve the next node(s) of the sort on the agent's own map (objects from the fused instances via
the label matcher, waypoints with P1 over the reachable domain), grow the navigation tree, and
drive to its decision (advance, explore a frontier, backtrack) with the FMM planner and the path
follower; stop at the last waypoint (`Stop("stopped")`) or, when the search bound is hit, at the
best leaf (`Stop("search_bound")`). Odom frame throughout (the robot's start pose); the agent
reads no ground truth and no wall clock (wall time only measures its own planning latency).

Project choices (method.md leaves them open), each logged as an event when it applies:
- A room node the prior of `agent_rooms` does not know, or an object name the detector's closed
  vocabulary (when it has one) cannot see, is relaxed: its constraints become type 4 and its
  "solution" is the stage's start. A known room is solved as the centre of its marker objects;
  if the stage starts inside that room it is relaxed the same way ("walk across the kitchen").
- A waypoint whose constraints carry no term at all (type 4 only: unknown direction and no
  constraining object) stays at its parent: P1's objective is flat there, so no point is better
  than standing still and letting the next stage's constraints act.
- A new place is scanned unless a scan was made within `scan_skip_m` of it.
"""

from __future__ import annotations

import dataclasses
import enum
import logging
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from gcvln.agent_explore import Frontier, ReachableDomain, frontier_points, reachable_domain
from gcvln.agent_perception import Perception
from gcvln.agent_rooms import room_key, room_markers, room_region
from gcvln.agent_scan import ScanBehaviour
from gcvln.agent_views import (
    BacktrackView,
    ObjectView,
    PlanView,
    RegionView,
    WaypointView,
    region_outlines,
)
from gcvln.config import AgentConfig
from gcvln.errors import GcvlnError
from gcvln.geometry.outline import Outline, fit_outline
from gcvln.graph import (
    ConstraintType,
    GraphConstraint,
    NodeKind,
    build_graph_constraint,
    sort_graph_constraint,
    waypoint_name,
)
from gcvln.graph.library import BoundConstraint, Constraint, EdgeRole
from gcvln.graph.terms import InsideBoxTerm
from gcvln.instruction.base import Decomposer
from gcvln.instruction.factory import make_decomposer
from gcvln.instruction.graph import InstructionGraph
from gcvln.mapping.objects import ObjectInstance
from gcvln.perception import make_label_matcher
from gcvln.planning.navigator import LocalNavigator, NavStatus
from gcvln.ports import Detector, LabelMatcher
from gcvln.solver import (
    ClearanceField,
    ObjectCandidate,
    make_waypoint_solver,
    solve_object,
    solve_waypoint,
)
from gcvln.solver.line_of_sight import add_line_of_sight
from gcvln.solver.problem import WaypointSolution
from gcvln.tree import Advance, Backtrack, BranchKind, Done, NavigationTree, TreeNode
from gcvln.types import Observation, Pose2D, RobotSpec, Stop, Twist

log = logging.getLogger(__name__)

XY = tuple[float, float]


class Mode(str, enum.Enum):
    START = "start"
    SCAN = "scan"
    DRIVE = "drive"
    FINAL = "final"  # driving to the best leaf after the search bound
    STOPPED = "stopped"


@dataclass(frozen=True)
class _DriveTask:
    goal_xy: XY
    purpose: str  # waypoint | explore | backtrack | final
    node: str
    then: str  # scan | solve | stop


@dataclass(frozen=True)
class Budget:
    """The agent's own limits (simulated seconds, metres driven); None = unbounded."""

    time_s: float | None = None
    distance_m: float | None = None

    @classmethod
    def from_limits(
        cls, time_limit_s: float | None, distance_limit_m: float | None, fraction: float
    ) -> Budget:
        """config.budget_fraction of the scenario's limits (method.md section 6)."""
        return cls(
            None if time_limit_s is None else fraction * time_limit_s,
            None if distance_limit_m is None else fraction * distance_limit_m,
        )


class GcvlnAgent:
    """Algorithm 1 over the agent's ports. See the module docstring for the behaviour.

    instruction: the text (or pass `graph`, an already decomposed InstructionGraph);
    detector: the Detector port; matcher: a LabelMatcher (default: config.label_matcher);
    decomposer: a Decomposer or its name (rules | llm); budget: the agent's time and distance
    budget (already scaled, see Budget.from_limits); known_labels: the detector's closed
    vocabulary when it has one (None for an open-vocabulary detector).
    Raises InstructionError when the instruction has no stage, GcvlnError on a bad graph.
    """

    kind = "gcvln"
    needs_camera = True

    def __init__(
        self,
        instruction: str,
        robot: RobotSpec,
        detector: Detector,
        config: AgentConfig | None = None,
        matcher: LabelMatcher | None = None,
        decomposer: Decomposer | str = "rules",
        budget: Budget | None = None,
        known_labels: Sequence[str] | None = None,
        graph: InstructionGraph | None = None,
    ) -> None:
        self.config = config or AgentConfig()
        self.robot = robot
        self.instruction = instruction
        self.budget = budget or Budget()
        self.matcher = matcher or make_label_matcher(self.config)
        if graph is None:
            dec = make_decomposer(decomposer) if isinstance(decomposer, str) else decomposer
            graph = dec.decompose(instruction)
        self.graph = graph
        self.k: GraphConstraint = build_graph_constraint(graph, self.config)
        self.order = sort_graph_constraint(self.k)
        self._events: list[dict[str, Any]] = []
        self._now_s = 0.0
        self._relaxed: dict[str, str] = {}
        self._room_bounds: dict[int, tuple[float, float, float, float]] = {}  # stage -> box
        prompts: list[str] = []
        for node in self.k.nodes:
            if node.kind is not NodeKind.OBJECT or node.ref is None:
                continue
            ref = node.ref
            if ref.room:
                markers = room_markers(ref.name)
                if not markers:
                    self._relax(node.name, f"room '{ref.name}' has no object prior: type 4")
                prompts.extend(markers)
            elif known_labels is not None and not any(
                self.matcher.matches(ref.name, label) for label in known_labels
            ):
                self._relax(node.name, f"no detector label names '{ref.name}': type 4")
            else:
                prompts.append(ref.name)
        self.perception = Perception(self.config, robot, detector, self.matcher, prompts)
        self.nav = LocalNavigator(robot, self.config)
        self.scan = ScanBehaviour(robot, self.config.scan_views)
        self.solver = make_waypoint_solver(self.config)
        self.tree: NavigationTree | None = None
        self.mode = Mode.START
        self.planning_ms: list[float] = []
        self.start_yaw_rad = 0.0
        self.driven_m = 0.0
        self._last_pose: Pose2D | None = None
        self._task: _DriveTask | None = None
        self._stop_reason = "stopped"
        self._scans: list[XY] = []
        self._tree_events_seen = 0
        self._regions: list[RegionView] = []
        self._done: Done | None = None
        self._instance_of: dict[int, Any] = {}  # tree branch id -> object instance id
        self._resolved: set[int] = set()  # waypoint branches already re-solved once
        self._obstacle_cache: tuple[int, ClearanceField] | None = None  # (map version, field)
        self._refinements = 0
        self._emit(
            "decomposed",
            f"{len(graph.stages)} stages, order {' '.join(self.order)}",
            graph=graph.to_json(),
            order=self.order,
        )

    # -- the control step -------------------------------------------------------------------
    def step(self, observation: Observation) -> Twist | Stop:
        self._now_s = observation.stamp_s
        frame_stamp: float | None = None
        if observation.frame is not None:
            self.perception.integrate(observation.frame)
            frame_stamp = observation.frame.stamp_s
        if self.mode is Mode.STOPPED:
            return Stop(self._stop_reason)
        if observation.pose is None:
            return Twist()  # the pose sensor is silent: hold still
        pose = observation.pose.pose
        if self._last_pose is not None:
            self.driven_m += pose.distance_to(self._last_pose)
        self._last_pose = pose
        t = observation.stamp_s
        if self.tree is None:
            self._start(pose, t)
        if self.mode not in (Mode.FINAL, Mode.STOPPED) and self._over_budget():
            assert self.tree is not None
            self.nav.cancel()
            self._take(self.tree.next_target(budget_exceeded=True), pose, t)
        out = self._act(pose, frame_stamp, t)
        self._drain_tree()
        return out

    def _act(self, pose: Pose2D, frame_stamp: float | None, t: float) -> Twist | Stop:
        for _ in range(8):  # a mode change may need the new mode's first command
            mode = self.mode
            if mode is Mode.STOPPED:
                return Stop(self._stop_reason)
            if mode is Mode.SCAN:
                cmd = self.scan.step(pose, frame_stamp, t)
                if cmd is not None:
                    return self.nav.follower.drive(cmd, t)
                blocked = " (ended early: blocked, cannot turn here)" if self.scan.blocked else ""
                self._emit("scan_done", f"scan done at ({pose.x:.2f}, {pose.y:.2f}){blocked}",
                           turned_deg=round(math.degrees(self.scan.turned_rad), 1),
                           objects=len(self.perception.confirmed()),
                           blocked=self.scan.blocked,
                           level="warning" if self.scan.blocked else "info")  # fmt: skip
                self._decide(pose, t)
                continue
            if mode in (Mode.DRIVE, Mode.FINAL):
                out = self._drive(pose, t)
                if out is not None:
                    return out
                continue
            return self.nav.follower.brake(t)
        return self.nav.follower.brake(t)

    def _start(self, pose: Pose2D, t: float) -> None:
        self.start_yaw_rad = pose.yaw
        self.tree = NavigationTree(
            self.order, lambda n: self.k.node(n).kind is NodeKind.WAYPOINT, (pose.x, pose.y),
            self.config,
        )  # fmt: skip
        self._begin_scan(pose, t)

    def _over_budget(self) -> bool:
        b = self.budget
        return (b.time_s is not None and self._now_s >= b.time_s) or (
            b.distance_m is not None and self.driven_m >= b.distance_m
        )

    def _hard_limit(self) -> bool:
        """Half-way between the budget and the scenario's limit: the final drive ends here."""
        frac = self.config.budget_fraction
        extra = 0.5 * (1.0 - frac) / frac if frac > 0 else 0.0
        b = self.budget
        return (b.time_s is not None and self._now_s >= b.time_s * (1.0 + extra)) or (
            b.distance_m is not None and self.driven_m >= b.distance_m * (1.0 + extra)
        )

    # -- behaviours ---------------------------------------------------------------------------
    def _begin_scan(self, pose: Pose2D, t: float) -> None:
        self._scans.append((pose.x, pose.y))
        self.scan.start(pose, t)
        self.mode = Mode.SCAN
        self._emit(
            "scan", f"scanning {self.config.scan_views} views at ({pose.x:.2f}, {pose.y:.2f})"
        )

    def _drive_to(self, task: _DriveTask) -> None:
        self._task = task
        final = task.purpose in ("final", "refine") or (
            self.tree is not None and self.tree.current.level == len(self.order) - 1
        )
        tol = self.config.final_tolerance_m if final else self.config.waypoint_tolerance_m
        follower = self.nav.follower
        follower.params = dataclasses.replace(follower.params, goal_tolerance_m=tol)
        self.nav.set_goal(task.goal_xy)
        self.mode = Mode.FINAL if task.purpose == "final" else Mode.DRIVE
        self._emit("drive", f"{task.purpose} -> {task.node} at ({task.goal_xy[0]:.2f}, "
                   f"{task.goal_xy[1]:.2f})", xy=list(task.goal_xy),
                   purpose=task.purpose)  # fmt: skip

    def _drive(self, pose: Pose2D, t: float) -> Twist | None:
        task = self._task
        assert task is not None and self.tree is not None
        if self.mode is Mode.FINAL and self._hard_limit():
            self._stop("search_bound", "the final drive reached the hard limit")
            return None
        nav = self.nav.step(pose, t, self.perception.map.grid)
        if nav.status in (NavStatus.DRIVING, NavStatus.RECOVERING, NavStatus.WAITING):
            return nav.twist
        gap = math.dist((pose.x, pose.y), task.goal_xy)
        arrived = nav.status is NavStatus.REACHED or (
            nav.status is NavStatus.UNREACHABLE and gap <= self.config.waypoint_accept_m
        )
        self.nav.cancel()
        if task.purpose == "final":
            self._stop("search_bound", f"stopped at the best leaf ({gap:.2f} m from it)")
            return None
        if not arrived:
            reason = "stuck" if nav.status is NavStatus.FAILED else "unreachable"
            self._emit("drive_failed", f"{task.node}: {reason}, {gap:.2f} m short", level="warning")
            if task.purpose == "waypoint" and self._accept_here(pose):
                arrived = True
            elif reason == "unreachable" and task.purpose == "waypoint" and self._resolve(pose):
                return None
            else:
                self.tree.fail_current(f"{reason} ({gap:.2f} m short)")
                self._decide(pose, t)
                return None
        self._emit("arrived", f"at {task.node} ({gap:.2f} m)", purpose=task.purpose)
        last = self.tree.current.level == len(self.order) - 1
        if last and task.purpose in ("waypoint", "backtrack", "refine") and self._refine(pose):
            return None
        if task.then == "scan" and not last and not self._scanned_near(pose):
            self._begin_scan(pose, t)
        else:
            self._decide(pose, t)
        return None

    def _refine(self, pose: Pose2D) -> bool:
        """Re-solve the last waypoint with its objects where the map now puts them (the approach
        saw them closer and fuller); drive there if it moved. True when a drive started."""
        assert self.tree is not None
        if self._refinements >= self.config.final_refinements:
            return False
        self._refinements += 1
        current = self.tree.current
        coords = dict(self.tree.path_coords())
        outlines = dict(self.tree.path_outlines())
        by_id = {i.instance_id: i for i in self.perception.map.objects.all_instances()}
        for branch in self.tree.path(current):
            inst = by_id.get(self._instance_of.get(branch.id, -1))
            if inst is not None:
                xy = inst.footprint_centre_xy
                coords[branch.node] = (float(xy[0]), float(xy[1]))
                fitted = _outline_of(inst)
                if fitted is not None:
                    outlines[branch.node] = fitted
        sols = self._solve_again(current, coords, outlines, pose)
        if not sols:
            return False
        best = sols[0].xy
        moved = math.dist(best, (pose.x, pose.y))
        self._emit("refined", f"{current.node} re-solved at ({best[0]:.2f}, {best[1]:.2f}), "
                   f"{moved:.2f} m away", node=current.node, xy=list(best))  # fmt: skip
        if moved <= self.config.final_tolerance_m:
            return False
        self._drive_to(_DriveTask(best, "refine", current.node, "stop"))
        return True

    def _accept_here(self, pose: Pose2D) -> bool:
        """A drive to an intermediate waypoint ended short, but where the robot stands meets
        every constraint of that waypoint on the map as it is now, at least L from the stage's
        start ("go down the hallway" as far as the hallway goes): the waypoint moves here and
        counts as reached (config.accept_drive_end). True when it did."""
        tree = self.tree
        assert tree is not None
        current = tree.current
        if not self.config.accept_drive_end or not current.is_waypoint:
            return False
        if current.level == len(self.order) - 1:
            return False  # the stop itself is placed by refinement, not by where a drive ended
        here = (float(pose.x), float(pose.y))
        stage = self.k.node(current.node).stage
        coords = tree.path_coords()
        if math.dist(here, coords[waypoint_name(stage - 1)]) < self.config.exclusion_radius_m:
            return False
        constraints = self._bind_waypoint(current.node, stage, coords, tree.path_outlines())
        point = np.asarray([here])
        if any(float(c.min(point)[0]) < 0.0 for c in constraints):
            return False
        tree.move_current(here, "the drive's end meets the waypoint's constraints")
        self._emit("accepted", f"{current.node}: the drive's end ({here[0]:.2f}, {here[1]:.2f}) "
                   "meets its constraints", node=current.node, xy=list(here))  # fmt: skip
        return True

    def _resolve(self, pose: Pose2D) -> bool:
        """The waypoint being driven to is out of reach on the map as it is now (it was solved
        where the map knew nothing, e.g. behind a wall not yet seen): solve it again on this
        map, once per branch, and drive to the new solution. Its siblings were solved on the
        same stale map, so backtracking to them first would repeat the mistake. True when a
        drive started."""
        tree = self.tree
        assert tree is not None
        current = tree.current
        if not self.config.resolve_unreachable:
            return False
        if current.id in self._resolved or not current.is_waypoint:
            return False
        self._resolved.add(current.id)
        sols = self._solve_again(current, tree.path_coords(), tree.path_outlines(), pose)
        fresh = [s for s in sols if math.dist(s.xy, current.xy) > self.config.waypoint_accept_m]
        if not fresh:
            return False
        best = fresh[0].xy
        tree.move_current(best, "out of reach on the updated map")
        self._emit("resolved", f"{current.node} re-solved on the updated map at "
                   f"({best[0]:.2f}, {best[1]:.2f})", node=current.node, xy=list(best))  # fmt: skip
        self._drive_to(_DriveTask(best, "waypoint", current.node, "scan"))
        return True

    def _solve_again(
        self,
        current: TreeNode,
        coords: dict[str, XY],
        outlines: dict[str, Outline],
        pose: Pose2D,
    ) -> list[WaypointSolution]:
        """P1 for the waypoint branch being driven to, on the map as it is now (timed into
        planning_ms); [] when it has no constraint term or no solution."""
        stage = self.k.node(current.node).stage
        constraints = self._bind_waypoint(current.node, stage, coords, outlines)
        if not any(c.terms for c in constraints):
            return []
        tic = time.perf_counter()
        sols = self._solve_p1(constraints, coords[waypoint_name(stage - 1)], current.level, pose)
        self.planning_ms.append((time.perf_counter() - tic) * 1000.0)
        return sols

    def _bind_waypoint(
        self, name: str, stage: int, coords: dict[str, XY], outlines: dict[str, Outline]
    ) -> tuple[BoundConstraint, ...]:
        """K's constraints on waypoint `name`, plus the room bound of a stage that starts inside
        the room it names (room_inside_bounds)."""
        constraints = self.k.bind(name, coords, self.start_yaw_rad, outlines)
        if self.config.object_line_of_sight:
            constraints = add_line_of_sight(
                self.k, constraints, coords, self._obstacle_field(), outlines,
                self.config.line_of_sight_skip_m,
            )  # fmt: skip
        box = self._room_bounds.get(stage)
        if box is None:
            return constraints
        stay = Constraint(ConstraintType.ANY, name, (waypoint_name(stage - 1),), stage,
                          EdgeRole.WAYPOINT)  # fmt: skip
        return (*constraints, BoundConstraint(stay, (InsideBoxTerm(box),)))

    def _solve_p1(
        self, constraints: tuple[BoundConstraint, ...], origin: XY, level: int, pose: Pose2D
    ) -> list[WaypointSolution]:
        """P1 on the robot's current map: its reachable domain, and open space for the last."""
        return solve_waypoint(
            constraints, origin, self.config, self._domain(pose, origin), self.solver,
            self.config.seed + level, self._clearance(level),
        )  # fmt: skip

    def _scanned_near(self, pose: Pose2D) -> bool:
        return any(math.dist(s, (pose.x, pose.y)) <= self.config.scan_skip_m for s in self._scans)

    def _stop(self, reason: str, message: str) -> None:
        self.mode = Mode.STOPPED
        self._stop_reason = reason
        self.nav.cancel()
        self._emit("stop", message, reason=reason)

    # -- Algorithm 1: solve, grow the tree, decide -----------------------------------------
    def _decide(self, pose: Pose2D, t: float) -> None:
        tree = self.tree
        assert tree is not None
        tic = time.perf_counter()
        try:
            for _ in range(4 * len(self.order) + 8):
                if self._over_budget():
                    decision = tree.next_target(budget_exceeded=True)
                else:
                    name = tree.current_node_to_solve()
                    if name is not None:
                        self._solve(name, pose)
                        continue
                    decision = tree.next_target()
                if isinstance(decision, Advance) and decision.drive_xy is None:
                    continue  # an object: nothing to drive to, solve on
                self._take(decision, pose, t)
                return
            raise GcvlnError("the navigation tree made no driving decision")  # defensive
        finally:
            self.planning_ms.append((time.perf_counter() - tic) * 1000.0)

    def _take(self, decision: Advance | Backtrack | Done, pose: Pose2D, t: float) -> None:
        if isinstance(decision, Done):
            self._finish(decision, pose)
            return
        node = decision.node
        if isinstance(decision, Backtrack):
            then = "scan" if node.is_waypoint or node.kind is BranchKind.EXPLORATION else "solve"
            self._drive_to(_DriveTask(decision.drive_xy, "backtrack", node.node, then))
            return
        assert decision.drive_xy is not None
        purpose = "explore" if decision.exploration else "waypoint"
        self._drive_to(_DriveTask(decision.drive_xy, purpose, node.node, "scan"))

    def _finish(self, done: Done, pose: Pose2D) -> None:
        self._done = done
        if done.reason == "reached_goal":
            self._stop("stopped", f"reached the last waypoint {done.node.node}")
            return
        gap = math.dist((pose.x, pose.y), done.drive_xy)
        if gap <= self.config.waypoint_tolerance_m or self._hard_limit():
            self._stop("search_bound", f"search over ({done.reason}) at the best leaf")
            return
        self._drive_to(_DriveTask(done.drive_xy, "final", done.node.node, "stop"))

    def _solve(self, name: str, pose: Pose2D) -> None:
        tree = self.tree
        assert tree is not None
        level = tree.level_to_solve
        node = self.k.node(name)
        coords = tree.path_coords()
        if node.kind is NodeKind.WAYPOINT:
            self._solve_waypoint(name, node.stage, level, coords, pose)
        else:
            self._solve_object(name, level, coords, pose)

    def _solve_waypoint(
        self, name: str, stage: int, level: int, coords: dict[str, XY], pose: Pose2D
    ) -> None:
        assert self.tree is not None
        origin = coords[waypoint_name(stage - 1)]
        constraints = self._bind_waypoint(name, stage, coords, self.tree.path_outlines())
        self._regions = region_outlines(name, constraints, origin, self.config.r_max_m)
        if not any(c.terms for c in constraints):
            self.tree.add_solutions(level, [origin])
            self._emit("solved", f"{name}: no constraint term, stays at its parent",
                       node=name, solutions=[list(origin)])  # fmt: skip
            return
        sols = self._solve_p1(constraints, origin, level, pose)
        self.tree.add_solutions(level, sols)
        self._emit(
            "solved",
            f"{name}: {len(sols)} solutions"
            + (f", best ({sols[0].xy[0]:.2f}, {sols[0].xy[1]:.2f})" if sols else ""),
            node=name,
            types=[int(c.spec.ctype) for c in constraints],
            solutions=[s.to_json() for s in sols],
        )

    def _solve_object(self, name: str, level: int, coords: dict[str, XY], pose: Pose2D) -> None:
        assert self.tree is not None
        node = self.k.node(name)
        ref = node.ref
        assert ref is not None
        source = self.k.parents(name)[0]
        origin = coords[source]
        if name in self._relaxed:
            self.tree.add_solutions(level, [origin])
            self._emit("solved", f"{name} ({ref.name}): relaxed, at the stage's start", node=name)
            return
        constraints = self.k.bind(name, coords, self.start_yaw_rad)
        direction = self.k.stage_direction_rad(node.stage, coords, self.start_yaw_rad)
        if ref.room:
            region = room_region(ref.name, self.perception.confirmed(), self.matcher.matches)
            candidates: list[ObjectCandidate] = []
            if region is not None:
                centre, box = region
                if box[0] <= origin[0] <= box[1] and box[2] <= origin[1] <= box[3]:
                    self._relax(name, f"the stage starts inside the {ref.name}: type 4")
                    if self.config.room_inside_bounds:
                        self._room_bounds[node.stage] = box
                    self.tree.add_solutions(level, [origin])
                    return
                extent = Outline.from_box(*box)
                candidates = [
                    ObjectCandidate(centre, ref.name, 1.0, 2, f"room:{room_key(ref.name)}", extent)
                ]
        else:
            candidates = [
                ObjectCandidate(
                    (float(i.footprint_centre_xy[0]), float(i.footprint_centre_xy[1])),
                    i.label,
                    float(i.confidence),
                    int(i.sightings),
                    i.instance_id,
                    _outline_of(i),
                )
                for i in self.perception.confirmed()
            ]
        # The search range is measured from where the robot stands (as solve_node does for
        # `testbench plan`): after exploring toward it, an object beyond r_max of the stage's
        # start is in range; the search constraints themselves stay bound to the stage's start.
        travel = self.k.reference_heading_rad(node.stage, coords, self.start_yaw_rad)
        sols = solve_object(
            ref.name, constraints, candidates, self.tree.drive_point(), self.config, direction,
            ref.ordinal, self.matcher, travel_rad=travel,
            count_from_xy=self.k.reference_segment_start(node.stage, coords),
            sight=self._obstacle_field() if self.config.object_line_of_sight else None,
        )  # fmt: skip
        frontiers = self._frontiers(origin, direction, pose, travel)
        added = self.tree.add_solutions(level, sols, [f.xy for f in frontiers])
        for branch, sol in zip(added, sols, strict=False):
            self._instance_of[branch.id] = sol.candidate.instance_id
        self._emit(
            "solved",
            f"{name} ({ref.name}): {len(sols)} found, {len(frontiers)} frontiers",
            node=name,
            label=ref.name,
            solutions=[s.to_json() for s in sols],
            frontiers=[list(f.xy) for f in frontiers],
        )

    def _frontiers(
        self, origin: XY, direction: float | None, pose: Pose2D, travel_rad: float | None = None
    ) -> list[Frontier]:
        grid = self.perception.map.grid
        return frontier_points(
            grid, self._domain(pose, origin), origin, self.config.r_max_m, direction,
            list(self._scans),
            limit=self.config.exploration_branches,
            travel_heading_rad=travel_rad,
        )  # fmt: skip

    def _domain(self, pose: Pose2D, origin: XY) -> ReachableDomain:
        # Unknown space beyond the map's edge is part of the domain: grow the map over r_max.
        reach = self.config.r_max_m + 1.0
        self.perception.map.grid.ensure_covers(
            (min(origin[0], pose.x) - reach, min(origin[1], pose.y) - reach),
            (max(origin[0], pose.x) + reach, max(origin[1], pose.y) + reach),
        )
        return reachable_domain(
            self.perception.map.grid,
            (pose.x, pose.y),
            self.robot.footprint_radius_m,
            self.config.waypoint_clearance_m,
            max_travel_m=self.config.reach_travel_factor * self.config.r_max_m,
        )

    def _clearance(self, level: int) -> ClearanceField | None:
        """The map's clearance field for the last waypoint (open space counts there)."""
        if level != len(self.order) - 1 or self.config.final_open_space_per_m <= 0.0:
            return None
        return self._obstacle_field()

    def _obstacle_field(self) -> ClearanceField:
        """The clearance field of the map's obstacle cells as they are now (computed once per
        map version: one decision binds, solves and ranks with the same field)."""
        grid = self.perception.map.grid
        cached = self._obstacle_cache
        if cached is None or cached[0] != grid.version:
            cached = (grid.version, ClearanceField.from_obstacles(grid.frame, grid.occupied))
            self._obstacle_cache = cached
        return cached[1]

    def _relax(self, name: str, why: str) -> None:
        """Replace every constraint on or from `name` by type 4 (a node nobody can see)."""
        self._relaxed[name] = why
        constraints = tuple(
            c.with_type(ConstraintType.ANY)
            if (c.child == name or name in c.parents) and c.ctype is not ConstraintType.ANY
            else c
            for c in self.k.constraints
        )
        self.k = dataclasses.replace(self.k, constraints=constraints)
        log.warning("%s relaxed: %s", name, why)
        self._emit("relaxed", f"{name}: {why}", node=name, level="warning")

    # -- what the runner and recorder read ---------------------------------------------------
    def status(self) -> str:
        tree = self.tree
        if tree is None:
            return "starting"
        node = tree.current.node
        if self.mode is Mode.SCAN:
            return f"scan {self.scan.progress} at {node}"
        if self.mode in (Mode.DRIVE, Mode.FINAL) and self._task is not None and self._last_pose:
            gap = math.dist((self._last_pose.x, self._last_pose.y), self._task.goal_xy)
            return f"{self._task.purpose} to {self._task.node}, {gap:.1f} m to go"
        return f"{self.mode.value} at {node}"

    def drain_events(self) -> list[dict[str, Any]]:
        """Events since the last call: {t_s, kind, message, fields, level}."""
        self._drain_tree()
        out, self._events = self._events, []
        return out

    def _emit(self, kind: str, message: str, level: str = "info", **fields: Any) -> None:
        self._events.append(
            {"t_s": self._now_s, "kind": kind, "message": message, "fields": fields, "level": level}
        )
        log.debug("%.2f s %s: %s", self._now_s, kind, message)

    def _drain_tree(self) -> None:
        if self.tree is None:
            return
        events = self.tree.events
        for ev in events[self._tree_events_seen :]:
            data = {k: v for k, v in ev.to_json().items() if k not in ("kind", "level")}
            data["tree_level"] = ev.level
            detail = ", ".join(f"{k}={v}" for k, v in ev.detail.items() if k != "branches")
            self._emit(f"tree_{ev.kind}", f"{ev.node} (level {ev.level}) {detail}".strip(), **data)
        self._tree_events_seen = len(events)

    def plan_view(self) -> PlanView | None:
        tree = self.tree
        if tree is None:
            return None
        nodes = [n for n in tree.nodes if n.is_waypoint or n.kind is BranchKind.EXPLORATION]
        waypoints = tuple(
            WaypointView(i, n.xy, n.node, n.level, tree.status(n).value, n.kind.value)
            for i, n in enumerate(nodes)
        )
        by_id = {n.id: n for n in tree.nodes}
        backtracks = []
        for ev in tree.events:
            if ev.kind == "backtrack":
                src: TreeNode = by_id[int(ev.detail["from_id"])]
                to = ev.detail.get("xy", list(by_id[int(ev.tree_id or 0)].xy))
                backtracks.append(BacktrackView(self._drive_point(src), (to[0], to[1]), ev.level))
        return PlanView(waypoints, tuple(backtracks), tuple(self._regions))

    def _drive_point(self, node: TreeNode) -> XY:
        assert self.tree is not None
        for n in reversed(self.tree.path(node)):
            if n.is_waypoint or n.kind is BranchKind.EXPLORATION:
                return n.xy
        return self.tree.root.xy

    def map_view(self) -> Any:
        return self.perception.map_view()

    def objects_view(self) -> list[ObjectView]:
        return self.perception.objects_view()


def _outline_of(instance: ObjectInstance) -> Outline | None:
    """An instance's footprint rectangle, grown by half a voxel (voxel centres to edges)."""
    return fit_outline(instance.footprint_xy, 0.5 * instance.voxel_m)
