"""Put an emulated chassis on a link: a serial pseudo-terminal or a python-can bus; run it live."""

from __future__ import annotations

import contextlib
import os
import time
import tty
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from gcvln.ports import Clock
from testbench.chassis.emulator import EmulatedChassis
from testbench.hal.framelog import FrameLog
from testbench.hal.transport import CanTransport, FdStream, SerialTransport


@dataclass
class PtyLink:
    """A pseudo-terminal: the chassis holds the master, a host opens `path` (the slave)."""

    master_fd: int
    slave_fd: int
    path: str

    def close(self) -> None:
        for fd in (self.master_fd, self.slave_fd):
            with contextlib.suppress(OSError):
                os.close(fd)


def open_pty() -> PtyLink:
    """A raw (no echo, no line editing, no XON/XOFF) pty pair.

    The chassis keeps the slave open too, so the pty survives hosts connecting and leaving."""
    master_fd, slave_fd = os.openpty()
    tty.setraw(slave_fd)
    return PtyLink(master_fd, slave_fd, os.ttyname(slave_fd))


def chassis_on_pty(
    clock: Clock, frame_log: FrameLog | None = None, **options: Any
) -> tuple[EmulatedChassis, PtyLink]:
    """An emulated chassis behind a new pty; give the host `link.path`."""
    link = open_pty()
    transport = SerialTransport(FdStream(link.master_fd, owns_fd=False), clock, frame_log)
    return EmulatedChassis(transport, clock, **options), link


def chassis_on_can(
    clock: Clock,
    *,
    interface: str = "virtual",
    channel: str = "hexstd",
    bus: Any = None,
    frame_log: FrameLog | None = None,
    **options: Any,
) -> EmulatedChassis:
    """An emulated chassis on a python-can bus (virtual: reachable only from this process)."""
    import can

    if bus is None:
        bus = can.Bus(interface=interface, channel=channel)
    return EmulatedChassis(CanTransport(bus, clock, frame_log), clock, **options)


def serve(
    chassis: EmulatedChassis,
    period_s: float = 0.002,
    until: Callable[[], bool] = lambda: False,
    sleep: Callable[[float], None] = time.sleep,
) -> None:
    """Tick the chassis every period_s of wall time until `until()` is true (or Ctrl-C)."""
    while not until():
        chassis.tick()
        sleep(period_s)
