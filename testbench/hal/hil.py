"""Hardware-in-the-loop in one call: emulated chassis + bus + the real CAN or serial driver.

For `testbench run --base can|serial`: the emulated chassis drives the simulated base through
two callables (`set_velocity(twist)`, `get_twist() -> Twist`), everything runs on the sim
clock, and `rig.tick()` (chassis, then driver) is called once per physics step, so the run is
deterministic. `rig.frames` holds every frame the driver sent ('tx') and received ('rx') for
the /base/frames recording topic.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from gcvln.ports import Clock
from gcvln.types import RobotSpec, Twist
from testbench.chassis.emulator import EmulatedChassis
from testbench.chassis.faults import ChassisFaults
from testbench.errors import BadInputError
from testbench.hal.constants import DEFAULT_TIMING, TRIGGER_A_SPEC, HexStdTiming
from testbench.hal.framelog import FrameLog
from testbench.hal.hexstd_driver import HexStdBaseDriver
from testbench.hal.transport import CanTransport, SerialTransport, memory_pipe

_channel_ids = itertools.count()


@dataclass
class HilRig:
    """The parts of one hardware-in-the-loop base; close() stops the driver and the chassis."""

    driver: HexStdBaseDriver
    chassis: EmulatedChassis
    frames: FrameLog

    def tick(self) -> None:
        """One bus exchange step; raises DriverError (after zero + brake) if the base is lost."""
        self.chassis.tick()
        self.driver.tick()

    def close(self) -> None:
        try:
            self.driver.close()
        finally:
            self.chassis.tick()  # let the chassis see the final zero
            self.chassis.close()


def build_hil_base(
    kind: str,
    set_velocity: Callable[[Twist], None],
    get_twist: Callable[[], Twist],
    clock: Clock,
    *,
    robot: RobotSpec = TRIGGER_A_SPEC,
    faults: ChassisFaults | None = None,
    timing: HexStdTiming = DEFAULT_TIMING,
    channel: str | None = None,
    max_frames: int | None = 200_000,
    **chassis_options: Any,
) -> HilRig:
    """Build and open the driver of `kind` ('can' or 'serial') against an emulated chassis.

    CAN uses python-can's virtual bus on a fresh channel (or `channel`); serial uses an
    in-memory byte pipe carrying the CAN2COM framing (a pty would add kernel timing)."""
    frames = FrameLog(max_records=max_frames)
    options: dict[str, Any] = dict(
        apply_twist=set_velocity, measured_twist=get_twist, timing=timing, faults=faults
    )
    options.update(chassis_options)
    driver: HexStdBaseDriver
    if kind == "can":
        import can

        from testbench.hal.can_base import CanBaseDriver

        name = channel or f"hil-{next(_channel_ids)}-{id(frames):x}"
        chassis_bus = can.Bus(interface="virtual", channel=name)
        host_bus = can.Bus(interface="virtual", channel=name)
        chassis = EmulatedChassis(CanTransport(chassis_bus, clock), clock, **options)
        driver = CanBaseDriver(
            clock,
            robot,
            interface="virtual",
            channel=name,
            bus=host_bus,
            frame_log=frames,
            timing=timing,
        )
    elif kind == "serial":
        from testbench.hal.serial_base import SerialBaseDriver

        host_end, chassis_end = memory_pipe()
        chassis = EmulatedChassis(SerialTransport(chassis_end, clock), clock, **options)
        driver = SerialBaseDriver(clock, robot, stream=host_end, frame_log=frames, timing=timing)
    else:
        raise BadInputError(f"hardware-in-the-loop base must be 'can' or 'serial', not '{kind}'")
    driver.open()
    return HilRig(driver, chassis, frames)
