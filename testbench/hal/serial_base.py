"""The `serial` base backend: HEX-STD through the CAN2COM hub (USB serial, 460800 8N1)."""

from __future__ import annotations

from typing import Any

from gcvln.ports import Clock
from gcvln.types import RobotSpec
from testbench.errors import BadInputError
from testbench.hal.constants import SERIAL_BAUD, TRIGGER_A_SPEC
from testbench.hal.framelog import FrameLog
from testbench.hal.hexstd_driver import HexStdBaseDriver
from testbench.hal.transport import ByteStream, PySerialStream, SerialTransport


class SerialBaseDriver(HexStdBaseDriver):
    """HEX-STD over a serial port. Give `port` (a device path) or `stream` (a ByteStream)."""

    kind = "serial"

    def __init__(
        self,
        clock: Clock,
        robot: RobotSpec = TRIGGER_A_SPEC,
        *,
        port: str | None = None,
        baud: int = SERIAL_BAUD,
        stream: ByteStream | None = None,
        frame_log: FrameLog | None = None,
        **options: Any,
    ) -> None:
        if port is None and stream is None:
            raise BadInputError("the serial base needs a port (e.g. --port /dev/ttyUSB0)")
        self.port = port
        self.baud = baud

        def factory() -> SerialTransport:
            return SerialTransport(
                stream if stream is not None else self._open_port(), clock, frame_log
            )

        super().__init__(factory, clock, robot, **options)

    def _open_port(self) -> ByteStream:
        import serial

        try:
            port = serial.Serial(self.port, self.baud, timeout=0, write_timeout=0.05)
        except (serial.SerialException, OSError, ValueError) as exc:
            # nothing was sent: bad input (exit 2), not a fault of a running base
            raise BadInputError(f"cannot open serial port {self.port}: {exc}") from exc
        return PySerialStream(port)

    def _link_hint(self) -> str:
        return f"serial port {self.port} at {self.baud} baud"
