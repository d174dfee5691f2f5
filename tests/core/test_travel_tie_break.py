"""The shorter-drive preference measured along the map (gcvln.solver.shaping, TravelField):
a room behind a wall is entered on the side of its door, not behind the wall."""

from __future__ import annotations

import numpy as np
import pytest

from gcvln.agent.explore import TravelField
from gcvln.config import AgentConfig
from gcvln.geometry.grid import GridFrame
from gcvln.graph import Constraint, ConstraintType, EdgeRole
from gcvln.graph.library import BoundConstraint
from gcvln.graph.terms import InsideBoxTerm
from gcvln.solver import solve_waypoint

ORIGIN = (2.0, 1.5)  # the stage's start, south of the wall
DOOR_X = (8.9, 9.1)  # the passage the robot's centre has through the wall's door


def _wall_with_door() -> tuple[GridFrame, np.ndarray]:
    """A 10 x 6 m map with a wall along y = 3, as the robot's centre sees it (grown by the
    footprint: 0.8 m thick), open for x in DOOR_X: the passable mask."""
    frame = GridFrame((0.0, 0.0), 0.05, (120, 200))
    xs, ys = frame.cell_centres()
    wall = (np.abs(ys - 3.0) < 0.4) & ~((xs > DOOR_X[0]) & (xs < DOOR_X[1]))
    return frame, ~wall


def _room_constraint() -> tuple[BoundConstraint, ...]:
    """Feasibility only: the waypoint inside the room north of the wall (y >= 3.5)."""
    spec = Constraint(ConstraintType.ANY, "w1", ("w0",), 1, EdgeRole.WAYPOINT)
    return (BoundConstraint(spec, (InsideBoxTerm((0.3, 9.7, 3.5, 5.7)),)),)


def test_travel_field_goes_round_the_wall() -> None:
    frame, passable = _wall_with_door()
    field = TravelField.from_component(frame, passable, ORIGIN)
    assert field is not None
    behind, at_door = field(np.array([[2.0, 3.6], [9.0, 3.6]]))
    assert at_door == pytest.approx(np.hypot(7.0, 1.1) + 1.0, abs=0.4)  # to the door, up
    assert behind > at_door + 3.0  # round by the door: about 14 m, not 2.1 m
    assert field(np.array([[50.0, 50.0]]))[0] == np.inf  # off the map


@pytest.mark.parametrize("along_map", [True, False])
def test_a_room_behind_a_wall_is_entered_by_its_door(along_map: bool) -> None:
    frame, passable = _wall_with_door()
    field = TravelField.from_component(frame, passable, ORIGIN)
    cfg = AgentConfig().with_params(tie_break_along_map=along_map)
    solver_cfg = cfg.solver
    assert solver_cfg.tie_break_along_map is along_map

    def reachable(points: np.ndarray) -> np.ndarray:
        return np.asarray(frame.sample(passable, points, False), dtype=bool)

    best = solve_waypoint(_room_constraint(), ORIGIN, cfg, reachable, travel=field)[0].xy
    if along_map:
        assert best[0] > 7.5  # on the door's side of the room
    else:
        assert abs(best[0] - ORIGIN[0]) < 1.0  # straight across the wall from the start
