"""Hexmove TRIGGER-A and HEX-STD defaults, in one place: every driver, the emulated chassis and
the CLI take them as parameters with these defaults.

The robot's facts (CAN ids, bit rate, baud, stream rates and timeouts, wheel geometry, limits)
are read from robots/hexmove_urdf/robot.yaml, the one place for them; what that file does not
hold (the protocol's modes, the other models' codes, host-side timeouts) is given here, from
docs/hardware.md.
"""

from __future__ import annotations

from dataclasses import dataclass

from gcvln.types import RobotSpec
from testbench.robot_model import REPO_ROBOTS_DIR, load_robot_file

_TRIGGER_A = load_robot_file(REPO_ROBOTS_DIR / "hexmove_urdf" / "robot.yaml")
_CAN, _KINEMATICS = _TRIGGER_A.can, _TRIGGER_A.kinematics

# HEX-STD identifiers (ID = class << 24 | type << 16 | num << 8 | func).
CLASS_CHASSIS = _CAN.device_class
TYPE_TRIGGER_A = _CAN.device_type
TYPE_TRIGGER_X = 0x12
TYPE_TRIGGER_C1 = 0xC3
DEVICE_NUM = _CAN.device_num

CAN_BITRATE = _CAN.bitrate
SERIAL_BAUD = _TRIGGER_A.serial.baud

# Chassis modes (state frame / state set).
MODE_STANDBY = 0
MODE_REMOTE = 1
MODE_CAN = 2
MODE_FREE = 3
MODE_NAMES = {MODE_STANDBY: "standby", MODE_REMOTE: "remote", MODE_CAN: "can", MODE_FREE: "free"}


@dataclass(frozen=True)
class HexStdTiming:
    """Rates and timeouts of the host driver and the chassis (seconds, hertz)."""

    speed_rate_hz: float = _CAN.speed_rate_hz  # host speed-set stream (vendor: 50-100 Hz)
    feedback_rate_hz: float = 1.0 / _CAN.feedback_period_s  # chassis feedback (assumed 20 ms)
    heartbeat_rate_hz: float = 10.0  # chassis heartbeat (assumption; the watchdog allows 1.5 s)
    command_timeout_s: float = _CAN.command_timeout_s  # host: an older command becomes zero
    heartbeat_timeout_s: float = _CAN.heartbeat_timeout_s  # host: no heartbeat -> offline
    discovery_timeout_s: float = 2.0  # host: no heartbeat at all within this -> offline
    chassis_command_timeout_s: float = 0.5  # chassis: no 0x12 for this long -> stop, host lost
    retry_period_s: float = 0.2  # host: resend enable / mode while bringing the base up
    bring_up_timeout_s: float = 3.0  # host: heartbeat seen but not enabled + CAN mode by then


@dataclass(frozen=True)
class DeltaOmniGeometry:
    """TRIGGER-A wheel geometry: wheels at 60, 180, -60 degrees; lengths in metres."""

    wheel_distance_m: float = _KINEMATICS.wheel_distance_m  # centre to wheel contact (L)
    wheel_radius_m: float = _KINEMATICS.wheel_radius_m
    odom_width_m: float = _KINEMATICS.odometry_width_m  # the vendor driver's w (= L * sqrt(3))


DEFAULT_TIMING = HexStdTiming()
DEFAULT_GEOMETRY = DeltaOmniGeometry()

# Limits and size as robot.yaml gives them (its assumptions: hardware.md does not publish the
# top speed and acceleration).
TRIGGER_A_SPEC: RobotSpec = _TRIGGER_A.spec()

# Battery: TRIGGER-A pack voltage is unknown; the emulated chassis reports this (assumption).
EMULATED_BATTERY_V = 25.2
