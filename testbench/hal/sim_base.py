"""The `sim` base backend: the HAL base driver on top of the simulated TRIGGER-A.

Commands go to the simulated drive (body frame, after the HAL's clamping and watchdogs); the
state is what the simulated drive measures: body twist, wheel odometry in the odom frame (the
start pose), mode 2 (CAN), no errors, online. Time is the simulation's clock.
"""

from __future__ import annotations

from gcvln.ports import Clock
from gcvln.types import BaseState, RobotSpec, Twist
from testbench.hal.base import BaseDriver, SafetyConfig
from testbench.hal.constants import MODE_CAN
from testbench.sim.simulation import Simulation


class SimBaseDriver(BaseDriver):
    """open_base("sim", simulation=sim): the simulation is stepped by its owner, not here."""

    kind = "sim"

    def __init__(
        self,
        simulation: Simulation,
        clock: Clock | None = None,
        robot: RobotSpec | None = None,
        *,
        safety: SafetyConfig | None = None,
        battery_v: float | None = None,
    ) -> None:
        super().__init__(clock or simulation, robot or simulation.robot_model.spec(), safety=safety)
        self.simulation = simulation
        self.battery_v = battery_v

    def _open(self) -> None:
        self.simulation.send(Twist())

    def _close(self) -> None:
        """Nothing to release: the Simulation's owner closes it."""

    def _write(self, twist: Twist) -> None:
        self.simulation.send(twist)

    def state(self) -> BaseState:
        measured = self.simulation.base_measurement()
        return BaseState(
            twist=measured.twist,
            odom=measured.odom,
            battery_v=self.battery_v,
            mode=MODE_CAN,
            errors=(),
            online=True,
            stamp_s=measured.stamp_s,
        )
