"""A ROS map_server map as a world: cells -> merged wall boxes, the YAML's keys, and the
scenario checks (FILE:LINE, exit 2) for a missing image, a bad resolution, a start in a wall."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

from testbench.scenario import load_scenario
from testbench.scenario.loader import ScenarioLoadError
from testbench.world.layout import polygon_distance
from testbench.world.ros_map import RosMapError, load_ros_map, map_walls, occupied_boxes

ROOT = Path(__file__).resolve().parents[2]
LAB = ROOT / "scenarios" / "map_lab.yaml"


def _write_map(folder: Path, pixels: np.ndarray, **keys: object) -> Path:
    cv2.imwrite(str(folder / "m.pgm"), pixels)
    meta = {
        "image": "m.pgm",
        "resolution": 0.1,
        "origin": "[0.0, 0.0, 0.0]",
        "occupied_thresh": 0.65,
        "free_thresh": 0.196,
        "negate": 0,
        **keys,
    }
    (folder / "m.yaml").write_text("".join(f"{k}: {v}\n" for k, v in meta.items()))
    return folder / "m.yaml"


def _room_image() -> np.ndarray:
    """A 4 m x 3 m room at 0.1 m: walls one cell thick, free inside."""
    image = np.full((30, 40), 254, np.uint8)
    image[0, :] = image[-1, :] = image[:, 0] = image[:, -1] = 0
    return image


SCENARIO = """\
format: testbench/v1
name: tiny_map
world:
  map: m.yaml
  objects:
    - {{class: chair, at: [3.0, 2.0]}}
robot:
  start: {{at: [{sx}, {sy}], yaw: 0}}
instruction: Stop next to the chair.
goal: {{at: [2.5, 1.5], radius: 1.0}}
"""


def _scenario(folder: Path, start: tuple[float, float] = (1.0, 1.0)) -> Path:
    path = folder / "tiny.yaml"
    path.write_text(SCENARIO.format(sx=start[0], sy=start[1]))
    return path


def test_boxes_cover_every_occupied_cell_once() -> None:
    rng = np.random.default_rng(1)
    occupied = rng.random((40, 50)) < 0.3
    occupied[5:15, 10:30] = True
    cover = np.zeros(occupied.shape, int)
    boxes = occupied_boxes(occupied)
    for r0, r1, c0, c1 in boxes:
        cover[r0 : r1 + 1, c0 : c1 + 1] += 1
    np.testing.assert_array_equal(cover, occupied.astype(int))
    assert len(boxes) < occupied.sum()


def test_the_lab_map_merges_into_few_boxes() -> None:
    lab = load_ros_map(ROOT / "scenarios" / "maps" / "lab.yaml")
    cells = int(lab.occupied.sum())
    boxes = occupied_boxes(lab.occupied)
    assert cells > 1000 and len(boxes) < cells / 10, (cells, len(boxes))


def test_walls_sit_where_the_cells_are(tmp_path: Path) -> None:
    image = np.full((20, 30), 254, np.uint8)
    image[0, 0:30] = 0  # the top row: y from 1.9 to 2.0 m above the origin
    image[5:20, 29] = 0  # the right column
    ros_map = load_ros_map(_write_map(tmp_path, image, origin="[1.0, -2.0, 0.0]"))
    walls = map_walls(ros_map, 2.5)
    assert len(walls) == 2
    top = next(w for w in walls if w.thickness_m == pytest.approx(0.1) and w.length_m > 2.9)
    assert top.start_xy == pytest.approx((1.0, -2.0 + 1.95))
    assert top.end_xy == pytest.approx((4.0, -2.0 + 1.95))
    assert (top.base_z_m, top.top_z_m) == (0.0, 2.5)
    side = next(w for w in walls if w is not top)
    assert side.length_m == pytest.approx(1.5) and side.centre_xy[0] == pytest.approx(3.95)
    assert ros_map.is_occupied((3.95, -1.0)) and not ros_map.is_occupied((3.85, -1.0))


def test_origin_yaw_turns_the_map(tmp_path: Path) -> None:
    image = np.full((10, 10), 254, np.uint8)
    image[9, 0] = 0  # the lower-left cell: (0..0.1, 0..0.1) in the map's axes
    ros_map = load_ros_map(_write_map(tmp_path, image, origin=f"[0.0, 0.0, {math.pi / 2}]"))
    (wall,) = map_walls(ros_map, 2.0)
    assert wall.centre_xy == pytest.approx((-0.05, 0.05))
    assert ros_map.is_occupied((-0.05, 0.05)) and not ros_map.is_occupied((0.05, 0.05))


def test_thresholds_negate_and_unknown(tmp_path: Path) -> None:
    image = np.array([[0, 80, 100, 205, 254]], np.uint8)  # occupancy 1, .69, .61, .2, 0
    assert load_ros_map(_write_map(tmp_path, image)).occupied.tolist() == [
        [True, True, False, False, False]  # 205 is unknown: floor, not a wall
    ]
    negated = load_ros_map(_write_map(tmp_path, image, negate=1))
    assert negated.occupied.tolist() == [[False, False, False, True, True]]


@pytest.mark.parametrize(
    ("keys", "message"),
    [
        ({"resolution": 0}, "resolution must be positive"),
        ({"resolution": -0.05}, "resolution must be positive"),
        ({"image": "nothere.pgm"}, "does not exist"),
        ({"mode": "fancy"}, "mode must be one of"),
        ({"origin": "[0, 0, x]"}, "origin must be"),
        ({"free_thresh": 0.9}, "free_thresh <= occupied_thresh"),
    ],
)
def test_bad_maps_are_refused(tmp_path: Path, keys: dict[str, object], message: str) -> None:
    with pytest.raises(RosMapError, match=message):
        load_ros_map(_write_map(tmp_path, _room_image(), **keys))


def test_a_scenario_on_a_map_loads_and_builds_walls(tmp_path: Path) -> None:
    _write_map(tmp_path, _room_image())
    scenario = load_scenario(_scenario(tmp_path))
    layout = scenario.layout()
    assert len(layout.walls) == 4  # the four one-cell walls, each one box
    assert layout.bounds_min_xy == pytest.approx((0.0, 0.0))
    assert layout.bounds_max_xy == pytest.approx((4.0, 3.0))
    assert polygon_distance((0.05, 1.5), layout.walls[0].footprint) == 0.0 or any(
        polygon_distance((0.05, 1.5), w.footprint) == 0.0 for w in layout.walls
    )
    assert scenario.ground_truth().geodesic_distance((1.0, 1.0), (2.5, 1.5)) < 2.0


def _line_of(path: Path, text: str) -> int:
    return next(i for i, line in enumerate(path.read_text().splitlines(), 1) if text in line)


@pytest.mark.parametrize(
    ("keys", "start", "where", "message"),
    [
        ({"image": "missing.pgm"}, (1.0, 1.0), "map:", "does not exist"),
        ({"resolution": 0}, (1.0, 1.0), "map:", "resolution must be positive"),
        ({}, (0.05, 1.5), "start:", "falls in an occupied cell of the map"),
    ],
)
def test_validate_reports_file_and_line(
    tmp_path: Path, keys: dict[str, object], start: tuple[float, float], where: str, message: str
) -> None:
    _write_map(tmp_path, _room_image(), **keys)
    path = _scenario(tmp_path, start)
    with pytest.raises(ScenarioLoadError) as caught:
        load_scenario(path)
    assert f"{path}:{_line_of(path, where)}:" in str(caught.value)
    assert message in str(caught.value)
    out = subprocess.run(
        [sys.executable, "-m", "testbench", "validate", str(path)],
        capture_output=True,
        text=True,
        timeout=60,
        env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"},
    )
    assert out.returncode == 2 and message in out.stderr and "Traceback" not in out.stderr


def test_the_map_is_found_beside_the_scenario_from_any_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    scenario = load_scenario(LAB)
    assert scenario.world is not None and scenario.world.map == "maps/lab.yaml"
    layout = scenario.layout()
    assert len(layout.walls) > 20
    assert {r.name for r in layout.rooms} == {"corridor", "lab", "office"}
    # rooms beside a map are regions: every wall is one of the map's boxes
    boxes = occupied_boxes(load_ros_map(ROOT / "scenarios" / "maps" / "lab.yaml").occupied)
    assert len(layout.walls) == len(boxes)
