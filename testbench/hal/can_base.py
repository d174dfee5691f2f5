"""The `can` base backend: HEX-STD over python-can (socketcan, virtual, pcan, ...)."""

from __future__ import annotations

from typing import Any

from gcvln.ports import Clock
from gcvln.types import RobotSpec
from testbench.errors import BadInputError
from testbench.hal.constants import CAN_BITRATE, TRIGGER_A_SPEC
from testbench.hal.framelog import FrameLog
from testbench.hal.hexstd_driver import HexStdBaseDriver
from testbench.hal.transport import CanTransport


class CanBaseDriver(HexStdBaseDriver):
    """HEX-STD on a CAN bus. Give `bus` (an open python-can bus) or interface/channel/bitrate."""

    kind = "can"

    def __init__(
        self,
        clock: Clock,
        robot: RobotSpec = TRIGGER_A_SPEC,
        *,
        interface: str = "socketcan",
        channel: str = "can0",
        bitrate: int = CAN_BITRATE,
        bus: Any = None,
        frame_log: FrameLog | None = None,
        **options: Any,
    ) -> None:
        self.interface = interface
        self.channel = channel
        self.bitrate = bitrate

        def factory() -> CanTransport:
            return CanTransport(bus if bus is not None else self._open_bus(), clock, frame_log)

        super().__init__(factory, clock, robot, **options)

    def _open_bus(self) -> Any:
        import can

        try:
            return can.Bus(interface=self.interface, channel=self.channel, bitrate=self.bitrate)
        except (can.CanError, OSError, ValueError, ImportError) as exc:
            # nothing was sent: bad input (exit 2), not a fault of a running base
            raise BadInputError(
                f"cannot open CAN interface '{self.interface}' channel '{self.channel}': {exc}"
            ) from exc

    def _link_hint(self) -> str:
        return f"CAN {self.interface}:{self.channel} at {self.bitrate} bit/s"
