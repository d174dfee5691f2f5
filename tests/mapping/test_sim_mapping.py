"""Mapping in a simulated room (world builder, TRIGGER-A, virtual camera) against ground truth.

A 360-degree scan in place from one spot. Occupancy: on the cells the camera saw within 4 m,
tolerant IoU (one cell) >= 0.85. Objects: for each object seen, the estimated footprint's centre
lies inside the true footprint grown by 0.2 m, and the true footprint lies within 0.15 m of 95 %
of the estimated footprint's points; with the nominal depth noise on, 0.3 m for both.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np
import pytest

from gcvln.config import AgentConfig
from gcvln.mapping import BevMap, MapConfig
from gcvln.mapping.metrics import dilate, tolerant_iou
from gcvln.mapping.objects import ObjectInstance
from gcvln.types import Pose2D, Twist
from testbench.robot_model import find_robot
from testbench.scenario.models import CameraConfig, PoseConfig, World
from testbench.sim.detector import SegmentationDetector
from testbench.sim.simulation import SensorConfig, Simulation
from testbench.world.ground_truth import ground_truth
from testbench.world.layout import Layout, build_layout, polygon_distance

START = Pose2D(4.0, 3.0, 0.3)
RANGE_M = 4.0


def room() -> Layout:
    return build_layout(
        World.model_validate(
            dict(
                rooms=[{"name": "room", "min": [0, 0], "max": [8, 6]}],
                objects=[
                    {"class": "sofa", "at": [6.3, 4.9], "yaw": 180},
                    {"class": "table", "at": [1.8, 4.4]},
                    {"class": "cabinet", "at": [7.5, 1.2], "yaw": 90},
                    {"class": "chair", "at": [2.6, 1.3], "yaw": 45},
                    {"class": "plant", "at": [0.6, 0.6]},
                    {"class": "bed", "at": [4.2, 0.95]},
                ],
            )
        )
    )


@dataclass
class Scan:
    layout: Layout
    bev: BevMap
    seen_pixels: dict[int, int]
    labels: dict[int, str]
    names: dict[int, str]


@cache
def scan(noise: bool) -> Scan:
    lay = room()
    robot = find_robot("hexmove_trigger_a")
    spec = robot.spec()
    sensors = SensorConfig(
        CameraConfig(width=320, height=200, rate_hz=5.0, depth_noise=noise),
        PoseConfig(drift_per_m=0.0),
    )
    sim = Simulation(lay, robot, START, sensors, [], seed=3)
    try:
        labels = {i: info.label for i, info in sim.instances.items()}
        names = {i: info.name for i, info in sim.instances.items()}
        detector = SegmentationDetector(labels, np.random.default_rng(0))
        bev = BevMap(MapConfig.from_config(AgentConfig(), spec))
        seen: dict[int, int] = {}
        wz = 0.6
        sim.send(Twist(0.0, 0.0, wz))
        # One full turn plus a little, so the last view overlaps the first.
        for _ in range(round((2 * math.pi + 0.4) / wz * sim.physics_rate_hz)):
            sim.step()
            frame = sim.read_camera()
            if frame is None:
                continue
            assert frame.segmentation is not None
            ids, counts = np.unique(frame.segmentation[frame.segmentation >= 0], return_counts=True)
            for i, c in zip(ids.tolist(), counts.tolist(), strict=True):
                seen[i] = seen.get(i, 0) + c
            bev.update(frame, detector.detect(frame, []))
        sim.send(Twist())
        assert sim.true_pose().distance_to(START) < 0.05  # it turned on the spot
        return Scan(lay, bev, seen, labels, names)
    finally:
        sim.close()


def _odom_to_world(xy: np.ndarray) -> np.ndarray:
    c, s = math.cos(START.yaw), math.sin(START.yaw)
    return np.stack(
        [START.x + c * xy[..., 0] - s * xy[..., 1], START.y + s * xy[..., 0] + c * xy[..., 1]],
        axis=-1,
    )


def occupancy_iou(result: Scan) -> float:
    grid = result.bev.grid
    truth_gt = ground_truth(result.layout, 0.37)
    xs, ys = grid.frame.cell_centres()
    world = _odom_to_world(np.stack([xs, ys], axis=-1))
    cells = truth_gt.frame.to_cell(world)
    inside = truth_gt.frame.inside(cells)
    truth = np.zeros(grid.frame.shape, dtype=bool)
    truth[inside] = truth_gt.occupied[cells[inside][:, 0], cells[inside][:, 1]]
    region = dilate(grid.explored, 1) & (np.hypot(xs, ys) <= RANGE_M)
    return tolerant_iou(grid.occupied, truth, 1, region)


def object_errors(result: Scan) -> list[tuple[str, float, float]]:
    """(name, centre distance outside the true footprint, 95th-percentile distance of the
    estimated footprint from the true one) for each object seen within range."""
    out = []
    objects = {o.name: o for o in result.layout.objects}
    for iid, pixels in result.seen_pixels.items():
        name = result.names.get(iid)
        if name not in objects or pixels < 300:
            continue
        obj = objects[name]
        if polygon_distance(START.xy.tolist(), obj.footprint) > RANGE_M:
            continue
        candidates = result.bev.objects.query(result.labels[iid])
        assert candidates, f"{name} was seen ({pixels} px) but is not on the map"
        true_centre = np.asarray(obj.centre_xy)

        def centre_world(inst: ObjectInstance) -> np.ndarray:
            return _odom_to_world(np.asarray(inst.footprint_centre_xy))

        best = min(candidates, key=lambda i: float(np.hypot(*(centre_world(i) - true_centre))))
        c = centre_world(best)
        centre_err = polygon_distance((float(c[0]), float(c[1])), obj.footprint)
        pts = _odom_to_world(best.footprint_xy)
        d = [polygon_distance((float(p[0]), float(p[1])), obj.footprint) for p in pts]
        out.append((name, centre_err, float(np.percentile(d, 95))))
    return out


@pytest.mark.slow
def test_scan_occupancy_matches_ground_truth_noise_off() -> None:
    iou = occupancy_iou(scan(False))
    assert iou >= 0.85, iou


@pytest.mark.slow
def test_scan_objects_match_ground_truth_noise_off() -> None:
    errors = object_errors(scan(False))
    assert len(errors) >= 4, errors  # most of the furniture is within 4 m and seen
    for name, centre_err, spread in errors:
        assert centre_err <= 0.2, (name, centre_err)
        assert spread <= 0.15, (name, spread)


@pytest.mark.slow
def test_scan_with_nominal_depth_noise() -> None:
    result = scan(True)
    assert occupancy_iou(result) >= 0.85
    errors = object_errors(result)
    assert len(errors) >= 4, errors
    for name, centre_err, spread in errors:
        assert centre_err <= 0.3, (name, centre_err)
        assert spread <= 0.3, (name, spread)
