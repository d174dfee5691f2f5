"""Pacing the on-robot loop on the wall clock while the base's bus keeps being serviced."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Protocol

from gcvln.ports import Clock

SERVICE_PERIOD_S = 0.002  # base bus I/O between control steps (the speed stream is 50 Hz)


class Waiter(Protocol):
    """Waits until the clock reaches deadline_s, calling service() meanwhile; returns early
    when service() returns False."""

    def wait_until(self, deadline_s: float, service: Callable[[], bool]) -> None: ...


class WallClockWaiter:
    """Sleeps on the wall clock, servicing every service_period_s."""

    def __init__(self, clock: Clock, service_period_s: float = SERVICE_PERIOD_S) -> None:
        self.clock = clock
        self.service_period_s = service_period_s

    def wait_until(self, deadline_s: float, service: Callable[[], bool]) -> None:
        while True:
            if not service():
                return
            remaining = deadline_s - self.clock.now_s()
            if remaining <= 0:
                return
            time.sleep(min(self.service_period_s, remaining))


__all__ = ["SERVICE_PERIOD_S", "Waiter", "WallClockWaiter"]
