"""One contract for every base backend that can run here (can, serial, sim when present)."""

from __future__ import annotations

import itertools

import pytest

from gcvln.types import Twist
from testbench.errors import DriverError

from .harness import available_backends, make_rig

BACKENDS = available_backends()


@pytest.fixture(params=BACKENDS)
def rig(request):
    with make_rig(request.param) as r:
        r.bring_up()
        yield r


def test_drives_then_zero_after_the_command_watchdog(rig) -> None:
    rig.driver.send(Twist(0.3, 0.0, 0.0))
    rig.step(0.3)
    assert rig.wheels().vx == pytest.approx(0.3)
    rig.step(0.4)  # 0.7 s after the only command
    assert rig.wheels().is_zero()
    assert rig.driver.state().online


def test_stop_on_close(rig) -> None:
    rig.driver.send(Twist(0.2, 0.1, 0.3))
    rig.step(0.2)
    assert not rig.wheels().is_zero()
    rig.driver.close()
    if rig.chassis is not None:
        rig.chassis.tick()
    assert rig.wheels().is_zero()


def test_state_timestamps_are_monotonic(rig) -> None:
    stamps = []
    for _ in range(50):
        rig.driver.send(Twist(0.1, 0.0, 0.0))
        rig.step(0.02)
        stamps.append(rig.driver.state().stamp_s)
    assert all(b >= a for a, b in itertools.pairwise(stamps))
    assert stamps[-1] > stamps[0]


def test_odometry_is_in_metres(rig) -> None:
    for _ in range(40):  # 2 s at 0.2 m/s forward
        rig.driver.send(Twist(0.2, 0.0, 0.0))
        rig.step(0.05)
    rig.driver.send(Twist())
    rig.step(0.5)
    odom = rig.driver.state().odom
    # 0.4 m minus the ramp-up at 1 m/s^2 (0.02 m), give or take one feedback period
    assert odom.x == pytest.approx(0.38, abs=0.02)
    assert abs(odom.y) < 0.01


def test_offline_detection(rig) -> None:
    if rig.chassis is None:
        pytest.skip("this backend has no link that can go silent")
    rig.driver.send(Twist(0.2, 0.0, 0.0))
    rig.step(0.1)
    silent_at_s = rig.clock.now_s()
    rig.chassis.tick = lambda: None  # the chassis stops answering (and stops listening)
    with pytest.raises(DriverError, match="stopped answering"):
        for _ in range(50):
            rig.driver.send(Twist(0.2, 0.0, 0.0))
            rig.step(0.05)
    # heartbeats come every 0.1 s, so the last one is up to 0.1 s before the silence
    assert 1.35 <= rig.clock.now_s() - silent_at_s <= 1.55
    assert rig.driver.commanded.is_zero()
    speed = [f for f in rig.frames if f.direction == "tx" and f.func == 0x12]
    assert speed[-1].payload == bytes(8)
