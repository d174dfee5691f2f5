"""Fault handling end to end: every case ends with zero commanded and a clear message."""

from __future__ import annotations

import can
import pytest

from gcvln.types import Twist
from testbench.chassis.faults import ChassisFaults
from testbench.chassis.plant import IdealPlant
from testbench.errors import DriverError
from testbench.hal import hexstd
from testbench.hal.clock import ManualClock
from testbench.hal.hil import build_hil_base

from .harness import drive_hil, make_rig


@pytest.mark.parametrize("kind", ["can", "serial"])
def test_silent_chassis_is_detected_within_the_heartbeat_timeout(kind: str) -> None:
    with make_rig(kind, ChassisFaults(silent_after_s=0.5)) as rig:
        rig.bring_up()
        with pytest.raises(DriverError, match=r"stopped answering.*commanded zero and brake"):
            for _ in range(100):
                rig.driver.send(Twist(0.3, 0.0, 0.0))
                rig.step(0.05)
        assert rig.clock.now_s() < 0.5 + 1.6
        rig.chassis.tick()  # the chassis still listens: it received the zero
        assert rig.wheels().is_zero()
        assert rig.chassis.brake


def test_flood_of_malformed_can_frames_is_counted_and_dropped() -> None:
    with make_rig("can") as rig:
        rig.bring_up()
        intruder = can.Bus(interface="virtual", channel=rig.chassis.transport.bus.channel_id)
        try:
            for i in range(300):
                # too short state frames, unknown functions, standard-id frames
                intruder.send(can.Message(arbitration_id=0x011101B1, data=b"\x00\x02"))
                intruder.send(can.Message(arbitration_id=0x01110177, data=bytes(8)))
                intruder.send(can.Message(arbitration_id=0x123, data=b"x", is_extended_id=False))
                if i % 10 == 0:
                    rig.driver.send(Twist(0.2, 0.0, 0.0))
                    rig.step(0.02)
            rig.driver.send(Twist(0.2, 0.0, 0.0))
            rig.step(0.05)
            assert rig.driver.malformed >= 600
            assert rig.driver.transport.malformed >= 300
            assert rig.wheels().vx == pytest.approx(0.2)
            assert rig.driver.state().online
        finally:
            intruder.shutdown()


def test_serial_garbage_is_counted_and_the_stream_recovers() -> None:
    clock = ManualClock()
    plant = IdealPlant()
    rig = build_hil_base("serial", plant.apply, plant.measured, clock)
    try:
        chassis_stream = rig.chassis.transport.stream  # type: ignore[attr-defined]
        for _ in range(240):
            clock.advance(1 / 240)
            plant.step(1 / 240)
            rig.tick()
        for _ in range(200):
            chassis_stream.write(
                b"\x55\x10garbage\x55\x03" + hexstd.serial_encode(0x011101B1, b"\x00")
            )
            rig.driver.send(Twist(0.1, 0.0, 0.0))
            clock.advance(1 / 240)
            plant.step(1 / 240)
            rig.tick()
        assert rig.driver.malformed_transport > 200
        assert rig.driver.malformed >= 200  # the 1-byte state frames
        assert rig.chassis.commanded_twist.vx == pytest.approx(0.1)
        assert rig.driver.state().online
    finally:
        rig.close()


@pytest.mark.parametrize("kind", ["can", "serial"])
def test_chassis_error_flag_stops_the_base_with_its_name(kind: str) -> None:
    faults = ChassisFaults(error_after_s=0.6, error_motor=1, error_flags=hexstd.FLAG_ESTOP)
    with make_rig(kind, faults) as rig:
        rig.bring_up()
        with pytest.raises(DriverError, match=r"reports a fault: motor:0x01, estop"):
            for _ in range(40):
                rig.driver.send(Twist(0.3, 0.0, 0.0))
                rig.step(0.05)
        assert rig.driver.commanded.is_zero()
        assert rig.clock.now_s() < 0.6 + 0.1


def test_dropped_and_delayed_frames_still_drive_and_track_odometry() -> None:
    clock = ManualClock()
    plant = IdealPlant()
    faults = ChassisFaults(can_frame_drop=0.3, rx_frame_drop=0.2, delay_s=0.03, seed=7)
    rig = build_hil_base("can", plant.apply, plant.measured, clock, faults=faults)
    try:
        drive_hil(rig, clock, plant, Twist(0.2, 0.0, 0.0), 240 * 3)
        assert rig.chassis.dropped_tx > 100 and rig.chassis.dropped_rx > 10
        assert rig.driver.state().odom.x == pytest.approx(
            rig.chassis.wheel_distances_m[2] / (3**0.5 / 2), abs=0.03
        )
        assert rig.driver.state().online
    finally:
        rig.close()
