"""The HAL's TRIGGER-A defaults are robots/hexmove_urdf/robot.yaml's facts, read straight from
the file here (not through testbench.robot_model)."""

from __future__ import annotations

import yaml

from testbench.hal import constants as c
from tests.conftest import REPO_ROOT


def test_the_defaults_are_robot_yaml_facts() -> None:
    facts = yaml.safe_load((REPO_ROOT / "robots" / "hexmove_urdf" / "robot.yaml").read_text())
    can, kinematics, limits = facts["can"], facts["kinematics"], facts["limits"]
    assert (
        can["device_class"], can["device_type"], can["device_num"],
    ) == (c.CLASS_CHASSIS, c.TYPE_TRIGGER_A, c.DEVICE_NUM)  # fmt: skip
    assert facts["model_code"] == c.TYPE_TRIGGER_A
    assert (can["bitrate"], facts["serial"]["baud"]) == (c.CAN_BITRATE, c.SERIAL_BAUD)
    timing = c.DEFAULT_TIMING
    assert timing.speed_rate_hz == can["speed_rate_hz"]
    assert timing.feedback_rate_hz == 1.0 / can["feedback_period_s"]
    assert timing.command_timeout_s == can["command_timeout_s"]
    assert timing.heartbeat_timeout_s == can["heartbeat_timeout_s"]
    geometry = c.DEFAULT_GEOMETRY
    assert geometry.wheel_distance_m == kinematics["wheel_distance_m"]
    assert geometry.wheel_radius_m == kinematics["wheel_radius_m"]
    assert geometry.odom_width_m == kinematics["odometry_width_m"]
    spec = c.TRIGGER_A_SPEC
    assert spec.name == facts["name"]
    assert spec.footprint_radius_m == facts["geometry"]["footprint_radius_m"]
    assert spec.full_height_m == facts["geometry"]["full_height_m"]
    assert spec.camera_height_m == facts["sensors"]["camera"]["mount_xyz_m"][2]
    for name in (
        "max_linear_speed_m_s",
        "max_angular_speed_rad_s",
        "max_linear_accel_m_s2",
        "max_angular_accel_rad_s2",
    ):
        assert getattr(spec, name) == limits[name], name
