"""Every hyperparameter and ablation switch of the agent, in one typed, flat config object.

Each field is overridable by name (a scenario's `agent.params`, `--set agent.params.NAME=VALUE`).
Fields marked "project choice" are not given by the paper; method.md says why they are set so.
"""

from __future__ import annotations

import dataclasses
import difflib
import enum
from collections.abc import Mapping
from dataclasses import dataclass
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


@dataclass(frozen=True)
class AgentConfig:
    """Hyperparameters of GC-VLN as this project runs it. Units are in the names."""

    # Constraint library (paper defaults for types 1-5).
    angle_tolerance_deg: float = 45.0
    distance_m: float = 1.5
    distance_tolerance_m: float = 1.5
    # Project choices: type 6 distance = farther weave object + this, tolerance below.
    weave_extra_distance_m: float = 1.0
    weave_distance_tolerance_m: float = 1.0
    # Project choice: a stated distance d gets tolerance ratio * d.
    stated_distance_tolerance_ratio: float = 0.5

    # Solver (P1). Project defaults: the paper gives none.
    exclusion_radius_m: float = 1.0
    max_solutions: int = 3
    r_max_m: float = 6.0
    # raster | slsqp. Raster is the default: SLSQP misses the 5 ms median target by far
    # (testbench bench --only solver).
    solver: str = "raster"
    solver_seeds: int = 12
    solver_grid_m: float = 0.05
    # Project choice: the raster solver scores a lattice this many times coarser first, then
    # refines; 1 = exhaustive search of the solver_grid_m lattice.
    solver_coarse_factor: int = 4

    # Navigation tree.
    max_expansions: int = 40
    budget_fraction: float = 0.8
    exploration_branches: int = 2

    # Perception and mapping.
    map_cell_m: float = 0.05
    perception_range_m: float = 5.0
    scan_views: int = 8
    obstacle_min_height_m: float = 0.1
    min_sightings: int = 2
    detection_min_score: float = 0.3
    label_matcher: str = "lexical"  # lexical | embedding

    # Local motion.
    waypoint_tolerance_m: float = 0.35
    unknown_cell_cost: float = 3.0
    replan_period_s: float = 1.0
    stuck_timeout_s: float = 6.0
    sensor_timeout_s: float = 10.0
    # Agent behaviour (project choices, gcvln/agent/). A drive that ends on the reachable
    # point nearest a blocked waypoint counts as arrived within this distance of it:
    waypoint_accept_m: float = 1.0
    # P1's reachable domain and frontiers keep this clearance beyond the footprint radius:
    waypoint_clearance_m: float = 0.1
    # and are bounded along the map: only cells the robot reaches within this multiple of r_max
    # of travel (FMM over free and unknown cells), so a point just behind a wall whose only
    # way round is a long detour is out of P1's domain (0 = no bound, the straight r_max only).
    reach_travel_factor: float = 1.5
    # No new 360-degree scan within this distance of an earlier scan position:
    scan_skip_m: float = 1.0
    # P1's objective as solve_waypoint shapes it (gcvln/solver/shaping.py; feasible
    # sets unchanged; the agent and `testbench plan` alike). False = the paper's plain objective.
    objective_shaping: bool = True
    # Weight of the waypoint edge's angle term when objects constrain the waypoint (1 = paper),
    waypoint_angle_weight_with_objects: float = 0.0
    # and a preference for the shorter drive from the parent, objective units per m (0 = paper):
    # of two stops that meet the instruction about as well, the one on the near side ("stop at
    # the bed" on the side one comes from, not round its far side). Chosen on the library
    # (docs/method-notes.md: 0.01, a bare tie-break, and 0.1 measured).
    tie_break_per_m: float = 0.1
    # Distance baseline d of a "near" object's type 5 (built into K by build_graph_constraint,
    # so the agent and `testbench plan` agree). Project choice: "stop next to X" is 1 m from
    # X's visible centre, where a one-camera map puts it; the paper's generic d is 1.5 m (set
    # 1.5 for the paper's value; the library's SR with each: docs in the commit that set it).
    near_distance_m: float = 1.0
    # Near and pass objects measure type 5's distance from the object's outline (its footprint
    # rectangle on the map) rather than its centre (project choice: "the foot of the bed" or
    # "by the stairs" is about the edge one stands at; False: the paper's centre distance),
    # with this d for "near" (the edge is closer than the centre; pass keeps distance_m).
    near_from_outline: bool = False
    near_outline_distance_m: float = 0.75
    # The last waypoint prefers open space: its objective gains this much per metre of
    # clearance from known obstacles, up to open_space_cap_m (project choice: one stops where
    # a person would stand, in front of the bookshelf rather than wedged beside it; 0: off).
    final_open_space_per_m: float = 0.3
    # A waypoint found out of reach on the way (the map now shows a wall where it knew nothing)
    # is solved again once on the updated map before the tree backtracks to its siblings,
    # which were solved on the same stale map (project choice; False: backtrack at once).
    resolve_unreachable: bool = True
    # A drive to an intermediate waypoint that ends short (out of reach, stuck) where the robot
    # stands meets every constraint of that waypoint, at least L from the stage's start: the
    # waypoint is taken as reached there, before re-solving or backtracking (project choice:
    # "go down the hallway" ends where the hallway does; False: re-solve, then backtrack).
    accept_drive_end: bool = True
    # A near, pass or through object must be in sight of the waypoint it places: no known
    # obstacle on the straight segment between them, bar the last line_of_sight_skip_m next to
    # the object (project choice: the paper's straight-line sets reach through walls, so "stop
    # by the stairs" lands in the next room and "through the door" in the room beside; False:
    # the paper's sets).
    object_line_of_sight: bool = True
    line_of_sight_skip_m: float = 0.15
    open_space_cap_m: float = 0.75
    # "Into the kitchen" (a room node with relation through): type 5 around the room's centre
    # (project choice: arrive in the room) instead of method.md's type 3 beyond it (False).
    room_through_as_near: bool = True
    # "Walk across the kitchen" when the stage starts inside the kitchen: its waypoint stays in
    # the room's inferred extent (project choice; False: the room is relaxed to type 4 only).
    room_inside_bounds: bool = True
    # The last waypoint: re-solved this many times on arrival with its objects where the map
    # now puts them, and reached within this tolerance.
    final_refinements: int = 1
    final_tolerance_m: float = 0.2

    # Ablation switch and the seed for every random choice of the agent.
    ablation: Ablation = Ablation.NONE
    seed: int = 0

    @classmethod
    def field_names(cls) -> list[str]:
        return [f.name for f in dataclasses.fields(cls)]

    def with_params(self, params: Mapping[str, Any]) -> AgentConfig:
        """A copy with the named fields replaced; unknown names and bad values raise ConfigError."""
        names = self.field_names()
        types = {f.name: f.type for f in dataclasses.fields(self)}
        updates: dict[str, Any] = {}
        for name, value in params.items():
            if name not in names:
                hint = difflib.get_close_matches(name, names, n=1)
                suggestion = f" (did you mean '{hint[0]}'?)" if hint else ""
                raise ConfigError(f"unknown agent parameter '{name}'{suggestion}")
            updates[name] = _coerce(name, str(types[name]), value)
        return dataclasses.replace(self, **updates)


def _coerce(name: str, type_name: str, value: Any) -> Any:
    try:
        if type_name == "bool":
            if isinstance(value, bool):
                return value
            if isinstance(value, str) and value.lower() in ("true", "false", "1", "0"):
                return value.lower() in ("true", "1")
            raise ValueError
        if type_name == "float":
            if isinstance(value, bool):
                raise ValueError
            return float(value)
        if type_name == "int":
            if isinstance(value, bool) or (isinstance(value, float) and not value.is_integer()):
                raise ValueError
            return int(value)
        if type_name == "str":
            if not isinstance(value, str):
                raise ValueError
            return value
        if type_name == "Ablation":
            return Ablation(value)
    except ValueError:
        pass
    else:
        return value
    if type_name == "Ablation":
        allowed = ", ".join(a.value for a in Ablation)
        raise ConfigError(f"agent parameter '{name}': '{value}' is not one of {allowed}")
    raise ConfigError(f"agent parameter '{name}' must be a {type_name}, got {value!r}")
