"""HEX-STD codec: every frame of the Hexmove chassis protocol, on CAN and in CAN2COM serial framing.

Payloads are little-endian. Frames are encoded at their natural payload length; decoding accepts
longer (padded) payloads and ignores the padding, and rejects shorter ones as malformed. The
serial deframer resynchronises on the 0x55 start byte and counts every frame it drops.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, fields
from typing import ClassVar

from testbench.hal.constants import CLASS_CHASSIS, DEVICE_NUM, TYPE_TRIGGER_A

ID_MASK_29 = 0x1FFFFFFF
DEVICE_MASK = 0xFFFFFF00


class MalformedFrame(ValueError):
    """A frame that cannot be decoded (too short, unknown function, bad serial framing)."""


def make_id(
    func: int, cls: int = CLASS_CHASSIS, type_code: int = TYPE_TRIGGER_A, num: int = DEVICE_NUM
) -> int:
    """The 29-bit CAN ID of function `func` on device (cls, type_code, num)."""
    return ((cls & 0xFF) << 24) | ((type_code & 0xFF) << 16) | ((num & 0xFF) << 8) | (func & 0xFF)


def split_id(arbitration_id: int) -> tuple[int, int, int, int]:
    """(class, type, num, func) of a 29-bit ID."""
    return (
        (arbitration_id >> 24) & 0xFF,
        (arbitration_id >> 16) & 0xFF,
        (arbitration_id >> 8) & 0xFF,
        arbitration_id & 0xFF,
    )


@dataclass(frozen=True)
class Message:
    """Base of the HEX-STD messages; subclasses give FUNC, the struct FORMAT and their fields."""

    FUNC: ClassVar[int] = -1
    FORMAT: ClassVar[str] = "<"
    NAME: ClassVar[str] = "message"
    FROM_HOST: ClassVar[bool] = True

    def values(self) -> tuple[int, ...]:
        return tuple(getattr(self, f.name) for f in fields(self))

    def encode(self) -> bytes:
        """The payload at its natural length."""
        try:
            return struct.pack(self.FORMAT, *self.values())
        except struct.error as exc:
            raise ValueError(f"{self.NAME}: value out of range: {self.values()} ({exc})") from exc

    @classmethod
    def payload_length(cls) -> int:
        return struct.calcsize(cls.FORMAT)

    @classmethod
    def decode(cls, payload: bytes) -> Message:
        n = cls.payload_length()
        if len(payload) < n:
            raise MalformedFrame(
                f"{cls.NAME} (0x{cls.FUNC:02X}) needs {n} payload bytes, got {len(payload)}"
            )
        return cls(*struct.unpack(cls.FORMAT, bytes(payload[:n])))


# --- host to chassis ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Reset(Message):
    FUNC: ClassVar[int] = 0x01
    FORMAT: ClassVar[str] = "<BBB"
    NAME: ClassVar[str] = "reset"
    cls: int = CLASS_CHASSIS
    type_code: int = TYPE_TRIGGER_A
    num: int = DEVICE_NUM


@dataclass(frozen=True)
class VersionQuery(Message):
    FUNC: ClassVar[int] = 0x02
    FORMAT: ClassVar[str] = "<"
    NAME: ClassVar[str] = "version_query"


@dataclass(frozen=True)
class Enable(Message):
    FUNC: ClassVar[int] = 0x03
    FORMAT: ClassVar[str] = "<BBBB"
    NAME: ClassVar[str] = "enable"
    cls: int = CLASS_CHASSIS
    type_code: int = TYPE_TRIGGER_A
    num: int = DEVICE_NUM
    enable: int = 1


CLEAR_MAGIC = 0xCC


@dataclass(frozen=True)
class ClearErrors(Message):
    FUNC: ClassVar[int] = 0x04
    FORMAT: ClassVar[str] = "<B"
    NAME: ClassVar[str] = "clear_errors"
    magic: int = CLEAR_MAGIC


@dataclass(frozen=True)
class ClearOdometry(Message):
    FUNC: ClassVar[int] = 0x05
    FORMAT: ClassVar[str] = "<B"
    NAME: ClassVar[str] = "clear_odometry"
    magic: int = CLEAR_MAGIC


@dataclass(frozen=True)
class StateSet(Message):
    FUNC: ClassVar[int] = 0x11
    FORMAT: ClassVar[str] = "<BBBB"
    NAME: ClassVar[str] = "state_set"
    mode: int = 0
    beep: int = 0
    brake: int = 0
    special: int = 0


@dataclass(frozen=True)
class SpeedSet(Message):
    """Commanded body twist: vx, vy in mm/s, wz in mrad/s, steer in mrad (Ackermann only)."""

    FUNC: ClassVar[int] = 0x12
    FORMAT: ClassVar[str] = "<hhhh"
    NAME: ClassVar[str] = "speed_set"
    vx_mm_s: int = 0
    vy_mm_s: int = 0
    wz_mrad_s: int = 0
    steer_mrad: int = 0


# --- chassis to host ---------------------------------------------------------------------------


@dataclass(frozen=True)
class VersionReply(Message):
    FUNC: ClassVar[int] = 0xA2
    FORMAT: ClassVar[str] = "<II"
    NAME: ClassVar[str] = "version_reply"
    FROM_HOST: ClassVar[bool] = False
    hardware: int = 0
    software: int = 0


@dataclass(frozen=True)
class Heartbeat(Message):
    FUNC: ClassVar[int] = 0xB0
    FORMAT: ClassVar[str] = "<B"
    NAME: ClassVar[str] = "heartbeat"
    FROM_HOST: ClassVar[bool] = False
    enabled: int = 0


@dataclass(frozen=True)
class ChassisState(Message):
    """Chassis state: battery in 0.1 V units."""

    FUNC: ClassVar[int] = 0xB1
    FORMAT: ClassVar[str] = "<BBHBBBB"
    NAME: ClassVar[str] = "state"
    FROM_HOST: ClassVar[bool] = False
    error: int = 0
    mode: int = 0
    battery_dv: int = 0
    beep: int = 0
    remote_lost: int = 0
    brake: int = 0
    special: int = 0


@dataclass(frozen=True)
class SpeedFeedback(Message):
    """Measured body twist, same units as SpeedSet."""

    FUNC: ClassVar[int] = 0xB2
    FORMAT: ClassVar[str] = "<hhhh"
    NAME: ClassVar[str] = "speed"
    FROM_HOST: ClassVar[bool] = False
    vx_mm_s: int = 0
    vy_mm_s: int = 0
    wz_mrad_s: int = 0
    steer_mrad: int = 0


@dataclass(frozen=True)
class Odometry(Message):
    """Cumulative wheel distances dl, dr in mm."""

    FUNC: ClassVar[int] = 0xB3
    FORMAT: ClassVar[str] = "<ii"
    NAME: ClassVar[str] = "odometry"
    FROM_HOST: ClassVar[bool] = False
    dl_mm: int = 0
    dr_mm: int = 0


@dataclass(frozen=True)
class Odometry2(Message):
    """Cumulative third-wheel distance dl2 in mm (second i32 unused on TRIGGER-A)."""

    FUNC: ClassVar[int] = 0xB4
    FORMAT: ClassVar[str] = "<ii"
    NAME: ClassVar[str] = "odometry2"
    FROM_HOST: ClassVar[bool] = False
    dl2_mm: int = 0
    unused: int = 0


# Error flag bits of ErrorReport.flags; bit 4 is this project's emulator extension.
FLAG_BATTERY_LOW = 0x01
FLAG_BATTERY_CRITICAL = 0x02
FLAG_BUMP = 0x04
FLAG_ESTOP = 0x08
FLAG_HOST_LOST = 0x10
FLAG_NAMES = {
    FLAG_BATTERY_LOW: "battery_low",
    FLAG_BATTERY_CRITICAL: "battery_critical",
    FLAG_BUMP: "bump",
    FLAG_ESTOP: "estop",
    FLAG_HOST_LOST: "host_lost",
}


@dataclass(frozen=True)
class ErrorReport(Message):
    FUNC: ClassVar[int] = 0xBA
    FORMAT: ClassVar[str] = "<BBBBB"
    NAME: ClassVar[str] = "errors"
    FROM_HOST: ClassVar[bool] = False
    motor: int = 0
    driver: int = 0
    driver_offline: int = 0
    flags: int = 0
    power: int = 0

    def names(self) -> tuple[str, ...]:
        """Active errors by name, e.g. ('motor:0x01', 'estop')."""
        out = [
            f"{name}:0x{value:02X}"
            for name, value in (
                ("motor", self.motor),
                ("driver", self.driver),
                ("driver_offline", self.driver_offline),
                ("power", self.power),
            )
            if value
        ]
        out += [name for bit, name in FLAG_NAMES.items() if self.flags & bit]
        unknown = self.flags & ~sum(FLAG_NAMES)
        if unknown:
            out.append(f"flags:0x{unknown:02X}")
        return tuple(out)


MESSAGES: dict[int, type[Message]] = {
    m.FUNC: m
    for m in (
        Reset,
        VersionQuery,
        Enable,
        ClearErrors,
        ClearOdometry,
        StateSet,
        SpeedSet,
        VersionReply,
        Heartbeat,
        ChassisState,
        SpeedFeedback,
        Odometry,
        Odometry2,
        ErrorReport,
    )
}


def decode(arbitration_id: int, payload: bytes) -> Message:
    """Decode one frame by its function code; raises MalformedFrame."""
    func = arbitration_id & 0xFF
    message_type = MESSAGES.get(func)
    if message_type is None:
        raise MalformedFrame(f"unknown HEX-STD function 0x{func:02X} (id 0x{arbitration_id:08X})")
    return message_type.decode(payload)


def encode(message: Message, device_id: int) -> tuple[int, bytes]:
    """(arbitration id, payload) of `message` for the device whose ID base is `device_id`."""
    return (device_id & DEVICE_MASK) | message.FUNC, message.encode()


# --- CAN2COM serial framing --------------------------------------------------------------------

SERIAL_START = 0x55
SERIAL_END = 0x01
SERIAL_OVERHEAD = 8  # start, len, 4 id bytes, end, checksum
SERIAL_MAX_PAYLOAD = 64


def checksum(data: bytes) -> int:
    return sum(data) & 0xFF


def serial_encode(arbitration_id: int, payload: bytes) -> bytes:
    """0x55, LEN, class, type, num, func, payload..., 0x01, checksum (LEN = payload + 8)."""
    if len(payload) > SERIAL_MAX_PAYLOAD:
        raise ValueError(f"serial payload of {len(payload)} bytes exceeds {SERIAL_MAX_PAYLOAD}")
    body = bytes(
        [SERIAL_START, len(payload) + SERIAL_OVERHEAD, *split_id(arbitration_id), *payload]
    )
    body += bytes([SERIAL_END])
    return body + bytes([checksum(body)])


class SerialDeframer:
    """Splits a serial byte stream into (arbitration id, payload) frames.

    Bytes before a start byte, impossible lengths, a wrong end byte or checksum each drop what
    cannot be a frame (counted in `dropped`) and the search resumes one byte later.
    """

    def __init__(self) -> None:
        self._buffer = bytearray()
        self.dropped = 0
        self.frames = 0

    def feed(self, data: bytes) -> list[tuple[int, bytes]]:
        self._buffer += data
        out: list[tuple[int, bytes]] = []
        buf = self._buffer
        while buf:
            start = buf.find(SERIAL_START)
            if start < 0:
                self.dropped += 1 if buf else 0
                buf.clear()
                break
            if start > 0:
                self.dropped += 1
                del buf[:start]
            if len(buf) < 2:
                break
            length = buf[1]
            if length < SERIAL_OVERHEAD or length > SERIAL_OVERHEAD + SERIAL_MAX_PAYLOAD:
                self.dropped += 1
                del buf[:1]
                continue
            if len(buf) < length:
                break
            frame = bytes(buf[:length])
            if frame[-2] != SERIAL_END or checksum(frame[:-1]) != frame[-1]:
                self.dropped += 1
                del buf[:1]
                continue
            del buf[:length]
            cls, type_code, num, func = frame[2:6]
            out.append((make_id(func, cls, type_code, num), frame[6:-2]))
            self.frames += 1
        return out
