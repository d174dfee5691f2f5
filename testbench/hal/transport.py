"""Frame transports for HEX-STD: a CAN bus (python-can) or a serial byte stream (CAN2COM framing).

Both move (29-bit id, payload) pairs without blocking: `receive()` returns what has arrived,
`send()` never raises for a full buffer (the frame is counted in `send_errors` and dropped),
so a driver stepped with the simulation never stalls.
"""

from __future__ import annotations

import abc
import errno
import logging
import os
from collections import deque
from typing import Any, Protocol

from gcvln.ports import Clock
from testbench.errors import DriverError
from testbench.hal.framelog import FrameLog
from testbench.hal.hexstd import ID_MASK_29, SerialDeframer, serial_encode

log = logging.getLogger(__name__)


class Transport(abc.ABC):
    """Moves frames; logs them (direction seen from this end) when given a FrameLog."""

    def __init__(self, clock: Clock | None = None, frame_log: FrameLog | None = None) -> None:
        self._clock = clock
        self._log = frame_log
        self.malformed = 0  # frames dropped at the transport level (not HEX-STD, bad framing)
        self.send_errors = 0

    def _record(self, direction: str, arbitration_id: int, payload: bytes) -> None:
        if self._log is not None:
            stamp = self._clock.now_s() if self._clock is not None else 0.0
            self._log.add(stamp, direction, arbitration_id, payload)

    def send(self, arbitration_id: int, payload: bytes) -> bool:
        ok = self._send(arbitration_id, payload)
        if ok:
            self._record("tx", arbitration_id, payload)
        else:
            self.send_errors += 1
        return ok

    def receive(self) -> list[tuple[int, bytes]]:
        frames = self._receive()
        for arbitration_id, payload in frames:
            self._record("rx", arbitration_id, payload)
        return frames

    @abc.abstractmethod
    def _send(self, arbitration_id: int, payload: bytes) -> bool: ...

    @abc.abstractmethod
    def _receive(self) -> list[tuple[int, bytes]]: ...

    @abc.abstractmethod
    def close(self) -> None: ...


class CanTransport(Transport):
    """A python-can bus; only extended data frames are HEX-STD, the rest count as malformed."""

    def __init__(
        self, bus: Any, clock: Clock | None = None, frame_log: FrameLog | None = None
    ) -> None:
        super().__init__(clock, frame_log)
        self.bus = bus

    def _send(self, arbitration_id: int, payload: bytes) -> bool:
        import can

        message = can.Message(
            arbitration_id=arbitration_id & ID_MASK_29, data=payload, is_extended_id=True
        )
        try:
            self.bus.send(message, timeout=0.0)
        except can.CanError as exc:
            log.warning("CAN send failed: %s", exc)
            return False
        return True

    def _receive(self) -> list[tuple[int, bytes]]:
        out = []
        while True:
            message = self.bus.recv(timeout=0.0)
            if message is None:
                break
            if message.is_error_frame or message.is_remote_frame or not message.is_extended_id:
                self.malformed += 1
                continue
            out.append((int(message.arbitration_id), bytes(message.data)))
        return out

    def close(self) -> None:
        self.bus.shutdown()


class ByteStream(Protocol):
    """A non-blocking byte pipe (a serial port, a pty end, an in-memory pipe)."""

    def write(self, data: bytes) -> bool: ...

    def read_available(self) -> bytes: ...

    def close(self) -> None: ...


class SerialTransport(Transport):
    """HEX-STD frames in CAN2COM framing over a byte stream; bad framing counts as malformed."""

    def __init__(
        self, stream: ByteStream, clock: Clock | None = None, frame_log: FrameLog | None = None
    ) -> None:
        super().__init__(clock, frame_log)
        self.stream = stream
        self._deframer = SerialDeframer()

    def _send(self, arbitration_id: int, payload: bytes) -> bool:
        return self.stream.write(serial_encode(arbitration_id, payload))

    def _receive(self) -> list[tuple[int, bytes]]:
        frames = self._deframer.feed(self.stream.read_available())
        self.malformed = self._deframer.dropped
        return frames

    def close(self) -> None:
        self.stream.close()


class PySerialStream:
    """A pyserial port as a ByteStream; a vanished port (USB unplugged) raises DriverError."""

    def __init__(self, port: Any) -> None:
        self.port = port

    def write(self, data: bytes) -> bool:
        import serial

        try:
            self.port.write(data)
        except serial.SerialTimeoutException:
            return False
        except (serial.SerialException, OSError) as exc:
            raise DriverError(f"serial port {self.port.port} failed: {exc}") from exc
        return True

    def read_available(self) -> bytes:
        import serial

        try:
            waiting = self.port.in_waiting
            return bytes(self.port.read(waiting)) if waiting else b""
        except (serial.SerialException, OSError) as exc:
            raise DriverError(f"serial port {self.port.port} failed: {exc}") from exc

    def close(self) -> None:
        self.port.close()


class FdStream:
    """A file descriptor (a pty master) as a non-blocking ByteStream."""

    def __init__(self, fd: int, owns_fd: bool = True) -> None:
        self.fd = fd
        self._owns_fd = owns_fd
        os.set_blocking(fd, False)

    def write(self, data: bytes) -> bool:
        try:
            return os.write(self.fd, data) == len(data)
        except BlockingIOError:
            return False  # nobody reads the other end: drop rather than stall
        except OSError as exc:
            if exc.errno in (errno.EIO, errno.EAGAIN):
                return False
            raise

    def read_available(self) -> bytes:
        chunks = []
        while True:
            try:
                chunk = os.read(self.fd, 4096)
            except BlockingIOError:
                break
            except OSError as exc:
                if exc.errno == errno.EIO:  # pty: no process has the other end open
                    break
                raise
            if not chunk:
                break
            chunks.append(chunk)
        return b"".join(chunks)

    def close(self) -> None:
        if self._owns_fd and self.fd >= 0:
            os.close(self.fd)
            self.fd = -1


class MemoryStream:
    """One end of an in-memory byte pipe (deterministic; for stepping with the simulation)."""

    def __init__(self, inbox: deque[bytes], outbox: deque[bytes]) -> None:
        self._inbox = inbox
        self._outbox = outbox

    def write(self, data: bytes) -> bool:
        self._outbox.append(bytes(data))
        return True

    def read_available(self) -> bytes:
        data = b"".join(self._inbox)
        self._inbox.clear()
        return data

    def close(self) -> None:
        pass


def memory_pipe() -> tuple[MemoryStream, MemoryStream]:
    """Two connected ends: what one writes, the other reads."""
    a_to_b: deque[bytes] = deque()
    b_to_a: deque[bytes] = deque()
    return MemoryStream(b_to_a, a_to_b), MemoryStream(a_to_b, b_to_a)
