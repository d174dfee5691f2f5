"""The top-down picture: the building sets its extent, collisions and object fronts are drawn."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib.patches import FancyArrowPatch

from gcvln.types import Pose2D
from testbench.report import topdown
from testbench.report.topdown import TopdownData, draw_topdown
from testbench.runner.recording.messages import ConstraintRegion, PlanSnapshot, PlanWaypoint
from tests.sim.helpers import room_layout

FAR_REGION = ConstraintRegion("w1", ((-20.0, -20.0), (30.0, -20.0), (30.0, 25.0)))


def _data(**extra: object) -> TopdownData:
    fields: dict[str, object] = {
        "scenario": "room",
        "layout": room_layout(10.0, 4.0, [{"class": "sofa", "at": [5, 3], "yaw": 180}]),
        "start": Pose2D(1.0, 2.0, 0.0),
        "goal_xy": (8.0, 2.0),
        "goal_radius_m": 1.0,
        "path_xy": np.array([[1.0, 2.0], [8.0, 2.0]]),
        "plan": PlanSnapshot(waypoints=(PlanWaypoint(1, (8.0, 2.0), "w1"),), regions=(FAR_REGION,)),
    }
    fields.update(extra)
    return TopdownData(**fields)  # type: ignore[arg-type]


def test_a_constraint_region_past_the_walls_does_not_stretch_the_picture() -> None:
    x0, x1, y0, y1 = topdown._extent(_data())
    # a 10 x 4 m room (walls outside it) with a small margin, not the region's 50 x 45 m
    assert -1.0 < x0 < 0.0 and 10.0 < x1 < 11.0
    assert -1.0 < y0 < 0.0 and 4.0 < y1 < 5.0


def test_collisions_are_marked_with_what_was_hit(tmp_path: Path) -> None:
    out = draw_topdown(
        _data(collisions_xy=[(4.2, 2.6)], collision_names=["sofa_1"]), tmp_path / "t.png"
    )
    assert out.stat().st_size > 10_000
    fig_texts = _texts_of_a_drawing(_data(collisions_xy=[(4.2, 2.6)], collision_names=["sofa_1"]))
    assert "hit sofa_1" in fig_texts


def test_an_object_front_is_drawn_toward_yaw_plus_90(monkeypatch: pytest.MonkeyPatch) -> None:
    arrows: list[FancyArrowPatch] = []
    original = topdown.FancyArrowPatch

    def recording(*args: object, **kwargs: object) -> FancyArrowPatch:
        arrow = original(*args, **kwargs)  # type: ignore[arg-type]
        arrows.append(arrow)
        return arrow

    monkeypatch.setattr(topdown, "FancyArrowPatch", recording)
    data = _data(path_xy=None, plan=None, start=None)
    sofa = data.layout.objects[0]  # type: ignore[union-attr]
    topdown._draw_front(_axes(), sofa)
    assert len(arrows) == 1
    (x0, y0), (x1, y1) = arrows[0]._posA_posB  # type: ignore[attr-defined]
    # yaw 180: the seat side faces -y (south), from the middle of the sofa's south edge
    assert x1 == pytest.approx(x0) and y1 < y0
    assert y0 == pytest.approx(3.0 - sofa.size_m[1] / 2, abs=1e-6)


def _axes():  # type: ignore[no-untyped-def]
    from matplotlib.figure import Figure

    return Figure().add_subplot()


def _texts_of_a_drawing(data: TopdownData) -> list[str]:
    ax = _axes()
    topdown._draw_collisions(ax, data)
    return [t.get_text() for t in ax.texts]
