"""Every hyperparameter and ablation switch of the agent: one typed config tree, in groups.

`AgentConfig` holds the groups solver, tree, perception, navigator, scan, rooms and budget,
plus the ablation, the seed and the sensor timeout. Every field is overridable by name (a
scenario's `agent.params`, `--set agent.params.GROUP.FIELD=VALUE`), and so is each field under
its flat name (`--set agent.params.exclusion_radius_m=0.8`; a renamed field keeps its old flat
name, e.g. `scan_views` for scan.views). Values are parsed by the fields' annotations.
Fields marked "project choice" are not given by the paper; docs/method-notes.md says why they
are set so. Units are in the names.
"""

from __future__ import annotations

import dataclasses
import difflib
import enum
import functools
import math
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from gcvln.errors import ConfigError


class Ablation(str, enum.Enum):
    """The paper's ablations (table 3); `none` is the full approach."""

    NONE = "none"
    RELAX_CONSTRAINTS = "relax_constraints"
    NO_WAYPOINT_CONSTRAINTS = "no_waypoint_constraints"
    NO_OBJECT_CONSTRAINTS = "no_object_constraints"
    NO_UNARY = "no_unary"
    NO_MULTI = "no_multi"
    REARRANGE_TOPOLOGICAL_SORT = "rearrange_topological_sort"
    RANDOM_SOLUTION_ORDER = "random_solution_order"
    RANDOM_SOLVER = "random_solver"
    SIMPLIFY_TREE = "simplify_tree"
    NO_BACKTRACKING = "no_backtracking"


def _flat(default: Any, name: str) -> Any:
    """A field whose flat name (the one before the groups) differs from its own."""
    return field(default=default, metadata={"flat": name})


@dataclass(frozen=True)
class SolverConfig:
    """The constraint library, P1 (waypoints), the object search and P1's objective."""

    # Constraint library (paper defaults for types 1-5).
    angle_tolerance_deg: float = 45.0
    distance_m: float = 1.5
    distance_tolerance_m: float = 1.5
    # Project choices: type 6 distance = farther weave object + this, tolerance below.
    weave_extra_distance_m: float = 1.0
    weave_distance_tolerance_m: float = 1.0
    # "Wait between the bed and the wardrobe" (a weave in the last stage): the stop is in the
    # gap, within 0.3 x its width + half the tolerance above of its middle (False: just beyond
    # the gap, as for passing between).
    stop_in_gap: bool = True
    # Project choice: a stated distance d gets tolerance ratio * d.
    stated_distance_tolerance_ratio: float = 0.5
    # Distance baseline d of a "near" object's type 5 (built into K by build_graph_constraint,
    # so the agent and `testbench plan` agree). Project choice: "stop next to X" is 1 m from
    # X's visible centre, where a one-camera map puts it; the paper's generic d is 1.5 m.
    near_distance_m: float = 1.0
    # Near and pass objects measure type 5's distance from the object's outline (its footprint
    # rectangle on the map) rather than its centre (project choice: "the foot of the bed" or
    # "by the stairs" is about the edge one stands at; False: the paper's centre distance),
    # with this d for "near" (the edge is closer than the centre; pass keeps distance_m).
    near_from_outline: bool = False
    near_outline_distance_m: float = 0.75

    # P1. Project defaults: the paper gives none.
    exclusion_radius_m: float = 1.0
    max_solutions: int = 3
    r_max_m: float = 6.0
    # raster | slsqp. Raster is the default: SLSQP misses the 5 ms median target by far
    # (testbench bench --only solver).
    method: str = _flat("raster", "solver")
    seeds: int = _flat(12, "solver_seeds")
    grid_m: float = _flat(0.05, "solver_grid_m")
    # Project choice: the raster solver scores a lattice this many times coarser first, then
    # refines; 1 = exhaustive search of the grid_m lattice.
    coarse_factor: int = _flat(4, "solver_coarse_factor")
    # P1's reachable domain and frontiers keep this clearance beyond the footprint radius:
    waypoint_clearance_m: float = 0.1
    # and are bounded along the map: only cells the robot reaches within this multiple of r_max
    # of travel (FMM over free and unknown cells), so a point just behind a wall whose only
    # way round is a long detour is out of P1's domain (0 = no bound, the straight r_max only).
    reach_travel_factor: float = 1.5
    # A stage longer than r_max ("follow the corridor to the door at its end", 10 m away):
    # when P1 has no solution within r_max, it is solved once more with r_max reaching the
    # stage's farthest landmark and landmark_margin_m beyond it (at most stretch_max_factor x
    # r_max). False: the paper's fixed r_max.
    stretch_to_landmarks: bool = True
    landmark_margin_m: float = 3.0
    stretch_max_factor: float = 4.0

    # P1's objective as solve_waypoint shapes it (gcvln/solver/shaping.py; feasible sets
    # unchanged; the agent and `testbench plan` alike). False = the paper's plain objective.
    objective_shaping: bool = True
    # Weight of the waypoint edge's angle term when objects constrain the waypoint (1 = paper),
    waypoint_angle_weight_with_objects: float = 0.0
    # and a preference for the shorter drive from the parent, objective units per m (0 = paper):
    # of two stops that meet the instruction about as well, the one on the near side ("stop at
    # the bed" on the side one comes from, not round its far side). Chosen on the library
    # (docs/method-notes.md: 0.01, a bare tie-break, and 0.1 measured).
    tie_break_per_m: float = 0.1
    # The drive it measures is the travel along the known map from the parent, not the straight
    # line (project choice: after "go into the sitting room" the room's near side is the one
    # behind its door, not the one behind a wall; so is the near side of the object after it).
    # False: the straight line.
    tie_break_along_map: bool = True
    # The last waypoint prefers open space: its objective gains this much per metre of
    # clearance from known obstacles, up to open_space_cap_m (project choice: one stops where
    # a person would stand, in front of the bookshelf rather than wedged beside it; 0: off).
    final_open_space_per_m: float = 0.3
    open_space_cap_m: float = 0.75
    # A near, pass or through object must be in sight of the waypoint it places: no known
    # obstacle on the straight segment between them, bar the last line_of_sight_skip_m next to
    # the object (project choice: the paper's straight-line sets reach through walls, so "stop
    # by the stairs" lands in the next room and "through the door" in the room beside; False:
    # the paper's sets).
    object_line_of_sight: bool = True
    line_of_sight_skip_m: float = 0.15
    # With rooms.segments, an instance in the region the stage's search starts in ranks before
    # one in another region when their constraint scores tie ("go into the bedroom, then stop
    # in front of the TV": the bedroom's TV); doors are left out, they stand between two
    # (False: only the line of sight and the direction rank them).
    same_room_first: bool = True
    # "stop in front of the TV", "wait at the foot of the bed": the stop stands beyond the face
    # opposite the one against a wall (gcvln.solver.object_side; a plain near when the map
    # shows no face against a wall, or when no stop beyond it is found). Project choice:
    # the paper's near is the same all round. False: every near alike.
    object_side: bool = True


@dataclass(frozen=True)
class TreeConfig:
    """The navigation tree and the agent's decisions on its branches (project choices)."""

    max_expansions: int = 40
    exploration_branches: int = 2
    # Frontiers are sought within r_max of where the robot stands (after exploring: ahead of
    # it), not of the stage's start, so a landmark 10 m down a corridor is explored toward
    # (False: within r_max of the stage's start).
    explore_from_robot: bool = True
    # A waypoint found out of reach on the way (the map now shows a wall where it knew nothing)
    # is solved again once on the updated map before the tree backtracks to its siblings,
    # which were solved on the same stale map (False: backtrack at once).
    resolve_unreachable: bool = True
    # A drive to an intermediate waypoint that ends short (out of reach, stuck) where the robot
    # stands meets every constraint of that waypoint, at least L from the stage's start: the
    # waypoint is taken as reached there, before re-solving or backtracking ("go down the
    # hallway" ends where the hallway does; False: re-solve, then backtrack).
    accept_drive_end: bool = True
    # A drive that ends on the reachable point nearest a blocked waypoint counts as arrived
    # within this distance of it.
    waypoint_accept_m: float = 1.0
    # The last waypoint is re-solved this many times on arrival with its objects where the map
    # now puts them.
    final_refinements: int = 1


@dataclass(frozen=True)
class PerceptionConfig:
    """The BEV map, the detections folded into it and the label matcher."""

    map_cell_m: float = 0.05
    perception_range_m: float = 5.0
    obstacle_min_height_m: float = 0.1
    min_sightings: int = 2
    detection_min_score: float = 0.3
    # Imperfect detections (docs/method-notes.md): an instance is a landmark only when the mean
    # of its label's landmark_score_top_k best detection scores reaches landmark_min_score (a
    # look-alike class or a hallucination scores low every time; 0: off), and when at least
    # landmark_min_detection_rate of the frames that had it in clear view reported it, counted
    # as (hits + 1) / (views + 2) (a detection mapped where nothing is seen again; 0: off).
    landmark_min_score: float = 0.5
    landmark_score_top_k: int = 3
    landmark_min_detection_rate: float = 0.2
    # Optional (docs/method-notes.md): a detection's mask pixels within mask_bleed_px of a
    # nearer pixel of the same mask and well behind it are the background the mask spilled
    # onto at the object's outline (the wall behind a plant): dropped before the mask is
    # mapped. Off by default: it also splits thin door frames into two instances, which
    # miscounts "the second door" (0: every mask pixel is the object).
    mask_bleed_px: int = 0
    label_matcher: str = "lexical"  # lexical | embedding


@dataclass(frozen=True)
class NavigatorConfig:
    """Local motion: goal tolerances, replanning, stuck detection and recovery, speed."""

    waypoint_tolerance_m: float = 0.35
    final_tolerance_m: float = 0.2  # the last waypoint is reached within this
    unknown_cell_cost: float = 3.0
    replan_period_s: float = 1.0
    stuck_timeout_s: float = 6.0
    stuck_distance_m: float = 0.1
    stuck_rotation_rad: float = 0.3
    backoff_s: float = 1.5
    backoff_speed_m_s: float = 0.15
    rotate_s: float = 2.0
    max_recoveries: int = 3
    deviation_replan_m: float = 0.6
    blocked_lookahead_m: float = 2.0
    clear_footprint_fraction: float = 0.8  # mark this much of the footprint free under the robot
    clearance_m: float = 0.3  # paths keep this far beyond the inflation when there is room
    # When the inflated map leaves the goal out of reach, plan again on a fallback map and take
    # that plan if it gets nearer (docs/method-notes.md). On it, with trail_passable, the cells
    # the robot's centre has driven over are not blocked (the way back out of a squeeze, and
    # through a door that odometry drift has drawn shut: gcvln.planning.trail), and obstacles
    # are inflated by squeeze_m less than the footprint radius (door posts seen from afar come
    # out a cell too thick and seal a door the robot fits through; 0.05 is one cell; off by
    # default: the robot then squeezes into a closet the library expects it to pass by).
    squeeze_m: float = 0.0
    trail_passable: bool = True
    # A cap on the linear speed below the robot's own limit (None: the robot's limit).
    max_linear_speed_m_s: float | None = None


@dataclass(frozen=True)
class ScanConfig:
    """The 360-degree look-around at a waypoint (gcvln.agent.scan)."""

    views: int = _flat(8, "scan_views")
    # No new scan within this distance of an earlier scan position (project choice).
    skip_m: float = _flat(1.0, "scan_skip_m")
    speed_fraction: float = 0.6  # of the robot's angular speed limit
    heading_tolerance_rad: float = math.radians(4.0)
    gain: float = 2.5
    view_timeout_s: float = 4.0


@dataclass(frozen=True)
class RoomsConfig:
    """Rooms as graph nodes (gcvln.agent.rooms; project choices)."""

    # "Into the kitchen" (a room node with relation through): type 5 around the room's centre
    # (arrive in the room) instead of method.md's type 3 beyond it (False).
    through_as_near: bool = _flat(True, "room_through_as_near")
    # "Walk across the kitchen" when the stage starts inside the kitchen: its waypoint stays in
    # the room's inferred extent (False: the room is relaxed to type 4 only).
    inside_bounds: bool = _flat(True, "room_inside_bounds")
    # A room's extent is its marker objects' bounding box grown by this much (about half a
    # room: markers stand along its walls, and the robot standing inside is already "in" it).
    margin_m: float = 2.5
    # Rooms are regions of the map cut at its doorways (gcvln.agent.room_segments), named by
    # the marker objects in them; a hall or corridor is a region no marker names. "Into the
    # kitchen" ends at least enter_depth_m inside its region, "leave the kitchen" (through the
    # room the stage starts in) between leave_min_m and leave_max_m outside it, and "in the
    # kitchen, walk 2 m" stays inside it (False: marker centres and boxes, margin_m above).
    segments: bool = True
    door_max_width_m: float = 1.3
    enter_depth_m: float = 0.6
    leave_min_m: float = 0.5
    leave_max_m: float = 2.5
    # "Down the hall" from inside it ends in no other region deeper than along_depth_m (a room
    # off the hall, through its side door); the bound is dropped when no waypoint meets it.
    # Off by default (docs/method-notes.md: it costs study_turn_around on all 3 seeds); False:
    # the stage's direction alone leads.
    along_stays_out: bool = False
    along_depth_m: float = 0.3
    # With segments: "stop next to the bed" / "between the bed and the wardrobe" ends in the
    # region the objects stand in (at least object_room_depth_m inside it), not in a doorway
    # or behind it.
    same_room_as_object: bool = True
    # With segments, halls, corridors and foyers are located by their shape too ("walk out
    # into the hall"); off, a passage is relaxed to type 4 as a room without markers.
    locate_passages: bool = True
    # With locate_passages, a foyer, lobby or entrance hall is sought among the regions whose
    # markers weigh less than 1 for every room type (a chair alone, 0.3), room-
    # shaped ones before narrow ones (False: as a corridor: unmarked regions, narrowest first).
    entry_rooms_by_shape: bool = True
    # A hall or corridor is a region at most this wide (twice its largest clearance) and this
    # many times as long as wide.
    passage_max_width_m: float = 2.6
    passage_min_elongation: float = 2.5
    object_room_depth_m: float = 0.3
    # With segments, the words say where the robot stands: a room the stage goes out of
    # ("exit the study", "get out of the kitchen") is the region it starts in, whatever its
    # markers say, and one it goes into ("walk into the bedroom", "go to the kitchen") is not
    # (False: the markers of the start's region decide both).
    trust_motion: bool = True
    # With segments, unknown floor within this of where the robot stood counts as free (the
    # camera does not see the floor next to the robot; 0: off).
    stood_free_m: float = 1.6
    # With segments, after the scan at a waypoint that entered a room, the room is checked
    # again: when the markers now seen in its region say another room type more, the branch
    # backs off to the room's next candidate region (False: a room once chosen stays).
    recheck_entered: bool = True
    # With segments, an instruction that names a room prompts the detector for the markers of
    # every room type too, so a region is named by what stands in it, not only by what the
    # instruction asked for (False: only the named rooms' markers).
    prompt_every_room: bool = True
    # A room type's markers after its first, defining one (gcvln.agent.rooms.ROOM_PRIOR) weigh
    # this much in naming a region (1: all alike),
    secondary_marker_weight: float = 0.6
    # and a defining marker no other type lists (a bed, a toilet, a sofa, a refrigerator, a
    # desk) this much: more than two secondary markers of another type (a TV and an armchair
    # beside the bed; 1: as a shared one, such as the table of the dining and meeting rooms).
    defining_marker_weight: float = 2.0
    # With segments, while a room is sought, a frontier in a region whose markers say another
    # room type (a toilet seen when the bedroom is sought) scores this much lower (the score is
    # log(size) plus up to 2 for the stage's direction; 0: off, frontiers by size and
    # direction alone).
    frontier_other_room_penalty: float = 3.0


@dataclass(frozen=True)
class BudgetConfig:
    """The agent's own limits as a share of the scenario's (method.md section 6)."""

    fraction: float = _flat(0.8, "budget_fraction")


@dataclass(frozen=True)
class AgentConfig:
    """Hyperparameters of GC-VLN as this project runs it, in groups. Units are in the names."""

    solver: SolverConfig = field(default_factory=SolverConfig)
    tree: TreeConfig = field(default_factory=TreeConfig)
    perception: PerceptionConfig = field(default_factory=PerceptionConfig)
    navigator: NavigatorConfig = field(default_factory=NavigatorConfig)
    scan: ScanConfig = field(default_factory=ScanConfig)
    rooms: RoomsConfig = field(default_factory=RoomsConfig)
    budget: BudgetConfig = field(default_factory=BudgetConfig)
    # A sensor (or the detector) silent or failing this long is a fault.
    sensor_timeout_s: float = 10.0
    # Ablation switch and the seed for every random choice of the agent.
    ablation: Ablation = Ablation.NONE
    seed: int = 0

    @classmethod
    def field_names(cls) -> list[str]:
        """Every parameter's path: 'GROUP.FIELD' for the groups' fields, then the top level's."""
        return list(_paths())

    @classmethod
    def flat_names(cls) -> list[str]:
        """The flat names (one per field) accepted beside the paths."""
        return list(_flat_names())

    def with_params(self, params: Mapping[str, Any] | None = None, **named: Any) -> AgentConfig:
        """A copy with the named fields replaced: keys are flat names, 'GROUP.FIELD' paths or
        a group's name with a mapping of its fields. Values are parsed by the fields'
        annotations; unknown names and bad values raise ConfigError (its `key` names the
        offending parameter)."""
        updates: dict[str, dict[str, Any]] = {}
        for key, value in {**(params or {}), **named}.items():
            for (group, name), item, where in _expand(str(key), value):
                updates.setdefault(group, {})[name] = _coerce(group, name, item, where)
        top = updates.pop("", {})
        groups = {g: dataclasses.replace(getattr(self, g), **v) for g, v in updates.items()}
        return dataclasses.replace(self, **groups, **top)

    def to_json(self) -> dict[str, Any]:
        """Every field by group (the ablation by its value)."""
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if dataclasses.is_dataclass(value) and not isinstance(value, type):
                out[f.name] = dataclasses.asdict(value)
            else:
                out[f.name] = value.value if isinstance(value, enum.Enum) else value
        return out


# ---------------------------------------------------------------------------------------------
# names and parsing

Path = tuple[str, str]  # (group, field); group "" for AgentConfig's own fields


@functools.cache
def _groups() -> dict[str, type]:
    hints = typing.get_type_hints(AgentConfig)
    return {
        f.name: hints[f.name]
        for f in dataclasses.fields(AgentConfig)
        if dataclasses.is_dataclass(hints[f.name])
    }


@functools.cache
def _fields() -> dict[Path, tuple[dataclasses.Field[Any], Any]]:
    """(group, field) -> (the field, its resolved annotation)."""
    out: dict[Path, tuple[dataclasses.Field[Any], Any]] = {}
    groups = _groups()
    top_hints = typing.get_type_hints(AgentConfig)
    for f in dataclasses.fields(AgentConfig):
        if f.name in groups:
            hints = typing.get_type_hints(groups[f.name])
            for g in dataclasses.fields(groups[f.name]):
                out[(f.name, g.name)] = (g, hints[g.name])
        else:
            out[("", f.name)] = (f, top_hints[f.name])
    return out


@functools.cache
def _paths() -> dict[str, Path]:
    return {(f"{g}.{n}" if g else n): (g, n) for g, n in _fields()}


@functools.cache
def _flat_names() -> dict[str, Path]:
    out: dict[str, Path] = {}
    for path, (f, _) in _fields().items():
        name = f.metadata.get("flat", f.name)
        if name in out:
            raise AssertionError(f"two config fields share the flat name '{name}'")
        out[name] = path
    return out


def _expand(key: str, value: Any) -> list[tuple[Path, Any, tuple[str, ...]]]:
    """One params entry -> (the (group, field) it sets, the value, where it is in params)."""
    groups = _groups()
    if key in groups and isinstance(value, Mapping):
        known = [f.name for f in dataclasses.fields(groups[key])]
        out: list[tuple[Path, Any, tuple[str, ...]]] = []
        for name, item in value.items():
            if name not in known:
                raise _unknown(f"{key}.{name}", str(name), known, (key, str(name)))
            out.append(((key, str(name)), item, (key, str(name))))
        return out
    flat = _flat_names()
    if key in flat:
        return [(flat[key], value, (key,))]
    paths = _paths()
    if key in paths:
        return [(paths[key], value, (key,))]
    if key in groups:
        raise ConfigError(
            f"agent parameter group '{key}' takes a mapping of its fields "
            f"({', '.join(f.name for f in dataclasses.fields(groups[key]))}), got {_shown(value)}",
            (key,),
        )
    raise _unknown(key, key, [*flat, *paths, *groups], (key,))


def _unknown(shown: str, name: str, known: list[str], key: tuple[str, ...]) -> ConfigError:
    hint = difflib.get_close_matches(name, known, n=1)
    suggestion = f" (did you mean '{hint[0]}'?)" if hint else ""
    return ConfigError(f"unknown agent parameter '{shown}'{suggestion}", key)


def _coerce(group: str, field_name: str, value: Any, where: tuple[str, ...]) -> Any:
    """`value` as the annotation of the field wants it; ConfigError (at `where`) if it is not
    one. Ints are counts or seeds (never negative); floats must be finite."""
    _, hint = _fields()[(group, field_name)]
    name = ".".join(where)  # as the caller wrote it
    optional, base = _optional(hint)
    if value is None or (optional and isinstance(value, str) and value.lower() in ("none", "null")):
        if optional:
            return None
        raise ConfigError(f"agent parameter '{name}' needs a value", where)
    if isinstance(value, Mapping | list | tuple | set):
        raise ConfigError(
            f"agent parameter '{name}' must be {_kind(base)},"
            f" got {type(value).__name__} {_shown(value)}",
            where,
        )
    try:
        return _parse(base, value, name, where)
    except (ValueError, TypeError):
        pass
    if isinstance(base, type) and issubclass(base, enum.Enum):
        allowed = ", ".join(str(m.value) for m in base)
        raise ConfigError(f"agent parameter '{name}': '{value}' is not one of {allowed}", where)
    raise ConfigError(f"agent parameter '{name}' must be {_kind(base)}, got {_shown(value)}", where)


def _parse(base: Any, value: Any, name: str, where: tuple[str, ...]) -> Any:
    if base is bool:
        if isinstance(value, bool):
            return value
        if isinstance(value, str) and value.lower() in ("true", "false", "1", "0"):
            return value.lower() in ("true", "1")
        raise ValueError
    if base is int:
        if isinstance(value, bool) or (isinstance(value, float) and not value.is_integer()):
            raise ValueError
        try:
            count = int(value)
        except OverflowError:  # float("inf")
            raise ValueError from None
        if count < 0:
            message = f"agent parameter '{name}' must be 0 or more, got {_shown(value)}"
            raise ConfigError(message, where)
        return count
    if base is float:
        if isinstance(value, bool):
            raise ValueError
        try:
            number = float(value)
        except OverflowError:  # an integer past float's range (10**400)
            number = math.inf
        if not math.isfinite(number):
            message = f"agent parameter '{name}' must be finite, got {_shown(value)}"
            raise ConfigError(message, where)
        return number
    if base is str:
        if not isinstance(value, str):
            raise ValueError
        return value
    if isinstance(base, type) and issubclass(base, enum.Enum):
        return base(value)
    raise TypeError(f"no parser for {base!r}")  # a field type this module does not know


def _optional(hint: Any) -> tuple[bool, Any]:
    """(whether None is allowed, the type without None) of an annotation."""
    if typing.get_origin(hint) in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(hint) if a is not type(None)]
        if len(args) == 1:
            return True, args[0]
    return False, hint


def _kind(base: Any) -> str:
    if isinstance(base, type) and issubclass(base, enum.Enum):
        return "one of " + ", ".join(str(m.value) for m in base)
    names = {bool: "true or false", int: "a whole number", float: "a number", str: "a string"}
    return names.get(base, getattr(base, "__name__", str(base)))


def _shown(value: Any, limit: int = 60) -> str:
    """A value for an error message, cut to `limit` characters (a 400-digit number, a long
    string)."""
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."
