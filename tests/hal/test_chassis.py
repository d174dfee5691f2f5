"""The emulated chassis on its own: modes, enable, its command timeout, the twist coupling."""

from __future__ import annotations

import pytest

from gcvln.types import Twist
from testbench.chassis.emulator import EmulatedChassis
from testbench.hal import hexstd
from testbench.hal.clock import ManualClock
from testbench.hal.constants import MODE_CAN
from testbench.hal.transport import SerialTransport, memory_pipe

DEVICE = 0x01110100


class Host:
    """A raw HEX-STD host end on a memory pipe (no driver logic)."""

    def __init__(self) -> None:
        self.clock = ManualClock()
        host_end, chassis_end = memory_pipe()
        self.transport = SerialTransport(host_end)
        self.applied: list[Twist] = []
        self.measured = Twist()
        self.chassis = EmulatedChassis(
            SerialTransport(chassis_end),
            self.clock,
            apply_twist=self.applied.append,
            measured_twist=lambda: self.measured,
        )
        self.received: list[hexstd.Message] = []

    def send(self, message: hexstd.Message) -> None:
        self.transport.send(*hexstd.encode(message, DEVICE))

    def run(self, seconds: float, dt: float = 0.005) -> None:
        for _ in range(round(seconds / dt)):
            self.clock.advance(dt)
            self.chassis.tick()
            for arb, payload in self.transport.receive():
                self.received.append(hexstd.decode(arb, payload))


def test_speed_commands_move_nothing_until_enabled_and_in_can_mode() -> None:
    host = Host()
    host.send(hexstd.SpeedSet(300, 0, 0, 0))
    host.run(0.05)
    assert host.applied[-1] == Twist()
    host.send(hexstd.Enable())
    host.send(hexstd.StateSet(mode=MODE_CAN))
    host.send(hexstd.SpeedSet(300, -100, 500, 0))
    host.run(0.05)
    assert host.applied[-1] == Twist(0.3, -0.1, 0.5)
    assert host.chassis.commanded_twist == Twist(0.3, -0.1, 0.5)


def test_chassis_command_timeout_stops_and_flags_host_lost_until_commands_resume() -> None:
    host = Host()
    host.send(hexstd.Enable())
    host.send(hexstd.StateSet(mode=MODE_CAN))
    host.send(hexstd.SpeedSet(300, 0, 0, 0))
    host.run(0.45)
    assert host.applied[-1].vx == pytest.approx(0.3)
    host.run(0.1)
    assert host.applied[-1] == Twist() and host.chassis.host_lost
    errors = [m for m in host.received if isinstance(m, hexstd.ErrorReport)]
    assert "host_lost" in errors[-1].names()
    host.send(hexstd.SpeedSet(100, 0, 0, 0))
    host.run(0.02)
    assert not host.chassis.host_lost and host.applied[-1].vx == pytest.approx(0.1)


def test_feedback_reports_the_measured_twist_at_50_hz_and_heartbeat_enabled() -> None:
    host = Host()
    host.send(hexstd.Enable())
    host.measured = Twist(0.25, 0.0, 0.1)
    host.run(1.0)
    speeds = [m for m in host.received if isinstance(m, hexstd.SpeedFeedback)]
    beats = [m for m in host.received if isinstance(m, hexstd.Heartbeat)]
    assert 49 <= len(speeds) <= 51
    assert speeds[-1] == hexstd.SpeedFeedback(250, 0, 100, 0)
    assert 9 <= len(beats) <= 11 and beats[-1].enabled == 1
    odo = [m for m in host.received if isinstance(m, hexstd.Odometry)][-1]
    odo2 = [m for m in host.received if isinstance(m, hexstd.Odometry2)][-1]
    # 1 s at vx 0.25 m/s, wz 0.1 rad/s: wheel distances follow the inverse kinematics
    assert odo.dr_mm == pytest.approx((3**0.5 / 2 * 250 + 327 * 0.1), abs=6)
    assert odo2.dl2_mm == pytest.approx(-(327 * 0.1), abs=6)


def test_brake_standby_and_version_query() -> None:
    host = Host()
    host.send(hexstd.Enable())
    host.send(hexstd.StateSet(mode=MODE_CAN, brake=1))
    host.send(hexstd.SpeedSet(300, 0, 0, 0))
    host.send(hexstd.VersionQuery())
    host.run(0.02)
    assert host.applied[-1] == Twist()
    assert any(isinstance(m, hexstd.VersionReply) for m in host.received)
    host.send(hexstd.StateSet(mode=0))
    host.run(0.02)
    assert host.chassis.mode == 0


def test_coupling_needs_both_callables() -> None:
    with pytest.raises(ValueError, match="both"):
        EmulatedChassis(SerialTransport(memory_pipe()[0]), ManualClock(), apply_twist=print)
