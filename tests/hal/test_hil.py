"""The hardware-in-the-loop rig the runner builds: coupling, frame log, determinism."""

from __future__ import annotations

import pytest

from gcvln.types import Twist
from testbench.chassis.plant import IdealPlant
from testbench.errors import BadInputError
from testbench.hal.clock import ManualClock
from testbench.hal.hil import build_hil_base

from .harness import drive_hil


def _drive(kind: str) -> tuple[list[tuple[float, str, int, str]], float]:
    clock = ManualClock()
    plant = IdealPlant()
    applied: list[Twist] = []

    def set_velocity(twist: Twist) -> None:
        applied.append(twist)
        plant.apply(twist)

    rig = build_hil_base(kind, set_velocity, plant.measured, clock)
    drive_hil(rig, clock, plant, Twist(0.0, 0.2, 0.0), 240 * 2)
    rig.close()
    assert applied[-1] == Twist()  # closing reached the simulated base
    frames = [(f.stamp_s, f.direction, f.id, f.data) for f in rig.frames]
    return frames, rig.driver.state().odom.y


@pytest.mark.parametrize("kind", ["can", "serial"])
def test_hil_rig_drives_the_sim_base_deterministically(kind: str) -> None:
    frames_a, y_a = _drive(kind)
    frames_b, y_b = _drive(kind)
    assert frames_a == frames_b and y_a == y_b
    assert y_a == pytest.approx(0.3, abs=0.06)
    tx_funcs = [f[2] & 0xFF for f in frames_a if f[1] == "tx"]
    assert tx_funcs[:2] == [0x03, 0x11]
    speed = [f for f in frames_a if f[1] == "tx" and f[2] & 0xFF == 0x12]
    # 50 Hz stream: frame k goes out on the first physics step at or after t0 + k * 20 ms
    t0 = speed[0][0]
    lateness = [f[0] - (t0 + k * 0.02) for k, f in enumerate(speed[:-2])]
    assert len(speed) >= 80
    assert min(lateness) >= -1e-9 and max(lateness) < 1 / 240
    assert any(f[1] == "rx" and f[2] & 0xFF == 0xB3 for f in frames_a)


def test_unknown_kind_is_bad_input() -> None:
    with pytest.raises(BadInputError):
        build_hil_base("ethernet", lambda t: None, Twist, ManualClock())
