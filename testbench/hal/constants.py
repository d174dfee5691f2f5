"""Hexmove TRIGGER-A and HEX-STD defaults from docs/hardware.md, in one place.

These are the fallbacks used until robots/hexmove_urdf/robot.yaml provides the same facts;
every driver, the emulated chassis and the CLI take them as parameters with these defaults.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from gcvln.types import RobotSpec

# HEX-STD identifiers (ID = class << 24 | type << 16 | num << 8 | func).
CLASS_CHASSIS = 0x01
TYPE_TRIGGER_A = 0x11
TYPE_TRIGGER_X = 0x12
TYPE_TRIGGER_C1 = 0xC3
DEVICE_NUM = 0x01

CAN_BITRATE = 500_000
SERIAL_BAUD = 460_800

# Chassis modes (state frame / state set).
MODE_STANDBY = 0
MODE_REMOTE = 1
MODE_CAN = 2
MODE_FREE = 3
MODE_NAMES = {MODE_STANDBY: "standby", MODE_REMOTE: "remote", MODE_CAN: "can", MODE_FREE: "free"}


@dataclass(frozen=True)
class HexStdTiming:
    """Rates and timeouts of the host driver and the chassis (seconds, hertz)."""

    speed_rate_hz: float = 50.0  # host speed-set stream (vendor: 50-100 Hz)
    feedback_rate_hz: float = 50.0  # chassis feedback period assumed 20 ms
    heartbeat_rate_hz: float = 10.0  # chassis heartbeat (assumption; the watchdog allows 1.5 s)
    command_timeout_s: float = 0.5  # host: a command older than this becomes zero
    heartbeat_timeout_s: float = 1.5  # host: no heartbeat for this long -> offline
    discovery_timeout_s: float = 2.0  # host: no heartbeat at all within this -> offline
    chassis_command_timeout_s: float = 0.5  # chassis: no 0x12 for this long -> stop, host lost
    retry_period_s: float = 0.2  # host: resend enable / mode while bringing the base up
    bring_up_timeout_s: float = 3.0  # host: heartbeat seen but not enabled + CAN mode by then


@dataclass(frozen=True)
class DeltaOmniGeometry:
    """TRIGGER-A wheel geometry: wheels at 60, 180, -60 degrees; lengths in metres."""

    wheel_distance_m: float = 0.327  # centre to wheel contact (L)
    wheel_radius_m: float = 0.103
    odom_width_m: float = 0.5655  # the vendor driver's w (= L * sqrt(3))


DEFAULT_TIMING = HexStdTiming()
DEFAULT_GEOMETRY = DeltaOmniGeometry()

# Assumed limits (hardware.md: top speed and acceleration are unknown).
TRIGGER_A_SPEC = RobotSpec(
    name="hexmove_trigger_a",
    footprint_radius_m=0.37,
    full_height_m=1.0,
    camera_height_m=0.88,
    max_linear_speed_m_s=0.8,
    max_angular_speed_rad_s=1.5,
    max_linear_accel_m_s2=1.0,
    max_angular_accel_rad_s2=math.pi,
    holonomic=True,
)

# Battery: TRIGGER-A pack voltage is unknown; the emulated chassis reports this (assumption).
EMULATED_BATTERY_V = 25.2
