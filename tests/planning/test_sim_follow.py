"""The navigator drives the simulated TRIGGER-A round a wall to a goal ~8 m away, mapping as it
goes from the virtual camera (no prior map), with no collision."""

from __future__ import annotations

import math

import pytest

from gcvln.config import AgentConfig
from gcvln.mapping import BevMap, MapConfig
from gcvln.planning.navigator import LocalNavigator, NavStatus
from gcvln.types import Pose2D
from testbench.robot_model import find_robot
from testbench.scenario.models import CameraConfig, PoseConfig, World
from testbench.sim.simulation import SensorConfig, Simulation
from testbench.world.ground_truth import ground_truth
from testbench.world.layout import build_layout

START = Pose2D(1.5, 1.0, 0.0)
GOAL_XY = (6.5, 1.0)
CONTROL_HZ = 20


@pytest.mark.slow
def test_drives_round_a_corner_without_collision() -> None:
    layout = build_layout(
        World.model_validate(
            {
                "rooms": [{"name": "room", "min": [0, 0], "max": [8, 6]}],
                "walls": [{"from": [4, 0], "to": [4, 4.2]}],
                "objects": [{"class": "cabinet", "at": [2.5, 5.5]}],
            }
        )
    )
    geodesic = ground_truth(layout, 0.37).geodesic_distance(START.xy.tolist(), GOAL_XY)
    assert 8.0 <= geodesic <= 10.0  # the straight line (5 m) is walled off

    robot = find_robot("hexmove_trigger_a")
    spec = robot.spec()
    config = AgentConfig()
    sensors = SensorConfig(
        CameraConfig(width=320, height=200, rate_hz=5.0, depth_noise=True),
        PoseConfig(drift_per_m=0.0),
    )
    sim = Simulation(layout, robot, START, sensors, [], seed=1, control_rate_hz=CONTROL_HZ)
    try:
        bev = BevMap(MapConfig.from_config(config, spec))
        nav = LocalNavigator(spec, config.navigator)
        goal_odom = START.inverse().compose(Pose2D(*GOAL_XY))
        nav.set_goal((goal_odom.x, goal_odom.y))
        status = NavStatus.DRIVING
        max_speed = 0.0
        steps_per_control = sim.physics_rate_hz // CONTROL_HZ
        for _ in range(60 * CONTROL_HZ):  # 60 simulated seconds at most
            frame = sim.read_camera()
            if frame is not None:
                bev.update(frame)
            reading = sim.read_pose()
            assert reading is not None
            out = nav.step(reading.pose, sim.now_s(), bev.grid)
            status = out.status
            max_speed = max(max_speed, math.hypot(out.twist.vx, out.twist.vy))
            sim.send(out.twist)
            if status in (NavStatus.REACHED, NavStatus.FAILED, NavStatus.UNREACHABLE):
                break
            for _ in range(steps_per_control):
                sim.step()
        final = sim.true_pose()
        assert status == NavStatus.REACHED, (status, final)
        assert math.dist((final.x, final.y), GOAL_XY) <= config.navigator.waypoint_tolerance_m + 0.1
        assert sim.collisions == 0
        assert max_speed <= spec.max_linear_speed_m_s + 1e-9
        assert sim.now_s() < 45.0
    finally:
        sim.close()
