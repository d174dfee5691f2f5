"""Base backends as uniform test rigs: a driver, a manual clock, and what reaches the wheels."""

from __future__ import annotations

import importlib.util
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

import can

from gcvln.ports import Clock
from gcvln.types import Pose2D, Twist
from testbench.chassis.emulator import EmulatedChassis
from testbench.chassis.faults import ChassisFaults
from testbench.chassis.links import chassis_on_pty
from testbench.chassis.plant import IdealPlant
from testbench.hal.base import BaseDriver
from testbench.hal.can_base import CanBaseDriver
from testbench.hal.clock import ManualClock
from testbench.hal.constants import TRIGGER_A_SPEC
from testbench.hal.framelog import FrameLog
from testbench.hal.hil import HilRig
from testbench.hal.serial_base import SerialBaseDriver
from testbench.hal.transport import CanTransport

PHYSICS_DT_S = 1.0 / 240.0


@dataclass
class Rig:
    """step(seconds) advances the clock in physics steps, ticking chassis (if any) and driver."""

    driver: Any  # a BaseDriver; backend attributes are inspected by the tests
    clock: Clock
    wheels: Callable[[], Twist]  # what the base is being driven at
    chassis: Any = None  # EmulatedChassis or None
    plant: IdealPlant | None = None
    frames: FrameLog = field(default_factory=FrameLog)
    physics_step: Callable[[], None] | None = None  # the simulator's step, when there is one

    def step(self, seconds: float) -> None:
        for _ in range(round(seconds / PHYSICS_DT_S)):
            if self.physics_step is not None:
                self.physics_step()
            elif isinstance(self.clock, ManualClock):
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


def drive_hil(
    rig: HilRig, clock: ManualClock, plant: IdealPlant, twist: Twist, physics_steps: int
) -> None:
    """Step the clock, the plant and the bus at 240 Hz for `physics_steps` steps, sending `twist`
    every 12th step (20 Hz) while the driver is ready."""
    for i in range(physics_steps):
        if i % 12 == 0 and rig.driver.ready:
            rig.driver.send(twist)
        clock.advance(1 / 240)
        plant.step(1 / 240)
        rig.tick()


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
        from testbench.robot_model import find_robot
        from testbench.scenario.models import CameraConfig, PoseConfig, World
        from testbench.sim.simulation import SensorConfig, Simulation
        from testbench.world.layout import build_layout

        layout = build_layout(
            World.model_validate({"rooms": [{"name": "room", "min": [0, 0], "max": [10, 4]}]})
        )
        sensors = SensorConfig(
            CameraConfig(width=64, height=40, rate_hz=5.0, depth_noise=False),
            PoseConfig(drift_per_m=0.0),
        )
        simulation = Simulation(layout, find_robot("hexmove_trigger_a"), Pose2D(2, 2, 0), sensors)
        driver = sim_base.SimBaseDriver(simulation)
        driver.open()
        try:
            yield Rig(driver, simulation, lambda: driver.commanded, physics_step=simulation.step)
        finally:
            driver.close()
            simulation.close()
    else:
        raise ValueError(kind)
