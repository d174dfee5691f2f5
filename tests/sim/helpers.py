"""Shared builders for the simulator tests: small layouts from scenario-format world blocks."""

from __future__ import annotations

from functools import cache
from typing import Any

from gcvln.types import Pose2D
from testbench.robot_model import RobotModel, find_robot
from testbench.scenario.models import CameraConfig, PoseConfig, World
from testbench.sim.simulation import SensorConfig, Simulation
from testbench.world.layout import Layout, build_layout


@cache
def robot() -> RobotModel:
    return find_robot("hexmove_trigger_a")


def layout(**world: Any) -> Layout:
    return build_layout(World(**world))


def room_layout(
    x_max: float = 10.0, y_max: float = 4.0, objects: list[dict[str, Any]] | None = None
) -> Layout:
    return layout(
        rooms=[{"name": "room", "min": [0, 0], "max": [x_max, y_max]}], objects=objects or []
    )


def hall_layout() -> Layout:
    return layout(
        rooms=[
            {"name": "hall", "min": [0, 0], "max": [12, 4]},
            {"name": "lounge", "min": [12, 0], "max": [18, 8]},
        ],
        doors=[{"at": [12, 2], "width": 1.0, "leaf": True}],
        walls=[{"from": [4, 4], "to": [4, 2.5]}],
        objects=[
            {"class": "sofa", "at": [16, 6.5], "yaw": 180},
            {"class": "chair", "at": [6, 1], "yaw": 90, "id": "chair_left"},
            {"class": "table", "at": [15, 2], "size": [1.2, 0.8, 0.75], "color": [0.6, 0.4, 0.2]},
        ],
    )


def sim(
    lay: Layout,
    start: Pose2D,
    *,
    noise: bool = False,
    drift_per_m: float = 0.0,
    width: int = 320,
    height: int = 200,
    rate_hz: float = 5.0,
    faults: list[dict[str, Any]] | None = None,
    seed: int = 0,
) -> Simulation:
    sensors = SensorConfig(
        CameraConfig(width=width, height=height, rate_hz=rate_hz, depth_noise=noise),
        PoseConfig(drift_per_m=drift_per_m),
    )
    return Simulation(lay, robot(), start, sensors, faults or [], seed=seed)
