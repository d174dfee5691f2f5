"""`testbench jog`, `emulate-chassis` and `hal list` as a user runs them (subprocesses, a pty)."""

from __future__ import annotations

import importlib.util
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from testbench.chassis.links import open_pty
from tests.hal.pty_chassis import TESTBENCH, run_chassis
from tests.hal.pty_chassis import received as _received

pytestmark = pytest.mark.slow


@pytest.fixture
def chassis(tmp_path: Path) -> Iterator[tuple[str, Path, int]]:
    yield from run_chassis(tmp_path, "--silence-on-sigusr1")


def _jog(*args: str, timeout_s: float = 20.0) -> tuple[subprocess.CompletedProcess[str], float]:
    """Run jog; also return the seconds from its 'connecting' line (driver open) to its exit."""
    # unbuffered bytes: readline() then takes exactly one line, and communicate() the rest
    proc = subprocess.Popen(
        [*TESTBENCH, "jog", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, bufsize=0
    )
    assert proc.stderr is not None
    first = proc.stderr.readline()
    opened_at = time.monotonic()
    out, err = proc.communicate(timeout=timeout_s)
    elapsed_s = time.monotonic() - opened_at
    completed = subprocess.CompletedProcess(
        proc.args, proc.returncode, out.decode(), (first + err).decode()
    )
    return completed, elapsed_s


def _start_jog(port: str, vx_m_s: str) -> subprocess.Popen[str]:
    """Start jog on the serial `port` at `vx_m_s` for 20 s (the test ends it earlier)."""
    args = ["--base", "serial", "--port", port, "--vx", vx_m_s, "--duration-s", "20"]
    return subprocess.Popen(
        [*TESTBENCH, "jog", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )


def test_jog_drives_the_chassis_and_ends_with_zero(chassis: tuple[str, Path, int]) -> None:
    port, record, _ = chassis
    result, _ = _jog("--base", "serial", "--port", port, "--vx", "0.2", "--duration-s", "2")
    assert result.returncode == 0, result.stderr
    lines = [ln for ln in result.stdout.splitlines() if ln.startswith("t=")]
    assert len(lines) >= 3 and "battery 25.2 V" in lines[-1] and "errors none" in lines[-1]
    assert "over serial: enabled, external command mode" in result.stdout
    assert "CAN" not in result.stdout and "mode can" not in result.stdout
    final = result.stdout.splitlines()[-1]
    assert final.startswith("stopped: ") and "speed vx=+0.000 vy=+0.000" in final
    assert "STALE" not in result.stdout
    frames = _received(record)
    assert [f.func for f in frames[:2]] == [0x03, 0x11]  # enable, then state set (mode 2)
    assert frames[1].payload[0] == 2
    speed = [f for f in frames if f.func == 0x12]
    at_200 = [f for f in speed if f.payload == bytes.fromhex("c800000000000000")]
    assert len(at_200) >= 30
    assert speed[-1].payload == bytes(8)
    after_last_speed = frames[frames.index(speed[-1]) + 1 :]
    assert all(f.func == 0x11 for f in after_last_speed)  # only brake / standby may follow


def test_jog_exits_3_soon_after_the_chassis_goes_silent(chassis: tuple[str, Path, int]) -> None:
    port, record, chassis_pid = chassis
    proc = _start_jog(port, "0.2")
    assert proc.stdout is not None
    assert proc.stdout.readline().startswith("connected")
    time.sleep(0.5)
    os.kill(chassis_pid, signal.SIGUSR1)  # the chassis stops sending (heartbeats included)
    silent_at = time.monotonic()
    assert proc.stderr is not None
    err = ""
    while "stopped answering" not in err and proc.poll() is None:
        err += proc.stderr.readline()
    reported_after_s = time.monotonic() - silent_at
    err += proc.communicate(timeout=10)[1]
    assert proc.returncode == 3, err
    assert "stopped answering" in err
    # heartbeat timeout 1.5 s after the last heartbeat (<= 0.1 s before the silence)
    assert reported_after_s < 2.0
    frames = _received(record)
    speed = [f for f in frames if f.func == 0x12]
    assert speed[-1].payload == bytes(8)
    assert any(f.func == 0x11 and f.payload[2] == 1 for f in frames)  # brake


def test_jog_marks_feedback_stale_once_the_base_is_silent(
    chassis: tuple[str, Path, int],
) -> None:
    port, _, chassis_pid = chassis
    proc = _start_jog(port, "0.2")
    assert proc.stdout is not None
    assert proc.stdout.readline().startswith("connected")
    time.sleep(0.8)
    os.kill(chassis_pid, signal.SIGUSR1)
    out, _ = proc.communicate(timeout=10)
    status = [ln for ln in out.splitlines() if ln.startswith("t=")]
    assert "STALE" not in status[0]  # the first line, before the silence
    assert "[STALE: no feedback from the base" in status[-1]


def test_the_clamp_is_said_before_anything_is_driven() -> None:
    result, _ = _jog(
        "--base", "serial", "--port", "/dev/ttyUSB-none", "--vx", "5", "--duration-s", "1"
    )
    lines = result.stderr.splitlines()
    assert lines[0] == "clamped to the robot's limits: vx=+0.800 vy=+0.000 m/s wz=+0.000 rad/s"
    assert any(line.startswith("connecting to the serial base") for line in lines[1:])


def test_a_missing_serial_port_is_bad_input() -> None:
    result, _ = _jog("--base", "serial", "--port", "/dev/ttyUSB-none", "--duration-s", "1")
    assert result.returncode == 2
    assert "cannot open serial port /dev/ttyUSB-none" in result.stderr


def test_jog_exits_3_within_2_s_when_nothing_answers() -> None:
    link = open_pty()
    try:
        result, elapsed_s = _jog("--base", "serial", "--port", link.path, "--duration-s", "1")
    finally:
        link.close()
    assert result.returncode == 3
    assert "did not answer within 2.0 s" in result.stderr
    assert 2.0 <= elapsed_s < 4.0  # 2 s on the driver's clock, plus process exit under load


def test_ctrl_c_during_jog_commands_zero(chassis: tuple[str, Path, int]) -> None:
    port, record, _ = chassis
    proc = _start_jog(port, "0.3")
    assert proc.stdout is not None
    assert proc.stdout.readline().startswith("connected")
    time.sleep(0.6)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=5)
    assert proc.returncode == 130 and "interrupted" in err
    speed = [f for f in _received(record) if f.func == 0x12]
    assert any(f.payload == bytes.fromhex("2c01000000000000") for f in speed)  # 0.3 m/s
    assert speed[-1].payload == bytes(8)


def test_jog_bad_input_exits_2() -> None:
    result, _ = _jog("--base", "serial", "--duration-s", "1")
    assert result.returncode == 2 and "--port" in result.stderr


def test_hal_list_names_every_backend_and_its_extra() -> None:
    result = subprocess.run([*TESTBENCH, "hal", "list"], capture_output=True, text=True, timeout=30)
    assert result.returncode == 0
    rows = {tuple(line.split()[:3]) for line in result.stdout.splitlines()[1:]}
    assert ("base", "can", "yes") in rows and ("base", "serial", "yes") in rows
    assert any(r[:2] == ("camera", "orbbec") for r in rows)
    # an on-robot run needs a detector: both kinds are listed with whether they work here
    assert ("detector", "http", "yes") in rows  # standard library only
    torch_here = importlib.util.find_spec("torch") is not None
    assert ("detector", "torchscript", "yes" if torch_here else "no") in rows
    if "pyorbbecsdk" not in sys.modules and os.environ.get("TESTBENCH_HARDWARE") != "1":
        assert "gcvln-testbench[orbbec]" in result.stdout or ("camera", "orbbec", "yes") in rows
