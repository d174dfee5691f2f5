"""The simulation's physics rate and the check that a loop rate divides it (scenario and sim)."""

from __future__ import annotations

import math

from testbench.errors import BadInputError

PHYSICS_RATE_HZ = 240


def steps_per_period(rate_hz: float, physics_rate_hz: int, what: str) -> int:
    """Physics steps per period of a loop rate; BadInputError unless the rate divides physics."""
    if not (rate_hz > 0 and math.isfinite(rate_hz)):
        raise BadInputError(f"{what} rate must be a positive number of hertz, got {rate_hz}")
    steps = physics_rate_hz / rate_hz
    if abs(steps - round(steps)) > 1e-9 or round(steps) < 1:
        divisors = [d for d in range(1, physics_rate_hz + 1) if physics_rate_hz % d == 0]
        options = ", ".join(f"{physics_rate_hz / d:g}" for d in divisors[:12])
        raise BadInputError(
            f"{what} rate {rate_hz:g} Hz does not divide the physics rate {physics_rate_hz} Hz; "
            f"use one of {options}, ... Hz"
        )
    return round(steps)
