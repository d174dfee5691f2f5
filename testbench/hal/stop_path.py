"""The one stop path of a process that drives: signals, exceptions and exit end in zero + close.

A base driver that moves hardware (the HEX-STD drivers, also against an emulated chassis)
calls STOP_PATH.guard() when it opens and release() when it closes; no command has to remember
anything. While a driver is guarded (or a run listens, see listening()), SIGINT, SIGTERM,
SIGHUP and SIGQUIT are handled here (one the process was started ignoring, as SIGHUP under
nohup, stays ignored), and an atexit hook closes whatever is still open (an exception that
escaped every `finally`, sys.exit()). A signal

- is handed to the run's listener, if there is one (the on-robot loop polls the stop request,
  commands zero and closes its devices itself); a second signal while a base is still open
  raises SignalStop, so a loop stuck in a call can still be broken;
- otherwise raises SignalStop (a KeyboardInterrupt) in the main thread, so the stack unwinds
  through the drivers' close(); the CLI exits 128 + signum (130, 143, 129, 131).

Driver I/O and close() run in critical() sections: a signal arriving inside one is held until
the section ends, so a stop is never cut short and a frame never cut in half. At most one
SignalStop is raised per stop; signals after it are logged and the stop finishes, and the
handlers stay until the process is out (or one more signal after everything was closed).
"""

from __future__ import annotations

import atexit
import contextlib
import logging
import signal
import threading
from collections.abc import Callable, Iterator
from types import FrameType, TracebackType
from typing import Any, Protocol

log = logging.getLogger(__name__)

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT)


def signal_exit_status(signal_name: str) -> int:
    """The shell's status for a process ended by `signal_name`: 128 + signum (SIGTERM: 143)."""
    return 128 + int(signal.Signals[signal_name])


class SignalStop(KeyboardInterrupt):
    """Raised in the main thread by a stop signal, after which the drivers close on the way out.

    A KeyboardInterrupt, so `except Exception` does not swallow it and code that handles Ctrl-C
    handles every stop signal alike."""

    def __init__(self, signum: int) -> None:
        self.signum = signum
        self.signal_name = signal.Signals(signum).name
        self.exit_code = 128 + signum
        super().__init__(self.signal_name)


class Stoppable(Protocol):
    """What the stop path closes: close() commands zero, brakes and releases the device."""

    def close(self) -> None: ...


def _on_main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


class _Critical:
    """`with STOP_PATH.critical():` holds stop signals (main thread) until the block ends."""

    def __init__(self, path: StopPath) -> None:
        self._path = path

    def __enter__(self) -> None:
        if _on_main_thread():
            self._path._depth += 1

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if _on_main_thread():
            self._path._leave_critical(exception_in_flight=exc_type is not None)


class StopPath:
    """Process-wide: the guarded drivers, the signal handlers while any is, the atexit hook."""

    def __init__(self) -> None:
        self._devices: list[Stoppable] = []
        self._listener: Callable[[str], None] | None = None
        self._previous: dict[int, Any] | None = None  # handlers to restore; None: not installed
        self._atexit_registered = False
        self._exiting = False
        self._depth = 0  # nesting of critical sections on the main thread
        self._critical = _Critical(self)
        self._reset()

    def _reset(self) -> None:
        self._signum: int | None = None  # the first signal of this stop: it sets the exit code
        self._held: int | None = None  # arrived inside a critical section, not acted on yet
        self._notified = False  # the listener was told
        self._raised = False  # SignalStop was raised (and may still be on its way up)

    def _idle(self) -> bool:
        return not self._devices and self._listener is None

    def _begin(self) -> None:
        """A device or a listener arrives; after an idle spell, a new stop starts from scratch."""
        if self._idle():
            held = self._held
            self._reset()
            self._held = held
        self._install()

    # --- what drivers and runs call ----------------------------------------------------------

    def guard(self, device: Stoppable) -> None:
        """Stop `device` on every way out of the process, until release(device)."""
        self._begin()
        if not any(d is device for d in self._devices):
            self._devices.append(device)
        if not self._atexit_registered:
            atexit.register(self._at_exit)
            self._atexit_registered = True

    def release(self, device: Stoppable) -> None:
        """`device` is closed: no longer stop it (the handlers go once nothing needs them)."""
        self._devices = [d for d in self._devices if d is not device]
        self._restore_if_idle()

    @property
    def guarded(self) -> tuple[Stoppable, ...]:
        return tuple(self._devices)

    @contextlib.contextmanager
    def listening(self, on_signal: Callable[[str], None]) -> Iterator[None]:
        """Within the block the first stop signal calls on_signal(name) instead of raising."""
        self._begin()
        previous = self._listener
        self._listener = on_signal
        try:
            yield
        finally:
            self._listener = previous
            self._restore_if_idle()

    def critical(self) -> _Critical:
        """A section a stop signal must not interrupt (driver I/O, zero + brake + close)."""
        return self._critical

    def stop_all(self) -> None:
        """Close every guarded device (last opened first); each even if another fails."""
        for device in reversed(self._devices):
            try:
                device.close()
            except Exception as exc:  # the others must still be stopped
                log.warning("could not stop %s: %s", type(device).__name__, exc)
            self.release(device)

    # --- signals -----------------------------------------------------------------------------

    def _install(self) -> None:
        if self._previous is not None:
            return
        if not _on_main_thread():
            log.debug("not on the main thread: stop signals are not handled here")
            return
        self._previous = {}
        for s in STOP_SIGNALS:
            if signal.getsignal(s) is signal.SIG_IGN:
                continue  # started ignoring it (nohup, a background job's SIGINT): keep that
            self._previous[s] = signal.signal(s, self._on_signal)

    def _restore_if_idle(self) -> None:
        if not self._idle() or self._previous is None:
            return
        if self._raised:
            return  # SignalStop is on its way out: a later signal must not kill the process
        if not _on_main_thread():
            return  # harmless: the handlers stay until the main thread releases
        for s, old in self._previous.items():
            signal.signal(s, old if old is not None else signal.SIG_DFL)
        self._previous = None

    def _on_signal(self, signum: int, frame: FrameType | None) -> None:
        if self._signum is None:
            self._signum = signum
        if self._depth > 0:
            self._held = signum
            log.warning("%s received while stopping: finishing first", signal.Signals(signum).name)
            return
        self._act(signum)

    def _leave_critical(self, exception_in_flight: bool) -> None:
        self._depth -= 1
        if self._depth == 0 and self._held is not None and not exception_in_flight:
            signum, self._held = self._held, None
            self._act(signum)

    def _act(self, signum: int) -> None:
        name = signal.Signals(signum).name
        if self._listener is not None and not self._notified:
            self._notified = True
            log.warning("%s received: stopping the robot", name)
            self._listener(name)
            return
        if self._raised or self._exiting or (self._notified and not self._devices):
            log.warning("%s received: already stopping", name)
            if self._raised and self._idle() and not self._exiting:
                # Everything is closed and the stop was caught somewhere: hand signals back.
                self._raised = False
                self._restore_if_idle()
            return
        self._raised = True
        first = self._signum if self._signum is not None else signum
        log.warning("%s received: commanding zero and closing the base", name)
        raise SignalStop(first)

    def _at_exit(self) -> None:
        self._exiting = True
        if self._devices:
            log.warning("exiting with the base still open: commanding zero and closing it")
            self.stop_all()
        if self._signum is not None and _on_main_thread():
            # Ending because of a stop signal: one more must not change how the process ends
            # (the interpreter puts its own handlers back to the default on the way out).
            for s in STOP_SIGNALS:
                signal.signal(s, signal.SIG_IGN)


STOP_PATH = StopPath()

__all__ = ["STOP_PATH", "STOP_SIGNALS", "SignalStop", "StopPath", "Stoppable", "signal_exit_status"]
