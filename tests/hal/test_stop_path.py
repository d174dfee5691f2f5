"""The process's stop path: signals raise SignalStop or reach a listener, critical sections hold
them, a second signal does not cut a stop short, exit closes what is open; `testbench jog` ends
with zero + brake on every stop signal (a subprocess against the pty chassis)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from testbench.hal.stop_path import (
    STOP_PATH,
    STOP_SIGNALS,
    SignalStop,
    StopPath,
    signal_exit_status,
)
from tests.conftest import REPO_ROOT
from tests.hal.pty_chassis import (
    TESTBENCH,
    assert_stopped_with_zero_and_brake,
    default_stop_signals,
    received,
    run_chassis,
    wait_until_driving,
)

SPEED_0_3 = bytes.fromhex("2c01000000000000")  # speed set vx = 300 mm/s


class Device:
    """A guarded device whose close() is a critical section, like BaseDriver.close()."""

    def __init__(self, path: StopPath, during_close: Callable[[], None] | None = None) -> None:
        self.path = path
        self.during_close = during_close
        self.events: list[str] = []

    def close(self) -> None:
        with self.path.critical():
            self.events.append("zero")
            if self.during_close is not None:
                self.during_close()
            _let_handlers_run()
            self.events.append("brake")
            self.path.release(self)


class FailingDevice(Device):
    def close(self) -> None:
        self.events.append("failed")
        raise OSError("gone")


def _let_handlers_run() -> None:
    """Python runs a signal handler at the next bytecode; give it a few."""
    for _ in range(100):
        time.sleep(0.0005)


def _kill_self(signum: int) -> None:
    os.kill(os.getpid(), signum)
    _let_handlers_run()


@pytest.fixture
def path() -> Iterator[StopPath]:
    before = {s: signal.getsignal(s) for s in STOP_SIGNALS}
    stop_path = StopPath()
    yield stop_path
    for device in list(stop_path.guarded):
        stop_path.release(device)
    for s, handler in before.items():
        signal.signal(s, handler)


def test_exit_statuses_are_128_plus_signum() -> None:
    assert [signal_exit_status(n) for n in ("SIGINT", "SIGTERM", "SIGHUP", "SIGQUIT")] == [
        130,
        143,
        129,
        131,
    ]


def test_guard_handles_every_stop_signal_and_release_restores(path: StopPath) -> None:
    before = {s: signal.getsignal(s) for s in STOP_SIGNALS}
    device = Device(path)
    path.guard(device)
    for s in STOP_SIGNALS:
        assert signal.getsignal(s) != before[s], signal.Signals(s).name
    path.release(device)
    assert {s: signal.getsignal(s) for s in STOP_SIGNALS} == before


def test_a_signal_the_process_ignores_stays_ignored(path: StopPath) -> None:
    signal.signal(signal.SIGHUP, signal.SIG_IGN)  # as under nohup
    device = Device(path)
    path.guard(device)
    assert signal.getsignal(signal.SIGHUP) is signal.SIG_IGN
    assert signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL
    path.release(device)
    assert signal.getsignal(signal.SIGHUP) is signal.SIG_IGN


@pytest.mark.parametrize("signum", STOP_SIGNALS, ids=lambda s: signal.Signals(s).name)
def test_a_signal_raises_signal_stop_with_its_exit_status(path: StopPath, signum: int) -> None:
    device = Device(path)
    path.guard(device)
    with pytest.raises(SignalStop) as raised:
        _kill_self(signum)
    assert raised.value.exit_code == 128 + signum
    assert raised.value.signal_name == signal.Signals(signum).name
    assert isinstance(raised.value, KeyboardInterrupt)  # `except Exception` does not eat it


def test_a_signal_inside_a_critical_section_waits_for_its_end(path: StopPath) -> None:
    device = Device(path, during_close=lambda: os.kill(os.getpid(), signal.SIGTERM))
    path.guard(device)
    with pytest.raises(SignalStop) as raised:
        device.close()
    assert device.events == ["zero", "brake"]  # the close finished, then the stop was raised
    assert raised.value.exit_code == 143


def test_a_second_signal_does_not_cut_the_stop_short(path: StopPath) -> None:
    device = Device(path, during_close=lambda: os.kill(os.getpid(), signal.SIGINT))
    path.guard(device)
    with pytest.raises(SignalStop) as raised:
        _kill_self(signal.SIGTERM)
    _kill_self(signal.SIGHUP)  # while unwinding towards close(): logged, not raised
    device.close()  # a SIGINT arrives in the middle of it
    assert device.events == ["zero", "brake"]
    assert raised.value.exit_code == 143  # the first signal decides the exit status


def test_a_listener_gets_the_first_signal_and_a_second_raises(path: StopPath) -> None:
    heard: list[str] = []
    device = Device(path)
    with path.listening(heard.append):
        path.guard(device)
        _kill_self(signal.SIGHUP)
        assert heard == ["SIGHUP"]
        with pytest.raises(SignalStop) as raised:
            _kill_self(signal.SIGINT)  # a loop stuck in a call can still be broken
        assert raised.value.exit_code == 129
        device.close()
    assert device.events == ["zero", "brake"]


def test_stop_all_closes_every_device_even_if_one_fails(path: StopPath) -> None:
    first, failing, last = Device(path), FailingDevice(path), Device(path)
    for device in (first, failing, last):
        path.guard(device)
    path.stop_all()
    assert first.events == last.events == ["zero", "brake"] and failing.events == ["failed"]
    assert path.guarded == ()


ESCAPING = textwrap.dedent(
    """
    import atexit, sys
    from gcvln.types import Twist
    from testbench.chassis.plant import IdealPlant
    from testbench.hal.clock import ManualClock
    from testbench.hal.hil import build_hil_base

    clock, plant, rigs = ManualClock(), IdealPlant(), []

    def report():  # registered first, so it runs after the stop path's exit hook
        chassis = rigs[0].chassis
        chassis.tick()
        print(f"vx {chassis.commanded_twist.vx:.3f} mode {chassis.mode} brake {int(chassis.brake)}"
              f" open {rigs[0].driver.is_open}", flush=True)

    atexit.register(report)
    rigs.append(build_hil_base("serial", plant.apply, plant.measured, clock))
    rig = rigs[0]
    for i in range(480):  # 2 s at 240 Hz, commanding 0.3 m/s at 20 Hz
        if i % 12 == 0 and rig.driver.ready:
            rig.driver.send(Twist(0.3, 0.0, 0.0))
        clock.advance(1 / 240)
        plant.step(1 / 240)
        rig.tick()
    print(f"driving {rig.chassis.commanded_twist.vx:.3f}", flush=True)
    if sys.argv[1] == "exception":
        raise RuntimeError("a bug with no finally around the driver")
    sys.exit(5)
    """
)


@pytest.mark.parametrize(("how", "status"), [("exception", 1), ("exit", 5)])
def test_leaving_the_interpreter_with_the_base_open_stops_it(how: str, status: int) -> None:
    result = subprocess.run(
        [sys.executable, "-c", ESCAPING, how],
        cwd=REPO_ROOT,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert result.returncode == status, result.stderr
    assert "driving 0.300" in result.stdout
    assert "vx 0.000 mode 0 brake 1 open False" in result.stdout, result.stdout + result.stderr
    assert "exiting with the base still open" in result.stderr


@pytest.mark.parametrize("kind", ["serial", "can"])
def test_a_stop_signal_during_a_simulated_run_closes_the_hil_base(kind: str) -> None:
    from testbench.runner.episode.run import RunConfig, run_episode
    from testbench.scenario import load_scenario

    scenario = load_scenario(REPO_ROOT / "scenarios" / "hall.yaml", ["agent.kind=reference"])
    bases: list[Any] = []

    def keep_base(ctx: Any, sim: Any, base: Any, agent: Any) -> None:
        bases.append(base)

    def kill_at_1_s(progress: Any) -> None:
        if progress.sim_time_s >= 1.0:
            os.kill(os.getpid(), signal.SIGTERM)

    with pytest.raises(SignalStop) as raised:
        run_episode(scenario, RunConfig(base=kind), kill_at_1_s, keep_base)
    assert raised.value.exit_code == 143
    rig = bases[0].rig
    assert not rig.driver.is_open and rig.driver not in STOP_PATH.guarded
    sent = [f for f in rig.frames if f.direction == "tx"]
    assert any(f.func == 0x12 and f.payload != bytes(8) for f in sent)  # it was driving
    assert_stopped_with_zero_and_brake(sent)
    assert rig.chassis.brake and rig.chassis.commanded_twist.is_zero()


# --- testbench jog, killed while it drives ---------------------------------------------------


@pytest.fixture
def chassis(tmp_path: Path) -> Iterator[tuple[str, Path, int]]:
    yield from run_chassis(tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize(
    "signals",
    [
        (signal.SIGTERM,),
        (signal.SIGINT,),
        (signal.SIGHUP,),
        (signal.SIGQUIT,),
        (signal.SIGTERM, signal.SIGINT),  # a second one right behind the first
    ],
    ids=lambda ss: "+".join(signal.Signals(s).name for s in ss),
)
def test_a_stop_signal_during_jog_ends_with_zero_and_brake(
    chassis: tuple[str, Path, int], signals: tuple[int, ...]
) -> None:
    port, record, _ = chassis
    args = ["--base", "serial", "--port", port, "--vx", "0.3", "--duration-s", "30"]
    proc = subprocess.Popen(
        [*TESTBENCH, "jog", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=default_stop_signals,
    )
    try:
        wait_until_driving(record, 20.0, lambda: proc.poll() is None)
        for signum in signals:
            proc.send_signal(signum)
        _, err = proc.communicate(timeout=10)
    finally:
        proc.kill()
    # Signals pending together are handled in signal-number order: either may count as first.
    statuses = {128 + s: signal.Signals(s).name for s in signals}
    assert proc.returncode in statuses, err
    assert f"interrupted by {statuses[proc.returncode]}" in err and "Traceback" not in err
    frames = received(record)
    assert any(f.payload == SPEED_0_3 for f in frames if f.func == 0x12)
    assert_stopped_with_zero_and_brake(frames)
