"""Solving whichever node of K the navigation tree asks for: the one call an agent makes.

`solve_node` binds the node's constraints from the tree's path coordinates, then solves P1
(waypoints) or filters the caller's object candidates (objects, rooms), measuring r_max from
where the robot stands. `direction_frontiers` proposes exploration points along a stage's
direction, for a caller whose map has no better frontiers (e.g. a fully known map).
Map frame, metres; headings in radians.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from gcvln.config import AgentConfig
from gcvln.graph.constraint_graph import GraphConstraint, NodeKind
from gcvln.graph.library import XY, BoundConstraint, Constraint, ConstraintType, EdgeRole
from gcvln.graph.terms import Outline
from gcvln.solver.line_of_sight import add_line_of_sight
from gcvln.solver.objects import ObjectCandidate, ObjectSolution, solve_object
from gcvln.solver.open_space import ClearanceField
from gcvln.solver.problem import Reachable, WaypointProblem, WaypointSolution, WaypointSolver
from gcvln.solver.raster import RasterSolver
from gcvln.solver.shaping import shape_objective


@dataclass(frozen=True)
class NodeSolve:
    """The outcome of one solve: the bound constraints and the solutions, best first."""

    node: str
    constraints: tuple[BoundConstraint, ...]
    solutions: tuple[WaypointSolution | ObjectSolution, ...]
    origin_xy: XY


def solve_node(
    k: GraphConstraint,
    name: str,
    coords: dict[str, XY],
    start_yaw_rad: float,
    robot_xy: XY,
    config: AgentConfig,
    solver: WaypointSolver,
    reachable: Reachable | None = None,
    objects: Sequence[ObjectCandidate] = (),
    rooms: Sequence[ObjectCandidate] = (),
    matcher: Any = None,
    rng_seed: int | None = None,
    outlines: Mapping[str, Outline] | None = None,
    clearance: ClearanceField | None = None,
    obstacles: ClearanceField | None = None,
) -> NodeSolve:
    """Solve node `name` of K from the solved `coords` of its path (tree.path_coords()).

    robot_xy: where the robot stands (tree.drive_point()): r_max, the object search range and
    the objective's shorter-drive tie-break (config.objective_shaping) are measured from it.
    objects/rooms: the candidates on the caller's map (rooms for nodes with ObjectRef.room).
    matcher: LabelMatcher, callable or None (exact labels).
    outlines: the footprints of solved object nodes (tree.path_outlines()); clearance: the map's
    clearance field, given for the last waypoint so that open space counts; obstacles: the map's
    clearance field for any waypoint, so that near, pass and through objects must be in sight
    (config.object_line_of_sight).
    """
    node = k.node(name)
    bound = k.bind(name, coords, start_yaw_rad, outlines)
    found: tuple[WaypointSolution | ObjectSolution, ...]
    if node.kind is NodeKind.WAYPOINT:
        if config.object_line_of_sight:
            bound = add_line_of_sight(
                k, bound, coords, obstacles, outlines, config.line_of_sight_skip_m
            )
        shaped = shape_objective(bound, robot_xy, config, clearance)
        problem = WaypointProblem.from_config(shaped, robot_xy, config, reachable, rng_seed)
        found = tuple(solver.solve(problem))
    else:
        ref = node.ref
        assert ref is not None, f"object node {name} has no reference"
        found = tuple(
            solve_object(
                ref.name,
                bound,
                rooms if ref.room else objects,
                robot_xy,
                config,
                direction_rad=k.stage_direction_rad(node.stage, coords, start_yaw_rad),
                ordinal=ref.ordinal,
                matcher=matcher,
                travel_rad=k.reference_heading_rad(node.stage, coords, start_yaw_rad),
                count_from_xy=k.reference_segment_start(node.stage, coords),
                sight=obstacles if config.object_line_of_sight else None,
            )
        )
    return NodeSolve(name, bound, found, (float(robot_xy[0]), float(robot_xy[1])))


def direction_frontiers(
    k: GraphConstraint,
    stage: int,
    coords: dict[str, XY],
    start_yaw_rad: float,
    robot_xy: XY,
    config: AgentConfig,
    reachable: Reachable | None = None,
    rng_seed: int | None = None,
) -> list[XY]:
    """Up to config.exploration_branches reachable points toward the stage's direction (any
    direction when unknown), farther than L from the robot: P1 of a type 1 (or 4) constraint
    centred on the robot."""
    direction = k.stage_direction_rad(stage, coords, start_yaw_rad)
    spec = Constraint(
        ConstraintType.ANY if direction is None else ConstraintType.ANGLE,
        "frontier",
        ("robot",),
        stage,
        EdgeRole.WAYPOINT,
        heading_offset_deg=None if direction is None else 0.0,
        angle_tolerance_deg=config.angle_tolerance_deg,
    )
    bound = spec.bind({"robot": robot_xy}, direction or 0.0)
    problem = WaypointProblem.from_config((bound,), robot_xy, config, reachable, rng_seed)
    far = [
        s.xy
        for s in RasterSolver(config.solver_coarse_factor).solve(problem)
        if math.dist(s.xy, robot_xy) > config.exclusion_radius_m
    ]
    return far[: config.exploration_branches]
