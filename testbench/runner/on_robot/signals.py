"""Stopping an on-robot run on a stop signal: a stop request the control loop polls."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

from testbench.hal.stop_path import STOP_PATH


class StopRequest:
    """Set by a signal handler (or a caller) to make the loop stop at its next service call."""

    def __init__(self) -> None:
        self.signal_name: str | None = None

    @property
    def requested(self) -> bool:
        return self.signal_name is not None

    def request(self, signal_name: str) -> None:
        if self.signal_name is None:
            self.signal_name = signal_name


class Interrupted(Exception):
    """A stop was requested: while the devices came up (nothing was driven), or between two
    control steps (the loop ends; `drive` turns it into stop_reason "interrupted")."""

    def __init__(self, signal_name: str) -> None:
        super().__init__(signal_name)
        self.signal_name = signal_name


@contextlib.contextmanager
def stop_on_signals(stop: StopRequest) -> Iterator[None]:
    """SIGINT, SIGTERM, SIGHUP and SIGQUIT set `stop` instead of raising (the process's stop
    path, testbench.hal.stop_path, with this run as its listener); its handlers go once the
    block has ended and every base is closed.

    A second signal raises SignalStop (a KeyboardInterrupt), so a loop stuck in a driver call
    can still be broken; zero + brake + close are not interrupted by it. Off the main thread
    (where handlers cannot be installed) signals are not handled."""
    with STOP_PATH.listening(stop.request):
        yield


__all__ = ["Interrupted", "StopRequest", "stop_on_signals"]
