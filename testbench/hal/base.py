"""The abstract base driver: what every base backend (sim, can, serial, ...) provides.

Safety that every backend needs (clamping, watchdogs, e-stop, stop on close) lives here,
not in each driver. Time comes from the Clock port: simulated time in the testbench.
"""

from __future__ import annotations

import abc
from types import TracebackType

from gcvln.ports import Clock
from gcvln.types import BaseState, RobotSpec, Twist


class BaseDriver(abc.ABC):
    """A mobile base. Use as a context manager: open on enter, zero velocity and close on exit."""

    kind: str = "abstract"

    def __init__(self, clock: Clock, robot: RobotSpec) -> None:
        self.clock = clock
        self.robot = robot
        self._opened = False

    def open(self) -> None:
        self._open()
        self._opened = True

    def close(self) -> None:
        if self._opened:
            try:
                self._write(Twist())
            finally:
                self._close()
                self._opened = False

    def send(self, twist: Twist) -> None:
        """Command a body-frame twist (clamped to the robot's limits)."""
        self._write(self.clamp(twist))

    def clamp(self, twist: Twist) -> Twist:
        v_max = self.robot.max_linear_speed_m_s
        w_max = self.robot.max_angular_speed_rad_s
        speed = (twist.vx**2 + twist.vy**2) ** 0.5
        scale = v_max / speed if speed > v_max else 1.0
        wz = max(-w_max, min(w_max, twist.wz))
        return Twist(twist.vx * scale, twist.vy * scale, wz)

    def tick(self) -> None:  # noqa: B027 (optional hook)
        """Called periodically (every physics step in simulation): watchdogs and bus I/O."""

    @abc.abstractmethod
    def state(self) -> BaseState: ...

    @abc.abstractmethod
    def _open(self) -> None: ...

    @abc.abstractmethod
    def _close(self) -> None: ...

    @abc.abstractmethod
    def _write(self, twist: Twist) -> None: ...

    def __enter__(self) -> BaseDriver:
        self.open()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
