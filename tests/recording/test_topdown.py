"""The top-down picture: written, sized, and showing what it claims (pixel checks)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import numpy.typing as npt
from matplotlib.image import imread

from gcvln.types import Pose2D
from testbench.report.style import COLORS, hex_rgb
from testbench.report.topdown import Outcome, TopdownData, draw_topdown
from testbench.runner.recording.recorder import Backtrack, PlanSnapshot, PlanWaypoint
from testbench.scenario import parse_scenario
from testbench.world.layout import build_layout
from tests.recording.synthetic import SCENARIO_YAML


def _pixels_near(image: npt.NDArray[np.floating], hex_color: str, tol: int = 12) -> int:
    rgb = (image[..., :3] * 255).round().astype(int)
    target = np.array(hex_rgb(hex_color))
    return int((np.abs(rgb - target).max(axis=-1) <= tol).sum())


def _data(**changes: object) -> TopdownData:
    scenario = parse_scenario(SCENARIO_YAML, "synthetic.yaml")
    assert scenario.world is not None
    base = TopdownData(
        scenario="synthetic_hall",
        agent="gcvln",
        layout=build_layout(scenario.world),
        start=Pose2D(1.0, 2.0, 0.0),
        goal_xy=(16.0, 5.5),
        goal_radius_m=1.0,
        reference_xy=np.array([[1.0, 2.0], [12.0, 2.0], [16.0, 5.5]]),
        path_xy=np.array([[1.0, 2.0], [6.0, 2.5], [12.0, 2.0], [15.6, 5.1]]),
        plan=PlanSnapshot(
            waypoints=(
                PlanWaypoint(1, (12.0, 2.0), "w1", 1, "reached"),
                PlanWaypoint(2, (14.0, 1.0), "o1", 2, "abandoned"),
                PlanWaypoint(3, (15.6, 5.1), "w2", 2, "reached"),
            ),
            backtracks=(Backtrack((14.0, 1.0), (12.0, 2.0), 1),),
            frame_id="map",
        ),
        outcome=Outcome(True, 0.5, 0.9, "stopped"),
        instruction=scenario.instruction,
    )
    return TopdownData(**{**base.__dict__, **changes})


def test_picture_shows_the_driven_path_and_the_outcome(tmp_path: Path) -> None:
    out = draw_topdown(_data(), tmp_path / "topdown.png")
    image = imread(out)
    height, width = image.shape[:2]
    assert width >= 800 and height >= 400
    assert _pixels_near(image, COLORS["driven"]) > 2000
    assert _pixels_near(image, COLORS["waypoint"]) > 100
    assert _pixels_near(image, COLORS["backtrack"]) > 50
    assert _pixels_near(image, COLORS["success"]) > 200  # SUCCESS and the final marker
    assert _pixels_near(image, COLORS["failure"]) < 20


def test_without_a_path_there_is_no_path_colour(tmp_path: Path) -> None:
    out = draw_topdown(_data(path_xy=None, plan=None), tmp_path / "plan.png")
    image = imread(out)
    assert _pixels_near(image, COLORS["driven"]) < 20
    assert _pixels_near(image, COLORS["waypoint"]) < 20


def test_a_failure_is_drawn_as_one(tmp_path: Path) -> None:
    out = draw_topdown(
        _data(outcome=Outcome(False, 6.2, 0.0, "time_limit")), tmp_path / "topdown.png"
    )
    image = imread(out)
    assert _pixels_near(image, COLORS["failure"]) > 200
    assert _pixels_near(image, COLORS["success"]) < 20


def test_no_world_still_draws(tmp_path: Path) -> None:
    out = draw_topdown(
        TopdownData(scenario="bare", path_xy=np.array([[0.0, 0.0], [3.0, 1.0]])),
        tmp_path / "bare.png",
    )
    assert _pixels_near(imread(out), COLORS["driven"]) > 200
