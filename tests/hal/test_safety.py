"""Safety in the BaseDriver class: clamp, watchdogs, e-stop, stop on close (on a manual clock)."""

from __future__ import annotations

import math

import pytest

from gcvln.types import BaseState, Pose2D, Twist
from testbench.errors import DriverError
from testbench.hal.base import BaseDriver
from testbench.hal.clock import ManualClock
from testbench.hal.constants import TRIGGER_A_SPEC


class FakeDriver(BaseDriver):
    kind = "fake"
    heartbeat_required = True

    def __init__(self, clock: ManualClock) -> None:
        super().__init__(clock, TRIGGER_A_SPEC)
        self.written: list[Twist] = []
        self.brakes = 0
        self.heartbeat_s: float | None = None
        self.faults: tuple[str, ...] = ()
        self.closed = False

    def state(self) -> BaseState:
        return BaseState(Twist(), Pose2D(), None, 2, (), self.fault is None, self.clock.now_s())

    def _open(self) -> None:
        pass

    def _close(self) -> None:
        self.closed = True

    def _write(self, twist: Twist) -> None:
        self.written.append(twist)

    def _brake(self) -> None:
        self.brakes += 1

    def _last_heartbeat_s(self) -> float | None:
        return self.heartbeat_s

    def _device_faults(self) -> tuple[str, ...]:
        return self.faults


@pytest.fixture
def rig() -> tuple[ManualClock, FakeDriver]:
    clock = ManualClock()
    driver = FakeDriver(clock)
    driver.open()
    driver.heartbeat_s = 0.0
    return clock, driver


def test_clamp_limits_speed_norm_and_yaw_rate(rig) -> None:
    _, driver = rig
    out = driver.clamp(Twist(3.0, 4.0, -9.0))
    assert math.hypot(out.vx, out.vy) == pytest.approx(0.8)
    assert out.vx / out.vy == pytest.approx(0.75)
    assert out.wz == -1.5
    assert driver.clamp(Twist(float("nan"), 0.1, 0.0)) == Twist()


def test_command_watchdog_zeroes_a_stale_command(rig) -> None:
    clock, driver = rig
    driver.send(Twist(0.3, 0, 0))
    for _ in range(24):  # 0.48 s
        clock.advance(0.02)
        driver.heartbeat_s = clock.now_s()
        driver.tick()
    assert driver.written[-1] == Twist(0.3, 0, 0)
    for _ in range(3):
        clock.advance(0.02)
        driver.heartbeat_s = clock.now_s()
        driver.tick()
    assert driver.written[-1] == Twist()


def test_heartbeat_watchdog_stops_brakes_and_raises(rig) -> None:
    clock, driver = rig
    driver.send(Twist(0.2, 0, 0))
    clock.advance(1.4)
    driver.send(Twist(0.2, 0, 0))
    driver.tick()
    clock.advance(0.2)
    with pytest.raises(DriverError, match=r"stopped answering: last heartbeat 1\.60 s ago"):
        driver.tick()
    assert driver.written[-1] == Twist() and driver.brakes == 1
    with pytest.raises(DriverError):
        driver.send(Twist(0.2, 0, 0))
    assert driver.written[-1] == Twist()
    assert not driver.state().online


def test_no_heartbeat_at_all_fails_after_the_discovery_timeout() -> None:
    clock = ManualClock()
    driver = FakeDriver(clock)
    driver.open()
    clock.advance(1.9)
    driver.tick()
    clock.advance(0.2)
    with pytest.raises(DriverError, match=r"did not answer within 2\.0 s"):
        driver.tick()


def test_device_fault_stops_the_base(rig) -> None:
    _clock, driver = rig
    driver.send(Twist(0.2, 0, 0))
    driver.faults = ("motor:0x01",)
    with pytest.raises(DriverError, match="motor:0x01"):
        driver.tick()
    assert driver.written[-1] == Twist() and driver.brakes == 1


def test_estop_latches_until_released(rig) -> None:
    _, driver = rig
    driver.send(Twist(0.2, 0, 0))
    driver.estop()
    driver.send(Twist(0.2, 0, 0))
    assert driver.written[-1] == Twist() and driver.brakes == 1
    driver.release_estop()
    driver.send(Twist(0.2, 0, 0))
    assert driver.written[-1] == Twist(0.2, 0, 0)


def test_close_commands_zero_even_after_a_fault_and_on_ctrl_c() -> None:
    clock = ManualClock()
    driver = FakeDriver(clock)
    with pytest.raises(KeyboardInterrupt), driver:
        driver.send(Twist(0.2, 0, 0))
        raise KeyboardInterrupt
    assert driver.written[-1] == Twist() and driver.closed
    driver.close()  # closing twice is harmless
