"""A stand-in for the simulated base: follows the commanded twist within acceleration limits."""

from __future__ import annotations

import math

from gcvln.types import Twist


class IdealPlant:
    """Body twist that tracks the command with limited acceleration (m/s^2, rad/s^2).

    `apply` and `measured` are the coupling the emulated chassis uses; the simulator's base
    offers the same two callables."""

    def __init__(self, max_linear_accel_m_s2: float = 1.0, max_angular_accel_rad_s2: float = 3.0):
        self.max_linear_accel_m_s2 = max_linear_accel_m_s2
        self.max_angular_accel_rad_s2 = max_angular_accel_rad_s2
        self._command = Twist()
        self._twist = Twist()

    def apply(self, twist: Twist) -> None:
        self._command = twist

    def measured(self) -> Twist:
        return self._twist

    def step(self, dt_s: float) -> None:
        dvx = self._command.vx - self._twist.vx
        dvy = self._command.vy - self._twist.vy
        dv = math.hypot(dvx, dvy)
        limit = self.max_linear_accel_m_s2 * dt_s
        scale = limit / dv if dv > limit else 1.0
        dw = self._command.wz - self._twist.wz
        wlim = self.max_angular_accel_rad_s2 * dt_s
        self._twist = Twist(
            self._twist.vx + dvx * scale,
            self._twist.vy + dvy * scale,
            self._twist.wz + max(-wlim, min(wlim, dw)),
        )
