"""The DBC file and the codec describe the same frames (cantools cross-check)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from testbench.hal import hexstd

cantools = pytest.importorskip("cantools")
DBC_PATH = Path(hexstd.__file__).with_name("hexstd.dbc")

DBC_NAMES = {
    hexstd.Reset: "RESET",
    hexstd.VersionQuery: "VERSION_QUERY",
    hexstd.Enable: "ENABLE",
    hexstd.ClearErrors: "CLEAR_ERRORS",
    hexstd.ClearOdometry: "CLEAR_ODOMETRY",
    hexstd.StateSet: "STATE_SET",
    hexstd.SpeedSet: "SPEED_SET",
    hexstd.VersionReply: "VERSION_REPLY",
    hexstd.Heartbeat: "HEARTBEAT",
    hexstd.ChassisState: "STATE",
    hexstd.SpeedFeedback: "SPEED",
    hexstd.Odometry: "ODOMETRY",
    hexstd.Odometry2: "ODOMETRY2",
    hexstd.ErrorReport: "ERRORS",
}


@pytest.fixture(scope="module")
def db():
    return cantools.database.load_file(str(DBC_PATH))


def test_dbc_lists_every_codec_message(db) -> None:
    assert set(DBC_NAMES) == set(hexstd.MESSAGES.values())
    assert len(db.messages) == len(DBC_NAMES)


@pytest.mark.parametrize("message_type", list(DBC_NAMES))
def test_dbc_and_codec_agree_on_id_length_and_bytes(db, message_type) -> None:
    spec = db.get_message_by_name(DBC_NAMES[message_type])
    assert spec.is_extended_frame
    assert spec.frame_id == hexstd.make_id(message_type.FUNC)
    assert spec.length == message_type.payload_length()
    rng = np.random.default_rng(message_type.FUNC)
    fmt = message_type.FORMAT[1:]
    for _ in range(25):
        values = []
        for code in fmt:
            bits = {"B": 8, "H": 16, "h": 16, "I": 32, "i": 32}[code]
            signed = code.islower()
            lo, hi = (-(2 ** (bits - 1)), 2 ** (bits - 1)) if signed else (0, 2**bits)
            values.append(int(rng.integers(lo, hi)))
        message = message_type(*values)
        payload = message.encode()
        decoded = spec.decode(payload, scaling=False)
        assert spec.encode(decoded, scaling=False) == payload
        assert hexstd.decode(spec.frame_id, spec.encode(decoded, scaling=False)) == message


def test_dbc_scaling_gives_si_units(db) -> None:
    payload = hexstd.SpeedSet(200, -50, 300, 0).encode()
    physical = db.get_message_by_name("SPEED_SET").decode(payload)
    assert physical["vx"] == pytest.approx(0.2)
    assert physical["vy"] == pytest.approx(-0.05)
    assert physical["wz"] == pytest.approx(0.3)
    state = db.get_message_by_name("STATE").decode(hexstd.ChassisState(battery_dv=252).encode())
    assert state["battery"] == pytest.approx(25.2)
    errors = db.get_message_by_name("ERRORS").decode(
        hexstd.ErrorReport(flags=hexstd.FLAG_ESTOP).encode()
    )
    assert errors["estop"] == 1 and errors["bump"] == 0
