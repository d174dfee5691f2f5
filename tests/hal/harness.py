"""Base backends as uniform test rigs: a driver, a manual clock, and what reaches the wheels."""

from __future__ import annotations

import importlib.util
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field

import can

from gcvln.types import Twist
from testbench.chassis.emulator import EmulatedChassis
from testbench.chassis.faults import ChassisFaults
from testbench.chassis.links import chassis_on_pty
from testbench.chassis.plant import IdealPlant
from testbench.hal.base import BaseDriver
from testbench.hal.can_base import CanBaseDriver
from testbench.hal.clock import ManualClock
from testbench.hal.constants import TRIGGER_A_SPEC
from testbench.hal.framelog import FrameLog
from testbench.hal.serial_base import SerialBaseDriver
from testbench.hal.transport import CanTransport

PHYSICS_DT_S = 1.0 / 240.0


@dataclass
class Rig:
    """step(seconds) advances the clock in physics steps, ticking chassis (if any) and driver."""

    driver: BaseDriver
    clock: ManualClock
    wheels: Callable[[], Twist]  # what the base is being driven at
    chassis: EmulatedChassis | None = None
    plant: IdealPlant | None = None
    frames: FrameLog = field(default_factory=FrameLog)

    def step(self, seconds: float) -> None:
        for _ in range(round(seconds / PHYSICS_DT_S)):
            self.clock.advance(PHYSICS_DT_S)
            if self.chassis is not None:
                self.chassis.tick()
            self.driver.tick()

    def bring_up(self) -> None:
        ready = getattr(self.driver, "ready", True)
        for _ in range(240):
            if ready:
                return
            self.step(PHYSICS_DT_S)
            ready = getattr(self.driver, "ready", True)
        raise AssertionError("driver did not come up within 1 s")


def available_backends() -> list[str]:
    kinds = ["can", "serial"]
    if importlib.util.find_spec("testbench.hal.sim_base") is not None:
        kinds.append("sim")
    return kinds


@contextmanager
def make_rig(kind: str, faults: ChassisFaults | None = None) -> Iterator[Rig]:
    clock = ManualClock()
    frames = FrameLog()
    if kind == "can":
        channel = f"conformance-{id(frames):x}"
        chassis = EmulatedChassis(
            CanTransport(can.Bus(interface="virtual", channel=channel), clock), clock, faults=faults
        )
        driver: BaseDriver = CanBaseDriver(
            clock,
            TRIGGER_A_SPEC,
            bus=can.Bus(interface="virtual", channel=channel),
            frame_log=frames,
        )
        driver.open()
        rig = Rig(driver, clock, lambda: chassis.commanded_twist, chassis, chassis.plant, frames)
        try:
            yield rig
        finally:
            driver.close()
            chassis.close()
    elif kind == "serial":
        chassis, link = chassis_on_pty(clock, faults=faults)
        driver = SerialBaseDriver(clock, TRIGGER_A_SPEC, port=link.path, frame_log=frames)
        driver.open()
        rig = Rig(driver, clock, lambda: chassis.commanded_twist, chassis, chassis.plant, frames)
        try:
            yield rig
        finally:
            driver.close()
            link.close()
    elif kind == "sim":
        from testbench.hal import sim_base  # written alongside; joins when present

        driver = sim_base.SimBaseDriver(clock=clock, robot=TRIGGER_A_SPEC)
        driver.open()
        try:
            yield Rig(driver, clock, lambda: driver.commanded)
        finally:
            driver.close()
    else:
        raise ValueError(kind)
