"""GC-VLN as a step-able agent (paper, Algorithm 1): observations in, velocity commands out.

At construction the instruction is decomposed once into stages, the graph constraint K is built
(with the config's ablation) and sorted. Then, driven by `step(Observation)` at the control rate:
scan 360 degrees at each waypoint (every frame goes into the BEV map and its object instances),
solve the next node(s) of the sort on the agent's own map with the `NodeSolver` (objects from the
fused instances via the label matcher, waypoints with P1 over the reachable domain), grow the
navigation tree, and drive to its decision (advance, explore a frontier, backtrack) with the FMM
planner and the path follower; stop at the last waypoint (`Stop("stopped")`) or, when the search
bound is hit, at the best leaf (`Stop("search_bound")`). Odom frame throughout (the robot's start
pose); the agent reads no ground truth and no wall clock (wall time only measures its own
planning latency).

Project choices (method.md leaves them open), each logged as an event when it applies: the
relaxations and the "no term, stay at the parent" rule of gcvln.agent.node_solver; a drive that
ends short where the waypoint holds counts as arrived; an unreachable waypoint is re-solved once
on the updated map; the last waypoint is re-solved on arrival; a new place is scanned unless a
scan was made within `scan_skip_m` of it.
"""

from __future__ import annotations

import dataclasses
import enum
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from gcvln.agent.budget import Budget, Odometer
from gcvln.agent.events import EventLog
from gcvln.agent.map_view import MapView, PerceptionMapView, instance_outline
from gcvln.agent.node_solver import (
    NodeSolve,
    NodeSolver,
    Outcome,
    detector_prompts,
    unlocatable_nodes,
)
from gcvln.agent.perception import Perception
from gcvln.agent.scan import ScanBehaviour
from gcvln.agent.views import ObjectView, PlanView, RegionView, plan_view, region_outlines
from gcvln.config import AgentConfig
from gcvln.errors import GcvlnError
from gcvln.geometry.outline import Outline
from gcvln.graph import (
    GraphConstraint,
    NodeKind,
    build_graph_constraint,
    sort_graph_constraint,
    waypoint_name,
)
from gcvln.instruction.base import Decomposer
from gcvln.instruction.factory import make_decomposer
from gcvln.instruction.graph import InstructionGraph
from gcvln.perception import make_label_matcher
from gcvln.planning.navigator import LocalNavigator, NavStatus
from gcvln.ports import Detector, LabelMatcher
from gcvln.solver.objects import ObjectSolution
from gcvln.solver.problem import WaypointSolution
from gcvln.tree import Advance, Backtrack, BranchKind, Decision, Done, NavigationTree, TreeNode
from gcvln.types import Observation, Pose2D, RobotSpec, Stop, Twist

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
    purpose: str  # waypoint | explore | backtrack | final | refine
    node: str
    then: str  # scan | solve | stop


class GcvlnAgent:
    """Algorithm 1 over the agent's ports. See the module docstring for the behaviour.

    instruction: the text (or pass `graph`, an already decomposed InstructionGraph);
    detector: the Detector port; matcher: a LabelMatcher (default: config.perception.label_matcher);
    decomposer: a Decomposer or its name (rules | llm); budget: the agent's time and distance
    budget (already scaled, see Budget.from_limits); known_labels: the detector's closed
    vocabulary when it has one (None for an open-vocabulary detector); map_view: the map the
    nodes are solved on (default: the agent's own perception; a test may give a known map).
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
        map_view: MapView | None = None,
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
        self.events = EventLog()
        k = build_graph_constraint(graph, self.config)
        self.order = sort_graph_constraint(k)
        rooms = self.config.rooms
        unlocatable = unlocatable_nodes(
            k, self.matcher, known_labels, passages_located=rooms.locate_passages,
            left_rooms_located=rooms.segments and rooms.trust_motion,
        )  # fmt: skip
        self.perception = Perception(
            self.config, robot, detector, self.matcher,
            detector_prompts(k, unlocatable, rooms.segments and rooms.prompt_every_room),
        )  # fmt: skip
        view = map_view or PerceptionMapView(self.perception, self.config.rooms.margin_m)
        self.node_solver = NodeSolver(
            k, self.config, self.matcher, view, robot.footprint_radius_m, self.events, unlocatable
        )
        self.nav = LocalNavigator(robot, self.config.navigator)
        self.scan = ScanBehaviour(robot, self.config.scan)
        self.tree: NavigationTree | None = None
        self.mode = Mode.START
        self.planning_ms: list[float] = []
        self.odometer = Odometer()
        self._task: _DriveTask | None = None
        self._stop_reason = "stopped"
        self._scans: list[XY] = []
        self._tree_events_seen = 0
        self._regions: list[RegionView] = []
        self._done: Done | None = None
        self._instance_of: dict[int, Any] = {}  # tree branch id -> object instance id
        self._resolved: set[int] = set()  # waypoint branches already re-solved once
        self._rooms_checked: set[int] = set()  # waypoint branches whose rooms were re-checked
        self._refinements = 0
        self.events.emit(
            "decomposed",
            f"{len(graph.stages)} stages, order {' '.join(self.order)}",
            graph=graph.to_json(),
            order=self.order,
        )

    @property
    def k(self) -> GraphConstraint:
        """The graph constraint as solved now (relaxations applied)."""
        return self.node_solver.k

    @property
    def driven_m(self) -> float:
        return self.odometer.driven_m

    # -- the control step -------------------------------------------------------------------
    def step(self, observation: Observation) -> Twist | Stop:
        self.events.now_s = observation.stamp_s
        frame_stamp: float | None = None
        if observation.frame is not None:
            self.perception.integrate(observation.frame)
            frame_stamp = observation.frame.stamp_s
        if self.mode is Mode.STOPPED:
            return Stop(self._stop_reason)
        if observation.pose is None:
            return Twist()  # the pose sensor is silent: hold still
        pose = observation.pose.pose
        self.odometer.update(pose)
        t = observation.stamp_s
        if self.tree is None:
            self.start(pose, t)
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
                self.events.emit(
                    "scan_done", f"scan done at ({pose.x:.2f}, {pose.y:.2f}){blocked}",
                    turned_deg=round(math.degrees(self.scan.turned_rad), 1),
                    objects=len(self.perception.confirmed()),
                    blocked=self.scan.blocked,
                    level="warning" if self.scan.blocked else "info",
                )  # fmt: skip
                self._decide(pose, t)
                continue
            if mode in (Mode.DRIVE, Mode.FINAL):
                out = self._drive(pose, t)
                if out is not None:
                    return out
                continue
            return self.nav.follower.brake(t)
        return self.nav.follower.brake(t)

    def start(self, pose: Pose2D, t: float) -> None:
        """Root the navigation tree at `pose` (its heading is "forward") and begin the first
        scan; step() does this on the first pose."""
        self.node_solver.start_yaw_rad = pose.yaw
        self.tree = NavigationTree(
            self.order, lambda n: self.k.node(n).kind is NodeKind.WAYPOINT, (pose.x, pose.y),
            self.config,
        )  # fmt: skip
        self._begin_scan(pose, t)

    def _over_budget(self) -> bool:
        return self.budget.spent(self.events.now_s, self.driven_m)

    def _hard_limit(self) -> bool:
        """Half-way between the budget and the scenario's limit: the final drive ends here."""
        return self.budget.past_hard_limit(
            self.events.now_s, self.driven_m, self.config.budget.fraction
        )

    # -- behaviours ---------------------------------------------------------------------------
    def _begin_scan(self, pose: Pose2D, t: float) -> None:
        self._scans.append((pose.x, pose.y))
        self.scan.start(pose, t)
        self.mode = Mode.SCAN
        self.events.emit(
            "scan", f"scanning {self.config.scan.views} views at ({pose.x:.2f}, {pose.y:.2f})"
        )

    def _drive_to(self, task: _DriveTask) -> None:
        self._task = task
        final = task.purpose in ("final", "refine") or (
            self.tree is not None and self.tree.current.level == len(self.order) - 1
        )
        tol = (
            self.config.navigator.final_tolerance_m
            if final
            else self.config.navigator.waypoint_tolerance_m
        )
        follower = self.nav.follower
        follower.params = dataclasses.replace(follower.params, goal_tolerance_m=tol)
        self.nav.set_goal(task.goal_xy)
        self.mode = Mode.FINAL if task.purpose == "final" else Mode.DRIVE
        self.events.emit(
            "drive", f"{task.purpose} -> {task.node} at ({task.goal_xy[0]:.2f}, "
            f"{task.goal_xy[1]:.2f})", xy=list(task.goal_xy), purpose=task.purpose,
        )  # fmt: skip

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
            nav.status is NavStatus.UNREACHABLE and gap <= self.config.tree.waypoint_accept_m
        )
        self.nav.cancel()
        if task.purpose == "final":
            self._stop("search_bound", f"stopped at the best leaf ({gap:.2f} m from it)")
            return None
        if not arrived:
            reason = "stuck" if nav.status is NavStatus.FAILED else "unreachable"
            self.events.emit(
                "drive_failed", f"{task.node}: {reason}, {gap:.2f} m short", level="warning"
            )
            if task.purpose == "waypoint" and self._accept_here(pose):
                arrived = True
            elif reason == "unreachable" and task.purpose == "waypoint" and self._resolve(pose):
                return None
            else:
                self.tree.fail_current(f"{reason} ({gap:.2f} m short)")
                self._decide(pose, t)
                return None
        self.events.emit("arrived", f"at {task.node} ({gap:.2f} m)", purpose=task.purpose)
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
        if self._refinements >= self.config.tree.final_refinements:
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
                fitted = instance_outline(inst)
                if fitted is not None:
                    outlines[branch.node] = fitted
        sols = self._solve_again(current, coords, outlines, pose)
        if not sols:
            return False
        best = sols[0].xy
        moved = math.dist(best, (pose.x, pose.y))
        self.events.emit(
            "refined", f"{current.node} re-solved at ({best[0]:.2f}, {best[1]:.2f}), "
            f"{moved:.2f} m away", node=current.node, xy=list(best),
        )  # fmt: skip
        if moved <= self.config.navigator.final_tolerance_m:
            return False
        self._drive_to(_DriveTask(best, "refine", current.node, "stop"))
        return True

    def _accept_here(self, pose: Pose2D) -> bool:
        """A drive to an intermediate waypoint ended short, but where the robot stands meets
        every constraint of that waypoint on the map as it is now, at least L from the stage's
        start ("go down the hallway" as far as the hallway goes): the waypoint moves here and
        counts as reached (config.tree.accept_drive_end). True when it did."""
        tree = self.tree
        assert tree is not None
        current = tree.current
        if not self.config.tree.accept_drive_end or not current.is_waypoint:
            return False
        if current.level == len(self.order) - 1:
            return False  # the stop itself is placed by refinement, not by where a drive ended
        here = (float(pose.x), float(pose.y))
        stage = self.k.node(current.node).stage
        coords = tree.path_coords()
        if (
            math.dist(here, coords[waypoint_name(stage - 1)])
            < self.config.solver.exclusion_radius_m
        ):
            return False
        constraints = self.node_solver.bind_waypoint(current.node, coords, tree.path_outlines())
        point = np.asarray([here])
        if any(float(c.min(point)[0]) < 0.0 for c in constraints):
            return False
        tree.move_current(here, "the drive's end meets the waypoint's constraints")
        self.events.emit(
            "accepted", f"{current.node}: the drive's end ({here[0]:.2f}, {here[1]:.2f}) "
            "meets its constraints", node=current.node, xy=list(here),
        )  # fmt: skip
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
        if not self.config.tree.resolve_unreachable:
            return False
        if current.id in self._resolved or not current.is_waypoint:
            return False
        self._resolved.add(current.id)
        sols = self._solve_again(current, tree.path_coords(), tree.path_outlines(), pose)
        fresh = [
            s for s in sols if math.dist(s.xy, current.xy) > self.config.tree.waypoint_accept_m
        ]
        if not fresh:
            return False
        best = fresh[0].xy
        tree.move_current(best, "out of reach on the updated map")
        self.events.emit(
            "resolved", f"{current.node} re-solved on the updated map at "
            f"({best[0]:.2f}, {best[1]:.2f})", node=current.node, xy=list(best),
        )  # fmt: skip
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
        solver = self.node_solver
        constraints = solver.bind_waypoint(current.node, coords, outlines)
        if not any(c.terms for c in constraints):
            return []
        tic = time.perf_counter()
        last = current.level == len(self.order) - 1
        origin = coords[waypoint_name(self.k.node(current.node).stage - 1)]
        sols = solver.p1(
            constraints, origin, current.level, last, (pose.x, pose.y),
            solver.landmarks(constraints, coords),
        )  # fmt: skip
        self.planning_ms.append((time.perf_counter() - tic) * 1000.0)
        return sols

    def _scanned_near(self, pose: Pose2D) -> bool:
        return any(math.dist(s, (pose.x, pose.y)) <= self.config.scan.skip_m for s in self._scans)

    def _stop(self, reason: str, message: str) -> None:
        self.mode = Mode.STOPPED
        self._stop_reason = reason
        self.nav.cancel()
        self.events.emit("stop", message, reason=reason)

    # -- Algorithm 1: solve, grow the tree, decide -----------------------------------------
    def _decide(self, pose: Pose2D, t: float) -> None:
        tic = time.perf_counter()
        try:
            decision = self.search(pose)
        finally:
            self.planning_ms.append((time.perf_counter() - tic) * 1000.0)
        self._take(decision, pose, t)

    def search(self, pose: Pose2D) -> Decision:
        """Solve the nodes the tree asks for from where the robot stands until the tree names
        a place to drive to (or ends the search): Algorithm 1's inner loop."""
        tree = self.tree
        assert tree is not None, "start() roots the tree first"
        for _ in range(4 * len(self.order) + 8):
            if self._over_budget():
                decision = tree.next_target(budget_exceeded=True)
            elif self._entered_wrong_room():
                decision = tree.next_target()
            else:
                name = tree.current_node_to_solve()
                if name is not None:
                    self._solve(name, pose)
                    continue
                decision = tree.next_target()
            if isinstance(decision, Advance) and decision.drive_xy is None:
                continue  # an object: nothing to drive to, solve on
            return decision
        raise GcvlnError("the navigation tree made no driving decision")  # defensive

    def _entered_wrong_room(self) -> bool:
        """Once per waypoint branch reached: a room its stage entered is, by what the robot
        sees now, another room; the branch then fails back to that room's node (its next
        candidate region is tried). True when it did."""
        tree = self.tree
        assert tree is not None
        current = tree.current
        if not current.is_waypoint or current.id in self._rooms_checked or current.level == 0:
            return False
        if tree.current_node_to_solve() is None:
            return False  # the last waypoint: its stop is placed by refinement
        self._rooms_checked.add(current.id)
        stage = self.k.node(current.node).stage
        coords = tree.path_coords()
        origin = coords[waypoint_name(stage - 1)]
        for branch in tree.path(current):
            node = self.k.node(branch.node) if branch.level > 0 else None
            if node is None or node.stage != stage or node.kind is not NodeKind.OBJECT:
                continue
            if branch.kind is BranchKind.EXPLORATION:
                continue  # a frontier explored toward the room, not a region taken for it
            if self.node_solver.room_contradicted(branch.node, branch.xy, origin):
                self.events.emit(
                    "room_rechecked", f"{branch.node}: the region entered is another room",
                    node=branch.node, level="warning",
                )  # fmt: skip
                tree.fail_back_to(branch, "the region entered is another room")
                return True
        return False

    def _take(self, decision: Decision, pose: Pose2D, t: float) -> None:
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
        if gap <= self.config.navigator.waypoint_tolerance_m or self._hard_limit():
            self._stop("search_bound", f"search over ({done.reason}) at the best leaf")
            return
        self._drive_to(_DriveTask(done.drive_xy, "final", done.node.node, "stop"))

    def _solve(self, name: str, pose: Pose2D) -> None:
        tree = self.tree
        assert tree is not None
        level = tree.level_to_solve
        got = self.node_solver.solve(name, tree, (pose.x, pose.y), self._scans)
        if self.k.node(name).kind is NodeKind.WAYPOINT:
            self._regions = region_outlines(
                name, got.constraints, got.origin_xy, self.config.solver.r_max_m
            )
        added = tree.add_solutions(level, got.solutions, got.frontiers)
        self._report(got, added)

    def _report(self, got: NodeSolve, added: list[TreeNode]) -> None:
        """The `solved` event of one solve; remembers which instance each object branch is."""
        name = got.node
        if got.outcome == Outcome.STAYS:
            self.events.emit("solved", f"{name}: no constraint term, stays at its parent",
                             node=name, solutions=[list(got.origin_xy)])  # fmt: skip
            return
        if got.outcome == Outcome.INSIDE_ROOM:
            return  # the relaxation reported it
        node = self.k.node(name)
        if node.kind is NodeKind.WAYPOINT:
            sols = [s for s in got.solutions if isinstance(s, WaypointSolution)]
            self.events.emit(
                "solved",
                f"{name}: {len(sols)} solutions"
                + (f", best ({sols[0].xy[0]:.2f}, {sols[0].xy[1]:.2f})" if sols else ""),
                node=name,
                types=[int(c.spec.ctype) for c in got.constraints],
                solutions=[s.to_json() for s in sols],
            )
            return
        ref = node.ref
        assert ref is not None
        if got.outcome == Outcome.RELAXED:
            self.events.emit(
                "solved", f"{name} ({ref.name}): relaxed, at the stage's start", node=name
            )
            return
        objects = [s for s in got.solutions if isinstance(s, ObjectSolution)]
        for branch, sol in zip(added, objects, strict=False):
            self._instance_of[branch.id] = sol.candidate.instance_id
        self.events.emit(
            "solved",
            f"{name} ({ref.name}): {len(objects)} found, {len(got.frontiers)} frontiers",
            node=name,
            label=ref.name,
            solutions=[s.to_json() for s in objects],
            frontiers=[list(f) for f in got.frontiers],
        )

    # -- what the runner and recorder read ---------------------------------------------------
    def status(self) -> str:
        tree = self.tree
        if tree is None:
            return "starting"
        node = tree.current.node
        if self.mode is Mode.SCAN:
            return f"scan {self.scan.progress} at {node}"
        last = self.odometer.last
        if self.mode in (Mode.DRIVE, Mode.FINAL) and self._task is not None and last:
            gap = math.dist((last.x, last.y), self._task.goal_xy)
            return f"{self._task.purpose} to {self._task.node}, {gap:.1f} m to go"
        return f"{self.mode.value} at {node}"

    def drain_events(self) -> list[dict[str, Any]]:
        """Events since the last call: {t_s, kind, message, fields, level}."""
        self._drain_tree()
        return self.events.drain()

    def _drain_tree(self) -> None:
        if self.tree is None:
            return
        events = self.tree.events
        for ev in events[self._tree_events_seen :]:
            data = {k: v for k, v in ev.to_json().items() if k not in ("kind", "level")}
            data["tree_level"] = ev.level
            detail = ", ".join(f"{k}={v}" for k, v in ev.detail.items() if k != "branches")
            self.events.emit(
                f"tree_{ev.kind}", f"{ev.node} (level {ev.level}) {detail}".strip(), **data
            )
        self._tree_events_seen = len(events)

    def plan_view(self) -> PlanView | None:
        return None if self.tree is None else plan_view(self.tree, self._regions)

    def map_view(self) -> Any:
        return self.perception.map_view()

    def objects_view(self) -> list[ObjectView]:
        return self.perception.objects_view()
