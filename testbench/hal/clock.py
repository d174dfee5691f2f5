"""Clock port implementations: the wall clock for the robot and a manually stepped one for tests."""

from __future__ import annotations

import time


class MonotonicClock:
    """The wall clock (time.monotonic), seconds since this clock was created."""

    def __init__(self) -> None:
        self._t0 = time.monotonic()

    def now_s(self) -> float:
        return time.monotonic() - self._t0


class ManualClock:
    """Simulated time that only moves when advanced (tests, in-process bus exchange)."""

    def __init__(self, start_s: float = 0.0) -> None:
        self._now_s = start_s

    def now_s(self) -> float:
        return self._now_s

    def advance(self, dt_s: float) -> float:
        if dt_s < 0:
            raise ValueError(f"time cannot go backwards (dt_s={dt_s})")
        self._now_s += dt_s
        return self._now_s
