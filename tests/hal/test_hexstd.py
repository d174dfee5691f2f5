"""HEX-STD codec: ids, payload bytes, padding and malformed frames, CAN2COM serial framing."""

from __future__ import annotations

import pytest

from testbench.hal import hexstd


def test_speed_command_id_matches_the_documented_example() -> None:
    assert hexstd.make_id(hexstd.SpeedSet.FUNC) == 0x01110112
    assert hexstd.split_id(0x01110112) == (0x01, 0x11, 0x01, 0x12)


def test_speed_set_bytes_are_little_endian_int16() -> None:
    arb, payload = hexstd.encode(hexstd.SpeedSet(200, -100, 1500, 0), 0x01110100)
    assert arb == 0x01110112
    assert payload == bytes.fromhex("c8009cffdc050000")


@pytest.mark.parametrize("message_type", list(hexstd.MESSAGES.values()))
def test_every_message_round_trips_at_its_natural_length(
    message_type: type[hexstd.Message],
) -> None:
    message = message_type()
    payload = message.encode()
    assert len(payload) == message_type.payload_length()
    assert hexstd.decode(hexstd.make_id(message_type.FUNC), payload) == message


def test_padded_frames_are_accepted_and_short_frames_rejected() -> None:
    arb = hexstd.make_id(hexstd.Heartbeat.FUNC)
    assert hexstd.decode(arb, b"\x01" + b"\x00" * 7) == hexstd.Heartbeat(1)
    with pytest.raises(hexstd.MalformedFrame, match="needs 8 payload bytes, got 7"):
        hexstd.decode(hexstd.make_id(hexstd.ChassisState.FUNC), b"\x00" * 7)
    with pytest.raises(hexstd.MalformedFrame, match="unknown HEX-STD function 0x77"):
        hexstd.decode(hexstd.make_id(0x77), b"")


def test_state_and_errors_fields() -> None:
    state = hexstd.decode(0x011101B1, bytes([0, 2, 0xFC, 0x00, 0, 0, 1, 0]))
    assert state == hexstd.ChassisState(error=0, mode=2, battery_dv=252, brake=1)
    report = hexstd.ErrorReport(motor=1, flags=hexstd.FLAG_ESTOP | hexstd.FLAG_BATTERY_LOW)
    assert report.names() == ("motor:0x01", "battery_low", "estop")


def test_out_of_range_values_raise_value_error() -> None:
    with pytest.raises(ValueError, match="speed_set"):
        hexstd.SpeedSet(40000, 0, 0, 0).encode()


def test_serial_frame_bytes_and_checksum() -> None:
    frame = hexstd.serial_encode(0x011101B0, b"\x01")
    # 0x55, LEN = 1 + 8, id bytes, payload, 0x01, sum of the previous bytes mod 256
    assert frame == bytes([0x55, 0x09, 0x01, 0x11, 0x01, 0xB0, 0x01, 0x01, 0x23])


def test_deframer_resynchronises_and_counts_drops() -> None:
    good = hexstd.serial_encode(0x01110112, bytes(8))
    bad_checksum = bytearray(good)
    bad_checksum[-1] ^= 0xFF
    stream = b"\x00\x13junk" + bytes(bad_checksum) + good + good[:5]
    deframer = hexstd.SerialDeframer()
    frames = deframer.feed(stream)
    assert frames == [(0x01110112, bytes(8))]
    assert deframer.dropped >= 2
    assert deframer.feed(good[5:]) == [(0x01110112, bytes(8))]
    assert deframer.frames == 2
