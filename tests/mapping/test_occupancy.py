"""Occupancy from analytic depth frames with known ground truth."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gcvln.mapping import BevMap, MapConfig
from gcvln.mapping.metrics import dilate, tolerant_iou
from gcvln.mapping.occupancy import OccupancyGrid
from gcvln.mapping.synthetic import Box, camera_pose, occupancy_truth, render
from gcvln.types import CameraIntrinsics

INTR = CameraIntrinsics.from_hfov(320, 200, 90.0)
CAM_H = 0.88
WALL = Box((3.0, -4.0, 0.0), (3.2, 4.0, 2.5), 1)


def _cell_state(m: BevMap, xy: tuple[float, float]) -> str:
    r, c = m.grid.frame.to_cell(np.asarray(xy))
    if not m.grid.frame.inside(np.array([r, c])):
        return "outside"
    if m.grid.occupied[r, c]:
        return "occupied"
    return "free" if m.grid.free[r, c] else "unknown"


def test_wall_at_known_distance() -> None:
    m = BevMap()
    m.update(render([WALL], camera_pose(0.0, 0.0, CAM_H, 0.0), INTR))
    occ = m.grid.occupied
    xs, ys = m.grid.frame.cell_centres()
    # Every occupied cell is on the wall's face, and the face is seen over the whole 90 deg FOV.
    assert occ.sum() > 0
    assert np.all((xs[occ] > 3.0) & (xs[occ] < 3.05))
    assert ys[occ].min() < -2.9 and ys[occ].max() > 2.9
    assert _cell_state(m, (2.5, 0.0)) == "free"
    assert _cell_state(m, (1.6, 1.0)) == "free"
    assert _cell_state(m, (3.6, 0.0)) == "unknown"  # behind the wall
    # The floor is first seen at camera height / tan(VFOV / 2); nearer than that stays unknown.
    first_floor_m = CAM_H / math.tan(math.radians(INTR.vfov_deg / 2))
    assert _cell_state(m, (first_floor_m - 0.15, 0.0)) == "unknown"
    assert _cell_state(m, (first_floor_m + 0.1, 0.0)) == "free"
    assert _cell_state(m, (2.0, -2.5)) == "unknown"  # outside the field of view


def test_box_heights_and_iou() -> None:
    box = Box((1.8, 0.5, 0.0), (2.3, 1.0, 0.6), 2)
    rug = Box((1.6, -1.5, 0.0), (2.6, -0.5, 0.02), 3)  # below obstacle height
    shelf = Box((2.0, -0.3, 1.2), (2.4, 0.2, 1.5), 4)  # above the robot
    boxes = [WALL, box, rug, shelf]
    m = BevMap(MapConfig())
    for yaw in np.radians([-20.0, 0.0, 20.0]):
        m.update(render(boxes, camera_pose(0.0, 0.0, CAM_H, float(yaw)), INTR))
    xs, ys = m.grid.frame.cell_centres()
    truth = occupancy_truth(boxes, xs, ys, 0.1, 1.0)
    region = dilate(m.grid.explored, 1) & (np.hypot(xs, ys) < 4.0)
    iou = tolerant_iou(m.grid.occupied, truth, 1, region)
    assert iou >= 0.9, iou
    # The box top (0.6 m, below the 0.88 m camera) is seen, so its whole footprint is occupied.
    inside = (xs > 1.85) & (xs < 2.25) & (ys > 0.55) & (ys < 0.95)
    assert m.grid.occupied[inside].mean() > 0.9
    assert _cell_state(m, (2.1, -1.0)) == "free"  # the rug is floor
    assert _cell_state(m, (2.2, -0.05)) == "free"  # under the overhead shelf


def test_inflation_grows_by_robot_radius() -> None:
    m = BevMap(MapConfig(robot_radius_m=0.3))
    m.update(render([WALL], camera_pose(0.0, 0.0, CAM_H, 0.0), INTR))
    inflated = m.grid.inflated(0.3)
    assert _cell_state(m, (2.6, 0.0)) == "free"
    r, c = m.grid.frame.to_cell(np.array([2.75, 0.0]))
    assert inflated[r, c]  # 0.25 m from the wall face
    r, c = m.grid.frame.to_cell(np.array([2.6, 0.0]))
    assert not inflated[r, c]  # 0.4 m from it


def test_grid_grows_keeping_cells_in_place() -> None:
    m = BevMap()
    m.update(render([WALL], camera_pose(0.0, 0.0, CAM_H, 0.0), INTR))
    before_frame = m.grid.frame
    before_occ = m.grid.occupied.copy()
    # Look the other way from far away: the grid must grow to cover it.
    far_wall = Box((-14.0, -2.0, 0.0), (-13.8, 2.0, 2.5), 5)
    m.update(render([far_wall], camera_pose(-11.0, 0.0, CAM_H, math.pi), INTR))
    after = m.grid.frame
    assert after.extent_xy[0] < -13.8 < before_frame.extent_xy[0]
    dr = round((before_frame.origin_xy[1] - after.origin_xy[1]) / after.cell_m)
    dc = round((before_frame.origin_xy[0] - after.origin_xy[0]) / after.cell_m)
    rows, cols = before_occ.shape
    assert np.array_equal(m.grid.occupied[dr : dr + rows, dc : dc + cols], before_occ)
    xs, _ = after.cell_centres()
    assert np.any(m.grid.occupied & (xs < -13.75) & (xs > -13.85))


def test_occupied_cell_is_cleared_by_later_free_observations() -> None:
    g = OccupancyGrid()
    pts = np.array([[2.0, 0.0, 0.5]], dtype=np.float32)
    g.integrate(pts, (0.0, 0.0, 0.88))
    r, c = g.frame.to_cell(np.array([2.0, 0.0]))
    assert g.occupied[r, c]
    az = np.linspace(-0.1, 0.1, 200)
    floor_far = np.concatenate(
        [np.stack([rng * np.cos(az), rng * np.sin(az), 0 * az], axis=-1) for rng in (1.0, 3.0)]
    ).astype(np.float32)
    for _ in range(5):
        g.integrate(floor_far, (0.0, 0.0, 0.88))
    assert g.free[r, c]


def test_bad_shapes_are_rejected() -> None:
    frame = render([WALL], camera_pose(0.0, 0.0, CAM_H, 0.0), INTR)
    wrong = CameraIntrinsics.from_hfov(640, 400, 90.0)
    from dataclasses import replace

    with pytest.raises(ValueError, match="intrinsics"):
        BevMap().update(replace(frame, intrinsics=wrong))


def test_nan_and_zero_depth_give_no_points() -> None:
    frame = render([WALL], camera_pose(0.0, 0.0, CAM_H, 0.0), INTR)
    depth = frame.depth_m.copy()
    depth[:, :160] = np.nan
    depth[:, 160:] = 0.0
    from dataclasses import replace

    m = BevMap()
    m.update(replace(frame, depth_m=depth))
    assert m.grid.occupied.sum() == 0 and m.grid.explored.sum() == 0


def test_absurd_pose_is_dropped_not_allocated() -> None:
    g = OccupancyGrid()
    pts = np.array([[2.0, 0.0, 0.5]], dtype=np.float32)
    g.integrate(pts, (0.0, 0.0, 0.88))
    shape = g.frame.shape
    far = np.array([[1e7, 0.0, 0.5]], dtype=np.float32)
    g.integrate(far, (1e7 - 2.0, 0.0, 0.88))  # a pose jump of 10 000 km
    g.integrate(np.array([[np.nan, 0.0, 0.5]], dtype=np.float32), (np.nan, 0.0, 0.88))
    assert g.frame.shape == shape
    with pytest.raises(ValueError, match="max_extent_m"):
        g.ensure_covers((0.0, 0.0), (1e6, 1.0))
