"""The robot facts the base drivers need, from robots/*/robot.yaml (testbench.robot_model)."""

from __future__ import annotations

from dataclasses import dataclass, replace

from gcvln.types import RobotSpec
from testbench.hal.constants import (
    DEFAULT_GEOMETRY,
    DEFAULT_TIMING,
    TRIGGER_A_SPEC,
    TYPE_TRIGGER_A,
    DeltaOmniGeometry,
    HexStdTiming,
)

DEFAULT_ROBOT = "hexmove_trigger_a"


@dataclass(frozen=True)
class BaseFacts:
    """Limits, HEX-STD timing, wheel geometry and the model code (CAN `type` byte)."""

    spec: RobotSpec = TRIGGER_A_SPEC
    timing: HexStdTiming = DEFAULT_TIMING
    geometry: DeltaOmniGeometry = DEFAULT_GEOMETRY
    type_code: int = TYPE_TRIGGER_A
    bitrate: int = 500_000
    baud: int = 460_800


def load_base_facts(robot: str = DEFAULT_ROBOT) -> BaseFacts:
    """Facts of `robot` from its robot.yaml (BadInputError if unknown or invalid)."""
    from testbench.robot_model import find_robot

    model = find_robot(robot)
    timing = replace(
        DEFAULT_TIMING,
        speed_rate_hz=model.can.speed_rate_hz,
        feedback_rate_hz=1.0 / model.can.feedback_period_s,
        command_timeout_s=model.can.command_timeout_s,
        heartbeat_timeout_s=model.can.heartbeat_timeout_s,
    )
    geometry = DeltaOmniGeometry(
        wheel_distance_m=model.kinematics.wheel_distance_m,
        wheel_radius_m=model.kinematics.wheel_radius_m,
        odom_width_m=model.kinematics.odometry_width_m,
    )
    return BaseFacts(
        model.spec(), timing, geometry, model.can.device_type, model.can.bitrate, model.serial.baud
    )
