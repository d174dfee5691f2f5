"""The navigator's fallback map: a door mapped a cell too narrow, and the way the robot came,
stay open when the footprint's inflation would close them."""

from __future__ import annotations

import numpy as np
import pytest

from gcvln.config import NavigatorConfig
from gcvln.geometry.grid import GridFrame
from gcvln.mapping.occupancy import OccupancyGrid
from gcvln.planning.fmm import reachable_component
from gcvln.planning.navigator import LocalNavigator, NavStatus
from gcvln.planning.trail import DrivenTrail
from gcvln.types import Pose2D
from tests.planning.test_navigator import DT, ROBOT, _drive


def _corridor(door: bool, gap_m: float = 0.4) -> tuple[GridFrame, np.ndarray]:
    """A corridor east along y in [0, 1.5] for x in [0, 5]; with `door`, a wall across it at
    x = 2.5 with a `gap_m` gap round y = 0.75."""
    frame = GridFrame((-1.0, -1.0), 0.05, (70, 140))
    xs, ys = frame.cell_centres()
    occ = ~((xs > 0) & (xs < 5) & (ys > 0) & (ys < 1.5))
    if door:
        occ |= (np.abs(xs - 2.5) < 0.05) & (np.abs(ys - 0.75) > gap_m / 2)
    return frame, occ


@pytest.mark.parametrize(("squeeze_m", "through"), [(0.1, True), (0.0, False)])
def test_a_door_as_wide_as_the_footprint_is_planned_through_on_the_squeeze(
    squeeze_m: float, through: bool
) -> None:
    # Free cells 0.525..0.975 m across: sealed by the footprint's 0.3 m, open at 0.2 m.
    frame, occ = _corridor(door=True, gap_m=0.52)
    nav = LocalNavigator(ROBOT, NavigatorConfig(squeeze_m=squeeze_m, trail_passable=False))
    nav.set_goal((4.0, 0.75))
    out = nav.step(Pose2D(0.7, 0.75, 0.0), 0.0, OccupancyGrid.from_masks(frame, occ))
    assert out.plan is not None
    assert out.plan.snapped is (not through)


def test_a_diagonal_trail_is_one_four_connected_strip_over_cells_now_held_occupied() -> None:
    frame = GridFrame((0.0, 0.0), 0.05, (40, 40))
    trail = DrivenTrail()
    trail.add((0.3, 0.3))
    trail.add((1.5, 1.5))  # one long step: filled at the spacing
    assert len(trail) > 40
    blocked = np.ones(frame.shape, dtype=bool)  # inflated or occupied, the trail opens it
    opened = trail.open_cells(blocked, frame)
    assert not opened[20, 20]  # on the diagonal
    assert opened[5, 30]  # off the trail
    passable = ~opened
    start, end = tuple(frame.to_cell((0.3, 0.3))), tuple(frame.to_cell((0.7, 0.7)))
    assert reachable_component(passable, start, eight=False)[end]


@pytest.mark.parametrize("trail_passable", [True, False])
def test_the_way_back_through_a_squeeze_stays_open_only_with_the_trail(
    trail_passable: bool,
) -> None:
    frame, open_occ = _corridor(door=False)
    nav = LocalNavigator(ROBOT, NavigatorConfig(trail_passable=trail_passable))
    nav.set_goal((4.0, 0.75))
    poses, _, statuses = _drive(
        nav, OccupancyGrid.from_masks(frame, open_occ), Pose2D(0.7, 0.75, 0.0), 600, ROBOT
    )
    assert statuses[-1] == NavStatus.REACHED
    # A 0.4 m squeeze is mapped behind the robot (a door leaf seen once past it): too narrow
    # for the fallback's inflation too, so only the trail opens it.
    _, door_occ = _corridor(door=True)
    grid = OccupancyGrid.from_masks(frame, door_occ)
    nav.set_goal((0.7, 0.75))
    out = nav.step(poses[-1], len(poses) * DT, grid)
    assert out.plan is not None
    assert out.plan.snapped is (not trail_passable)

