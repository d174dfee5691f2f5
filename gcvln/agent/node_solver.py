"""One way from a node of the graph constraint K to its solutions, for the agent and the plan.

`NodeSolver` solves whichever node the navigation tree asks for on a `MapView`: it binds the
node's constraints from the tree's path (with line of sight and a room's bounds), solves P1 for
a waypoint over the reachable domain, picks an object's or a room's candidates from the map,
proposes frontiers to explore toward, and relaxes to type 4 what the map can never locate.
The GC-VLN agent uses it on its own map, `testbench plan` on a scenario's fully known map, so
the plan shows what the agent would solve there. Map frame, metres; headings in radians.

Project choices (method.md leaves them open), each logged as an event when it applies:
- A room node the prior of `gcvln.agent.rooms` does not know, or a node no label of the
  detector's closed vocabulary (when it has one) can name, is relaxed: its constraints become
  type 4 and its "solution" is the stage's start. A known room is solved as the centre of its
  marker objects; if the stage starts inside that room it is relaxed the same way ("walk
  across the kitchen") and, with config room_inside_bounds, the stage's waypoint stays inside
  the room's extent.
- A waypoint whose constraints carry no term at all (type 4 only: unknown direction and no
  constraining object) stays at its parent: P1's objective is flat there, so no point is
  better than standing still and letting the next stage's constraints act.
- P1's range is measured from the stage's start (the waypoint's parent), over the domain the
  robot reaches from where it stands; an object's search range from where the tree's branch
  puts the robot (tree.drive_point(): after exploring toward an object beyond r_max of the
  stage's start it is in range; its constraints stay bound to the stage's start). So a
  waypoint is never placed beyond r_max of its stage's start, even next to an object found by
  exploring.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from gcvln.agent.events import EventLog
from gcvln.agent.explore import (
    ReachableDomain,
    TravelField,
    direction_frontiers,
    frontier_points,
    reachable_domain,
)
from gcvln.agent.map_view import MapView
from gcvln.agent.room_locator import OBJECT_SNAP_M, RoomLocator, is_door
from gcvln.agent.room_segments import (
    RegionBandTerm,
    Segmentation,
    outside_other_regions,
    region_band,
)
from gcvln.agent.rooms import ROOM_PRIOR, is_passage, room_key, room_markers
from gcvln.config import AgentConfig
from gcvln.errors import GcvlnError
from gcvln.geometry.outline import Outline
from gcvln.graph import ConstraintType, GraphConstraint, GraphNode, NodeKind, waypoint_name
from gcvln.graph.library import XY, BoundConstraint, Constraint, EdgeRole
from gcvln.graph.terms import InsideBoxTerm
from gcvln.instruction.graph import Direction, Relation, RoomMotion
from gcvln.ports import LabelMatcher
from gcvln.solver import ClearanceField, ObjectCandidate, make_waypoint_solver, solve_object
from gcvln.solver import solve_waypoint as solve_p1
from gcvln.solver.line_of_sight import add_line_of_sight
from gcvln.solver.object_side import add_side_terms
from gcvln.solver.objects import ObjectSolution
from gcvln.solver.problem import WaypointSolution
from gcvln.tree import NavigationTree

log = logging.getLogger(__name__)

# Bounds dropped when no waypoint meets them (the plain constraint is solved then): a named
# side of an object, and a passage stage's "not into a room off it".
OPTIONAL_TERM_KINDS = frozenset({"object_side", "outside_other_regions"})


def has_optional_terms(constraints: Sequence[BoundConstraint]) -> bool:
    return any(t.kind in OPTIONAL_TERM_KINDS for c in constraints for t in c.terms)


def without_optional_terms(constraints: Sequence[BoundConstraint]) -> tuple[BoundConstraint, ...]:
    """The constraints with their optional terms taken off (one left without terms goes)."""
    out = []
    for c in constraints:
        kept = tuple(t for t in c.terms if t.kind not in OPTIONAL_TERM_KINDS)
        if kept or not c.terms:
            out.append(BoundConstraint(c.spec, kept))
    return tuple(out)

Solution = WaypointSolution | ObjectSolution | XY


class Outcome:
    """How a node was solved (NodeSolve.outcome)."""

    SOLVED = "solved"  # P1 or the object search ran
    STAYS = "stays"  # a waypoint with no constraint term stays at its parent
    RELAXED = "relaxed"  # a node the map cannot locate stands at the stage's start
    INSIDE_ROOM = "inside_room"  # the stage starts inside the room it names: relaxed now


@dataclass(frozen=True)
class NodeSolve:
    """One solve: the bound constraints, the solutions best first (an (x, y) for a node that
    stands at its parent), frontier points to explore toward, and where it was solved from:
    `origin_xy` the node's parent (the stage's start), `robot_xy` where the robot stood."""

    node: str
    outcome: str
    constraints: tuple[BoundConstraint, ...]
    solutions: tuple[Solution, ...]
    frontiers: tuple[XY, ...]
    origin_xy: XY
    robot_xy: XY


# Ends the reason of a relaxation the method makes by design (a room type with no marker
# objects, a stage that starts inside the room it names): logged at INFO, not as a warning,
# since there is nothing a user should change. The others (a name no detector label matches)
# stay warnings: the instruction or the scenario may want a different word.
BY_DESIGN = " (by design)"
# Places the robot stood when solving, kept at least this far apart (the rooms' segmentation).
_STOOD_SPACING_M = 0.5


def unlocatable_nodes(
    k: GraphConstraint,
    matcher: LabelMatcher,
    known_labels: Sequence[str] | None,
    passages_located: bool = False,
    left_rooms_located: bool = False,
) -> dict[str, str]:
    """Object and room nodes no map can ever locate, with why: a room the marker prior does not
    know (a passage too unless `passages_located`: config rooms.segments finds halls and
    corridors by their shape), or one whose markers (an object whose name) no label of the
    closed vocabulary `known_labels` names (None: an open vocabulary, anything can be seen).
    left_rooms_located: a room the stage leaves is the one it starts in, markers or none
    (config rooms.trust_motion)."""
    out: dict[str, str] = {}
    for node in k.nodes:
        ref = node.ref
        if node.kind is not NodeKind.OBJECT or ref is None:
            continue
        if ref.room and left_rooms_located and ref.motion is RoomMotion.LEAVE:
            continue
        if ref.room:
            markers = room_markers(ref.name)
            if passages_located and is_passage(ref.name):
                continue
            if not markers:
                out[node.name] = f"room '{ref.name}' has no object prior: type 4{BY_DESIGN}"
            elif known_labels is not None and not any(
                matcher.matches(m, label) for m in markers for label in known_labels
            ):
                out[node.name] = f"no detector label names a marker of '{ref.name}': type 4"
        elif known_labels is not None and not any(
            matcher.matches(ref.name, label) for label in known_labels
        ):
            out[node.name] = f"no detector label names '{ref.name}': type 4"
    return out


def detector_prompts(
    k: GraphConstraint, unlocatable: Mapping[str, str], every_rooms_markers: bool = False
) -> list[str]:
    """The labels to prompt a detector with: every object K names and every room's markers,
    but for the objects no label can name. every_rooms_markers: when K names a room, the
    markers of every room type of the prior too (a region is told from the other room
    types only by what is seen in it: a sink is the kitchen's or the bathroom's)."""
    prompts: list[str] = []
    names_room = False
    for node in k.nodes:
        ref = node.ref
        if node.kind is not NodeKind.OBJECT or ref is None:
            continue
        if ref.room:
            names_room = True
            prompts.extend(room_markers(ref.name))
        elif node.name not in unlocatable:
            prompts.append(ref.name)
    if names_room and every_rooms_markers:
        for markers in ROOM_PRIOR.values():
            prompts.extend(m for m in markers if m not in prompts)
    return prompts


class NodeSolver:
    """Solves the nodes of K on a map view. See the module docstring for the rules.

    k: the graph constraint (relaxations replace it); footprint_radius_m: the robot's, for the
    reachable domain; events: where relaxations are reported; unlocatable: nodes to relax at
    once (unlocatable_nodes); start_yaw_rad: the robot's heading at the start (set it before
    the first solve), which "forward" refers to.
    """

    def __init__(
        self,
        k: GraphConstraint,
        config: AgentConfig,
        matcher: LabelMatcher,
        view: MapView,
        footprint_radius_m: float,
        events: EventLog,
        unlocatable: Mapping[str, str] | None = None,
        start_yaw_rad: float = 0.0,
    ) -> None:
        self.k = k
        self.config = config
        self.matcher = matcher
        self.view = view
        self.footprint_radius_m = footprint_radius_m
        self.events = events
        self.start_yaw_rad = start_yaw_rad
        self.relaxed: dict[str, str] = {}
        self.room_bounds: dict[int, tuple[float, float, float, float]] = {}  # stage -> box
        self.solver = make_waypoint_solver(config)
        self.rooms = RoomLocator(config, matcher.matches)
        self._by_markers: set[str] = set()  # room nodes solved by their markers' centre
        self._stood_in_passage: set[str] = set()  # passages relaxed: the stage starts in them
        self._stood_xy: list[XY] = []  # where the robot stood when solving (odom, m)
        # room name -> points of regions entered as that room and found to be another one
        self._not_the_room: dict[str, list[XY]] = {}
        self._obstacle_cache: tuple[int, ClearanceField] | None = None  # (map version, field)
        for name, why in (unlocatable or {}).items():
            self.relax(name, why)

    # -- one node ------------------------------------------------------------------------------
    def solve(
        self, name: str, tree: NavigationTree, robot_xy: XY, explored_xy: Sequence[XY] = ()
    ) -> NodeSolve:
        """Solve node `name` from the current branch of `tree`; the robot stands at robot_xy.
        explored_xy: places already scanned (frontiers near them are skipped)."""
        node = self.k.node(name)
        coords = tree.path_coords()
        level = tree.level_to_solve
        if not any(math.dist(robot_xy, p) < _STOOD_SPACING_M for p in self._stood_xy):
            self._stood_xy.append((float(robot_xy[0]), float(robot_xy[1])))
        if node.kind is NodeKind.WAYPOINT:
            return self._waypoint(name, level, len(tree.order), coords, tree, robot_xy)
        return self._object(name, level, coords, tree.drive_point(), robot_xy, explored_xy)

    def _waypoint(
        self,
        name: str,
        level: int,
        levels: int,
        coords: dict[str, XY],
        tree: NavigationTree,
        robot_xy: XY,
    ) -> NodeSolve:
        stage = self.k.node(name).stage
        origin = coords[waypoint_name(stage - 1)]
        constraints = self.bind_waypoint(name, coords, tree.path_outlines())
        if not any(c.terms for c in constraints):
            return NodeSolve(name, Outcome.STAYS, constraints, (origin,), (), origin, robot_xy)
        sols = self.p1(
            constraints, origin, level, level == levels - 1, robot_xy,
            self.landmarks(constraints, coords),
        )  # fmt: skip
        if not sols and any(isinstance(t, RegionBandTerm) for c in constraints for t in c.terms):
            # No place meets the rooms' regions (an open plan one cannot leave, a room cut
            # where the map is unsure): the stage as the rooms' markers alone place it.
            constraints = self.bind_waypoint(name, coords, tree.path_outlines(), rooms=False)
            sols = self.p1(
                constraints, origin, level, level == levels - 1, robot_xy,
                self.landmarks(constraints, coords),
            )  # fmt: skip
        return NodeSolve(name, Outcome.SOLVED, constraints, tuple(sols), (), origin, robot_xy)

    def _object(
        self,
        name: str,
        level: int,
        coords: dict[str, XY],
        search_xy: XY,
        robot_xy: XY,
        explored_xy: Sequence[XY],
    ) -> NodeSolve:
        node = self.k.node(name)
        ref = node.ref
        assert ref is not None, f"object node {name} has no reference"
        origin = coords[self.k.parents(name)[0]]
        if name in self.relaxed:
            return NodeSolve(name, Outcome.RELAXED, (), (origin,), (), origin, robot_xy)
        constraints = self.k.bind(name, coords, self.start_yaw_rad)
        direction = self.k.stage_direction_rad(node.stage, coords, self.start_yaw_rad)
        candidates: list[ObjectCandidate] = []
        if ref.room and self.config.rooms.segments:
            sols_xy = self._rooms(ref.name, constraints, origin, ref.motion)
            if sols_xy is None and is_passage(ref.name) and ref.motion is not RoomMotion.LEAVE:
                # "Down the hall" from inside it: as a room without markers always was.
                self.relax(name, f"the stage starts in the {ref.name}: type 4{BY_DESIGN}")
                self._stood_in_passage.add(name)
                return NodeSolve(name, Outcome.RELAXED, (), (origin,), (), origin, robot_xy)
            if sols_xy is None:
                # The stage starts in the room: it stands at the stage's start (as a relaxed
                # node does), whose region the waypoint's terms then refer to.
                return NodeSolve(
                    name, Outcome.SOLVED, constraints, (origin,), (), origin, robot_xy
                )
            if not sols_xy and is_passage(ref.name):
                # No other region looks like the hall: it is the space the robot is in.
                self.relax(name, f"no other region is the {ref.name}: type 4{BY_DESIGN}")
                return NodeSolve(name, Outcome.RELAXED, (), (origin,), (), origin, robot_xy)
            entering = self.config.rooms.trust_motion and ref.motion is RoomMotion.ENTER
            if not sols_xy and self.view.room_extent(ref.name) is not None:
                # An open plan: its markers stand in the start's region; solved by them. A
                # room the words enter is another region: explored for first, if any is left.
                frontiers = (
                    self.frontiers(node.stage, level, coords, origin, robot_xy, explored_xy,
                                   found=False, room=ref.name)
                    if entering else []
                )  # fmt: skip
                if frontiers:
                    return NodeSolve(
                        name, Outcome.SOLVED, constraints, (), tuple(frontiers), origin,
                        robot_xy,
                    )  # fmt: skip
                self._by_markers.add(name)
            else:
                frontiers = self.frontiers(
                    node.stage, level, coords, origin, robot_xy, explored_xy, found=bool(sols_xy),
                    room=ref.name,
                )
                if not sols_xy and not frontiers:
                    # Explored and still not seen: as a room without markers always was, the
                    # stage's other nodes and the next stage's objects lead on.
                    self.relax(name, f"the {ref.name} was not located: type 4{BY_DESIGN}")
                    return NodeSolve(name, Outcome.RELAXED, (), (origin,), (), origin, robot_xy)
                return NodeSolve(
                    name, Outcome.SOLVED, constraints, tuple(sols_xy), tuple(frontiers), origin,
                    robot_xy,
                )  # fmt: skip
        if ref.room:
            extent = self.view.room_extent(ref.name)
            if extent is not None:
                if extent.contains(origin):
                    self.relax(name, f"the stage starts inside the {ref.name}: type 4{BY_DESIGN}")
                    if self.config.rooms.inside_bounds:
                        self.room_bounds[node.stage] = extent.box
                    return NodeSolve(
                        name, Outcome.INSIDE_ROOM, constraints, (origin,), (), origin, robot_xy
                    )
                candidates = [
                    ObjectCandidate(
                        extent.centre_xy, ref.name, 1.0, 2, f"room:{room_key(ref.name)}",
                        Outline.from_box(*extent.box),
                    )
                ]  # fmt: skip
        else:
            candidates = self.view.object_candidates()
        travel = self.k.reference_heading_rad(node.stage, coords, self.start_yaw_rad)
        sols = solve_object(
            ref.name, constraints, candidates, search_xy, self.config, direction, ref.ordinal,
            self.matcher, travel_rad=travel,
            count_from_xy=self.k.reference_segment_start(node.stage, coords),
            sight=self.obstacle_field() if self.config.solver.object_line_of_sight else None,
            elsewhere=self._elsewhere(
                ref.name, (*self._entered_room_xy(node.stage, coords), search_xy)
            ),
        )  # fmt: skip
        frontiers = self.frontiers(
            node.stage, level, coords, origin, robot_xy, explored_xy, found=bool(sols)
        )
        return NodeSolve(
            name, Outcome.SOLVED, constraints, tuple(sols), tuple(frontiers), origin, robot_xy
        )

    def _elsewhere(self, name: str, here_xy: Sequence[XY]) -> Callable[[XY], bool] | None:
        """With solver.same_room_first and the rooms: whether a point stands in another region
        than the first of here_xy that stands on one ("go into the bedroom, then stop in front
        of the TV": the bedroom's TV, not the living room's). None for doors, which stand
        between two regions."""
        if not (self.config.solver.same_room_first and self.config.rooms.segments):
            return None
        if is_door(name):
            return None

        rooms: list[tuple[Segmentation, int]] = []

        def elsewhere(xy: XY) -> bool:
            # The rooms are segmented on the first call: most solves never rank two candidates.
            if not rooms:
                seg = self._segmentation()
                labels = (seg.label_at(p, snap_m=OBJECT_SNAP_M) for p in here_xy)
                rooms.append((seg, next((label for label in labels if label), 0)))
            seg, here = rooms[0]
            return here != 0 and seg.label_at(xy, snap_m=OBJECT_SNAP_M) not in (0, here)

        return elsewhere

    def _entered_room_xy(self, stage: int, coords: Mapping[str, XY]) -> tuple[XY, ...]:
        """Where the room this stage enters was located (the last of its rooms, for "through
        the kitchen into the bedroom"), else the room the stage before it entered, when this
        stage names no room: the same-room ranking's room, rather than the search's start,
        which may stand in the doorway. Empty when a stage leaves its room ("exit the bedroom,
        stop at the TV"), names a passage, or its room was not located."""
        for s in (stage, stage - 1):
            rooms = [n for n in self.k.nodes
                     if n.stage == s and n.ref is not None and n.ref.room]  # fmt: skip
            if not rooms:
                continue
            last = rooms[-1]
            ref = last.ref
            assert ref is not None
            if (
                is_passage(ref.name) or ref.motion is RoomMotion.LEAVE
                or last.name in self.relaxed or last.name in self._by_markers
                or last.name not in coords
            ):  # fmt: skip
                return ()
            return (coords[last.name],)
        return ()

    def _segmentation(self, objects: Sequence[ObjectCandidate] | None = None) -> Segmentation:
        """The map's rooms (from `objects`, default the view's candidates now)."""
        if objects is None:
            objects = self.view.object_candidates()
        return self.rooms.segmentation(
            self.view.grid, objects, self.view.fully_known, tuple(self._stood_xy)
        )

    def _rooms(
        self,
        room: str,
        constraints: tuple[BoundConstraint, ...],
        origin_xy: XY,
        motion: RoomMotion | None = None,
    ) -> list[XY] | None:
        """The regions that may be `room`, as their interior points, best first (those that
        meet the room node's own constraints first); None when the stage starts in one.
        With rooms.trust_motion, the words decide that: a room the stage leaves ("exit the
        study") is the one it starts in, one it enters ("go into the kitchen") is another."""
        objects = self.view.object_candidates()
        seg = self._segmentation(objects)
        trust = self.config.rooms.trust_motion and motion is not None
        if trust and motion is RoomMotion.LEAVE:
            return None
        if not trust and self.rooms.inside(room, origin_xy, seg, objects):
            return None
        start = seg.label_at(origin_xy)
        here = seg.component_at(origin_xy)  # rooms one cannot walk to (outside) are no rooms
        rejected = {seg.label_at(p) for p in self._not_the_room.get(room, ())}
        regions = [
            r for r in self.rooms.regions_named(room, seg, objects)
            if r.label != start and (here == 0 or r.component == here)
            and r.label not in rejected
        ]  # fmt: skip
        points = [r.interior_xy for r in regions]
        if constraints and points:
            arr = np.asarray(points, dtype=float)
            ok = np.ones(len(points), dtype=bool)
            for c in constraints:
                ok &= c.min(arr) >= 0.0
            ranked = sorted(zip(points, ok, strict=True), key=lambda t: not t[1])
            points = [p for p, _ in ranked]
        return points[: self.config.solver.max_solutions]

    def room_contradicted(self, room_node: str, room_xy: XY, origin_xy: XY) -> bool:
        """True when the region entered as room node `room_node` (solved at room_xy, from a
        stage that starts at origin_xy) is, by the markers seen in it now, another room type
        (config rooms.recheck_entered): the two sinks seen from afar were the kitchen's."""
        if not (self.config.rooms.segments and self.config.rooms.recheck_entered):
            return False
        node = self._node_or_none(room_node)
        ref = None if node is None else node.ref
        if ref is None or not ref.room or is_passage(ref.name):
            return False
        if room_node in self.relaxed or room_node in self._by_markers:
            return False
        objects = self.view.object_candidates()
        seg = self._segmentation(objects)
        label = seg.label_at(room_xy)
        if label == 0 or label == seg.label_at(origin_xy):
            return False
        if not self.rooms.marked(label, seg, objects):
            return False  # nothing that marks a room seen in it: no evidence either way
        named = self.rooms.regions_named(ref.name, seg, objects, dominant_only=True)
        if any(r.label == label for r in named):
            return False
        self._not_the_room.setdefault(ref.name, []).append(room_xy)
        return True

    def _room_terms(
        self, name: str, constraints: tuple[BoundConstraint, ...], coords: Mapping[str, XY]
    ) -> tuple[BoundConstraint, ...]:
        """Each constraint from a room node on waypoint `name` becomes its region term
        (gcvln.agent.room_locator: enter, leave or stay). A stage that enters a room ends
        there: a room it only passes along ("to the end of the corridor and into the lounge")
        bounds nothing."""
        stage = self.k.node(name).stage
        origin = coords[waypoint_name(stage - 1)]
        seg: Segmentation | None = None
        placed: list[tuple[BoundConstraint, RegionBandTerm | None, str]] = []
        for c in constraints:
            room = next((p for p in c.spec.parents if self._is_room(p) and p in coords), None)
            if room is None and self.config.rooms.same_room_as_object:
                seg = seg or self._segmentation()
                placed.append((self._in_objects_room(c, coords, seg), None, "keep"))
                continue
            if room is not None and room in self._stood_in_passage:
                seg = seg or self._segmentation()
                placed.append((c, self._along_start(seg, origin), "along"))
                continue
            if room is None or room in self.relaxed or room in self._by_markers:
                placed.append((c, None, "keep"))
                continue
            seg = seg or self._segmentation()
            ref = self.k.node(room).ref
            assert ref is not None
            leaving = self.config.rooms.trust_motion and ref.motion is RoomMotion.LEAVE
            term, how = self.rooms.waypoint_term(
                seg, coords[room], origin, ref.relation, ref.name, leaving=leaving
            )
            if how == "along":
                placed.append((c, term, "along"))
                continue
            placed.append((c, term, how if term is not None else "keep"))
        entering = any(how == "enter" for _, _, how in placed)
        out: list[BoundConstraint] = []
        for c, term, how in placed:
            if how == "along":
                # Along a passage one stands in: the stage's direction leads, and the stage
                # does not end in a room off it unless it enters one.
                out.append(BoundConstraint(c.spec.with_type(ConstraintType.ANY), ()))
                if term is not None and not entering:
                    out.append(BoundConstraint(self._stay_spec(name, stage), (term,)))
            elif how == "keep" or term is None:
                out.append(c)
            elif how == "stay":
                out.append(BoundConstraint(c.spec.with_type(ConstraintType.ANY), ()))
                if not entering:
                    # As a room the stage starts in always was: relaxed, the waypoint kept
                    # inside it by a waypoint-edge bound, so the stage's direction still leads.
                    out.append(BoundConstraint(self._stay_spec(name, stage), (term,)))
            else:
                out.append(BoundConstraint(c.spec, (term,)))
        spec = self.k.graph.stages[stage - 1]
        moved = any(how in ("enter", "leave") for _, _, how in placed)
        if moved and spec.direction is Direction.FRONT and spec.turn_deg is None:
            # "Leave the bedroom", "head into the kitchen": the room's doorway sets the way,
            # whatever the robot faces; a stated left, right or back still holds.
            prev = waypoint_name(stage - 1)
            out = [c for c in out if not (c.spec.ctype is ConstraintType.ANGLE
                                          and c.spec.parents == (prev,))]  # fmt: skip
        return tuple(out)

    @staticmethod
    def _stay_spec(name: str, stage: int) -> Constraint:
        """The waypoint-edge constraint that carries a region bound on waypoint `name`."""
        prev = waypoint_name(stage - 1)
        return Constraint(ConstraintType.ANY, name, (prev,), stage, EdgeRole.WAYPOINT)

    def _along_start(self, seg: Segmentation, origin: XY) -> RegionBandTerm | None:
        """The bound of a stage along the passage it starts in: out of every other region."""
        cfg = self.config.rooms
        label = seg.label_at(origin)
        if not cfg.along_stays_out or label == 0:
            return None
        return outside_other_regions(seg, label, cfg.along_depth_m)

    def _in_objects_room(
        self, c: BoundConstraint, coords: Mapping[str, XY], seg: Segmentation
    ) -> BoundConstraint:
        """A near or between constraint gains "in the same region as its objects": one stands
        next to the bed in the bed's room, not behind the wall (or a door) beside it."""
        if c.spec.relation not in (Relation.NEAR, Relation.WEAVE) or not c.terms:
            return c
        objects = [p for p in c.spec.parents if p in coords and self._is_object(p)]
        labels = {seg.label_at(coords[p], snap_m=0.8) for p in objects}
        if len(labels) != 1 or 0 in labels:
            return c
        term = region_band(seg, labels.pop(), self.config.rooms.object_room_depth_m, math.inf)
        return BoundConstraint(c.spec, (*c.terms, term))

    def _is_object(self, node_name: str) -> bool:
        node = self._node_or_none(node_name)
        return node is not None and node.kind is NodeKind.OBJECT

    def _is_room(self, node_name: str) -> bool:
        node = self._node_or_none(node_name)
        return node is not None and node.ref is not None and node.ref.room

    def _node_or_none(self, node_name: str) -> GraphNode | None:
        """K's node of that name (a constraint's parent may be "robot" or a frontier)."""
        try:
            return self.k.node(node_name)
        except GcvlnError:
            return None

    # -- the parts, for the agent's re-solves ---------------------------------------------------
    def bind_waypoint(
        self,
        name: str,
        coords: Mapping[str, XY],
        outlines: Mapping[str, Outline],
        rooms: bool = True,
    ) -> tuple[BoundConstraint, ...]:
        """K's constraints on waypoint `name`, with line of sight to the objects that place it
        (config.solver.object_line_of_sight) and the room bound of a stage that starts inside the
        room it names (config.rooms.inside_bounds)."""
        stage = self.k.node(name).stage
        constraints = self.k.bind(name, coords, self.start_yaw_rad, outlines)
        if rooms and self.config.rooms.segments:
            constraints = self._room_terms(name, constraints, coords)
        if self.config.solver.object_line_of_sight:
            constraints = add_line_of_sight(
                self.k, constraints, dict(coords), self.obstacle_field(), outlines,
                self.config.solver.line_of_sight_skip_m,
            )  # fmt: skip
        if self.config.solver.object_side:
            grid = self.view.grid
            constraints = add_side_terms(
                constraints, outlines, grid.frame, grid.occupied, grid.unknown
            )
        box = self.room_bounds.get(stage)
        if box is None:
            return constraints
        stay = Constraint(ConstraintType.ANY, name, (waypoint_name(stage - 1),), stage,
                          EdgeRole.WAYPOINT)  # fmt: skip
        return (*constraints, BoundConstraint(stay, (InsideBoxTerm(box),)))

    def p1(
        self,
        constraints: tuple[BoundConstraint, ...],
        origin_xy: XY,
        level: int,
        last: bool,
        robot_xy: XY,
        landmarks_xy: Sequence[XY] = (),
    ) -> list[WaypointSolution]:
        """P1 from origin_xy (the stage's start) over the domain reached from robot_xy; the
        last waypoint (`last`) counts open space. Seeded by the tree level. With no solution
        within r_max and config solver.stretch_to_landmarks, once more with r_max reaching the
        stage's farthest landmark (`landmarks_xy`) and beyond it by landmark_margin_m: "follow
        the corridor to the door at its end" when the door is 10 m away."""
        sols = self._p1(constraints, origin_xy, level, last, robot_xy, self.config)
        if not sols and has_optional_terms(constraints):
            # No stop on the named side, or none along the passage: the bounds that may go.
            constraints = without_optional_terms(constraints)
            sols = self._p1(constraints, origin_xy, level, last, robot_xy, self.config)
        cfg = self.config.solver
        if sols or not cfg.stretch_to_landmarks or not landmarks_xy:
            return sols
        far = max(math.dist(origin_xy, xy) for xy in landmarks_xy) + cfg.landmark_margin_m
        far = min(far, cfg.stretch_max_factor * cfg.r_max_m)
        if far <= cfg.r_max_m:
            return sols
        stretched = dataclasses.replace(self.config, solver=dataclasses.replace(cfg, r_max_m=far))
        return self._p1(constraints, origin_xy, level, last, robot_xy, stretched)

    def _p1(
        self,
        constraints: tuple[BoundConstraint, ...],
        origin_xy: XY,
        level: int,
        last: bool,
        robot_xy: XY,
        config: AgentConfig,
    ) -> list[WaypointSolution]:
        domain = self.domain(robot_xy, origin_xy, config)
        return solve_p1(
            constraints, origin_xy, config, domain, self.solver, config.seed + level,
            self._clearance(last), self._travel(domain, origin_xy, config),
        )  # fmt: skip

    def _travel(
        self, domain: ReachableDomain, origin_xy: XY, config: AgentConfig
    ) -> TravelField | None:
        """Travel from origin_xy through the cells the robot's centre can go (the domain's
        connected cells), for the shorter-drive preference; None when it is off."""
        cfg = config.solver
        if not (cfg.objective_shaping and cfg.tie_break_per_m > 0.0 and cfg.tie_break_along_map):
            return None
        passable = domain.connected if domain.connected is not None else domain.mask
        if passable.size == 0:
            return None
        return TravelField.from_component(domain.frame, passable, origin_xy)

    def landmarks(
        self, constraints: Sequence[BoundConstraint], coords: Mapping[str, XY]
    ) -> list[XY]:
        """Where the objects (and rooms) that place a waypoint stand on the branch."""
        out = []
        for c in constraints:
            for p in c.spec.parents:
                if p in coords and self._is_object(p):
                    out.append(coords[p])
        return out

    def frontiers(
        self,
        stage: int,
        level: int,
        coords: Mapping[str, XY],
        origin_xy: XY,
        robot_xy: XY,
        explored_xy: Sequence[XY],
        found: bool,
        room: str | None = None,
    ) -> list[XY]:
        """Points to explore toward for an object of `stage` (solved at tree `level`): frontier
        clusters within r_max of the stage's start, led by the stage's direction (else the
        direction of travel); on a fully known map, which has no frontier, points along the
        stage's direction from the robot when nothing was `found`. For `room` (a room being
        searched for), with rooms.frontier_other_room_penalty, a frontier in a region whose
        markers say another room type (a toilet when the bedroom is sought) ranks lower."""
        cfg = self.config
        yaw = self.start_yaw_rad
        if self.view.fully_known:
            if found:
                return []
            return direction_frontiers(
                self.k, stage, coords, yaw, robot_xy, cfg, self.domain(robot_xy, origin_xy),
                cfg.seed + level,
            )  # fmt: skip
        found_points = frontier_points(
            self.view.grid, self.domain(robot_xy, origin_xy), origin_xy, cfg.solver.r_max_m,
            self.k.stage_direction_rad(stage, coords, yaw), list(explored_xy),
            limit=cfg.tree.exploration_branches,
            range_from_xy=robot_xy if cfg.tree.explore_from_robot else None,
            travel_heading_rad=self.k.reference_heading_rad(stage, coords, yaw),
            score_offset=self._other_room_offset(room, robot_xy),
        )  # fmt: skip
        return [f.xy for f in found_points]

    def _other_room_offset(self, room: str | None, robot_xy: XY) -> Callable[[XY], float] | None:
        """The frontier score's offset while room `room` is sought: minus
        rooms.frontier_other_room_penalty in a region that is, by its markers, another room
        type (not the one the robot stands in, whose doorways lead on); None when off."""
        penalty = self.config.rooms.frontier_other_room_penalty
        if room is None or penalty <= 0.0 or not self.config.rooms.segments:
            return None
        if room_key(room) is None:
            return None  # a passage, a foyer or a room type without markers: nothing to compare
        objects = self.view.object_candidates()
        seg = self._segmentation(objects)
        here = seg.label_at(robot_xy)

        def offset(xy: XY) -> float:
            label = seg.label_at(xy, snap_m=OBJECT_SNAP_M)
            if label in (0, here):
                return 0.0
            return -penalty if self.rooms.named_otherwise(room, label, seg, objects) else 0.0

        return offset

    def domain(
        self, robot_xy: XY, origin_xy: XY, config: AgentConfig | None = None
    ) -> ReachableDomain:
        """P1's reachable domain: the cells the robot reaches from robot_xy (unknown space
        beyond the map's edge included: the map grows to cover r_max around both points)."""
        cfg = config or self.config
        reach = cfg.solver.r_max_m + 1.0
        grid = self.view.grid
        grid.ensure_covers(
            (min(origin_xy[0], robot_xy[0]) - reach, min(origin_xy[1], robot_xy[1]) - reach),
            (max(origin_xy[0], robot_xy[0]) + reach, max(origin_xy[1], robot_xy[1]) + reach),
        )
        return reachable_domain(
            grid,
            (robot_xy[0], robot_xy[1]),
            self.footprint_radius_m,
            cfg.solver.waypoint_clearance_m,
            max_travel_m=cfg.solver.reach_travel_factor * cfg.solver.r_max_m,
        )

    def _clearance(self, last: bool) -> ClearanceField | None:
        """The map's clearance field for the last waypoint (open space counts there)."""
        if not last or self.config.solver.final_open_space_per_m <= 0.0:
            return None
        return self.obstacle_field()

    def obstacle_field(self) -> ClearanceField:
        """The clearance field of the map's obstacle cells as they are now (computed once per
        map version: one decision binds, solves and ranks with the same field)."""
        grid = self.view.grid
        cached = self._obstacle_cache
        if cached is None or cached[0] != grid.version:
            cached = (grid.version, ClearanceField.from_obstacles(grid.frame, grid.occupied))
            self._obstacle_cache = cached
        return cached[1]

    def relax(self, name: str, why: str) -> None:
        """Replace every constraint on or from `name` by type 4 (a node nobody can see)."""
        self.relaxed[name] = why
        constraints = tuple(
            c.with_type(ConstraintType.ANY)
            if (c.child == name or name in c.parents) and c.ctype is not ConstraintType.ANY
            else c
            for c in self.k.constraints
        )
        self.k = dataclasses.replace(self.k, constraints=constraints)
        level = logging.INFO if why.endswith(BY_DESIGN) else logging.WARNING
        log.log(level, "%s relaxed: %s", name, why)
        self.events.emit(
            "relaxed", f"{name}: {why}", node=name, level=logging.getLevelName(level).lower()
        )
