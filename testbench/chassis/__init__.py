"""An emulated Hexmove chassis speaking HEX-STD, for hardware-in-the-loop tests without a robot."""

from testbench.chassis.emulator import EmulatedChassis
from testbench.chassis.faults import ChassisFaults
from testbench.chassis.plant import IdealPlant

__all__ = ["ChassisFaults", "EmulatedChassis", "IdealPlant"]
