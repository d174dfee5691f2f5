"""`testbench emulate-chassis --serial-pty --record FILE` as a subprocess; reading the record."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path

from testbench.hal.framelog import FrameRecord, read_jsonl

TESTBENCH = [sys.executable, "-m", "testbench"]


def default_stop_signals() -> None:
    """A child's preexec_fn: it starts as from a terminal, whatever the test runner ignores."""
    from testbench.hal.stop_path import STOP_SIGNALS

    for s in STOP_SIGNALS:
        signal.signal(s, signal.SIG_DFL)
SPEED_SET = 0x12
STATE_SET = 0x11


def run_chassis(tmp_path: Path, *extra: str) -> Iterator[tuple[str, Path, int]]:
    """Yield (pty path, record file, chassis pid); the chassis is stopped afterwards."""
    record = tmp_path / "frames.jsonl"
    proc = subprocess.Popen(
        [*TESTBENCH, "emulate-chassis", "--serial-pty", "--record", str(record), *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout is not None
        path = proc.stdout.readline().strip()
        assert path.startswith("/dev/"), proc.stderr.read() if proc.stderr else ""
        yield path, record, proc.pid
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            assert proc.wait(timeout=5) == 0
        finally:
            proc.kill()


def received(record: Path) -> list[FrameRecord]:
    """The frames the chassis received (what the host sent), in order."""
    time.sleep(0.2)  # let the chassis read the final frames
    return [f for f in read_jsonl(str(record)) if f.direction == "rx"]


def wait_until_driving(record: Path, timeout_s: float, alive: Callable[[], bool]) -> None:
    """Return once the chassis has received non-zero speed commands; fail after timeout_s or
    when alive() turns False (the host process ended)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        assert alive(), "the driving process ended before it drove"
        if record.exists():
            moving = [
                f
                for f in read_jsonl(str(record))
                if f.direction == "rx" and f.func == SPEED_SET and f.payload != bytes(8)
            ]
            if len(moving) >= 3:
                return
        time.sleep(0.05)
    raise AssertionError(f"no non-zero speed command reached the chassis within {timeout_s} s")


def assert_stopped_with_zero_and_brake(frames: list[FrameRecord]) -> None:
    """The last speed command is zero, and a state set with the brake on follows it (and only
    state sets follow it)."""
    last = max((i for i, f in enumerate(frames) if f.func == SPEED_SET), default=None)
    assert last is not None, "no speed command at all"
    assert frames[last].payload == bytes(8), f"last speed command {frames[last].data}"
    after = frames[last + 1 :]
    assert after, "nothing after the last speed command (no brake / standby)"
    assert all(f.func == STATE_SET for f in after), [hex(f.func) for f in after]
    assert any(f.payload[2] == 1 for f in after), "no brake after the zero"
