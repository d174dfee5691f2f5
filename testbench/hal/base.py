"""The abstract base driver: what every base backend (sim, can, serial, ...) provides.

Safety that every backend needs lives here, not in each driver: clamping to the robot's
limits, the command watchdog (a command older than command_timeout_s becomes zero), the
heartbeat watchdog (no heartbeat for heartbeat_timeout_s, or none at all within
discovery_timeout_s of opening: zero + brake, then DriverError), device faults reported by
the backend (zero + brake, then DriverError), a latched e-stop, and zero on close (so a
`with` block also stops the base on Ctrl-C). A driver with drives_hardware = True is guarded
by the process's stop path (stop_path.py) from open() to close(): a stop signal, an escaped
exception or interpreter exit close it, and its I/O and close() are not cut by a signal.
Time comes from the Clock port: simulated time in the testbench, the wall clock on the robot.

A backend implements _open, _close, _write (apply a clamped body twist) and state(); it may
implement _service() (bus I/O, called first by tick()), _brake(), _last_heartbeat_s() (with
heartbeat_required = True) and _device_faults(). A backend overriding tick() must call
super().tick(), or the watchdogs do not run.
"""

from __future__ import annotations

import abc
import logging
import math
from dataclasses import dataclass

from gcvln.ports import Clock
from gcvln.types import BaseState, RobotSpec, Twist
from testbench.errors import DriverError
from testbench.hal.constants import DEFAULT_TIMING
from testbench.hal.stop_path import STOP_PATH
from testbench.lifetime import OpensOnEnter

log = logging.getLogger(__name__)


def clamp_twist(twist: Twist, robot: RobotSpec) -> Twist:
    """A body-frame twist within the robot's limits: linear speed by its vector norm, yaw rate
    by its magnitude, vy zero on a non-holonomic base; a non-finite component gives zero."""
    if not all(math.isfinite(v) for v in (twist.vx, twist.vy, twist.wz)):
        log.warning("non-finite velocity command %s replaced by zero", twist)
        return Twist()
    v_max = robot.max_linear_speed_m_s
    w_max = robot.max_angular_speed_rad_s
    vx, vy = twist.vx, twist.vy
    if not robot.holonomic:
        vy = 0.0
    speed = math.hypot(vx, vy)
    scale = v_max / speed if speed > v_max else 1.0
    wz = max(-w_max, min(w_max, twist.wz))
    return Twist(vx * scale, vy * scale, wz)


@dataclass(frozen=True)
class SafetyConfig:
    """Watchdog timeouts in seconds (vendor demo values from hardware.md)."""

    command_timeout_s: float = DEFAULT_TIMING.command_timeout_s
    heartbeat_timeout_s: float = DEFAULT_TIMING.heartbeat_timeout_s
    discovery_timeout_s: float = DEFAULT_TIMING.discovery_timeout_s


class BaseDriver(OpensOnEnter):
    """A mobile base. Use as a context manager: open on enter, zero velocity and close on exit."""

    kind: str = "abstract"
    heartbeat_required: bool = False
    drives_hardware: bool = False  # a real (or emulated) device moves: guard it (stop_path)

    def __init__(
        self, clock: Clock, robot: RobotSpec, *, safety: SafetyConfig | None = None
    ) -> None:
        self.clock = clock
        self.robot = robot
        self.safety = safety or SafetyConfig()
        self._opened = False
        self._opened_at_s = 0.0
        self._last_command_s: float | None = None
        self._command_active = False  # a non-zero command is being applied
        self._estopped = False
        self._fault: str | None = None
        self.commanded = Twist()  # the last twist handed to _write (after clamping)

    # --- lifecycle ---------------------------------------------------------------------------

    def open(self) -> None:
        self._open()
        self._opened = True
        self._opened_at_s = self.clock.now_s()
        self._last_command_s = None
        self._command_active = False
        self._fault = None
        if self.drives_hardware:
            STOP_PATH.guard(self)

    def close(self) -> None:
        """Command zero and release the device; never raises for a base that is already gone.

        A stop signal arriving meanwhile takes effect only once the device is closed."""
        if not self._opened:
            return
        with STOP_PATH.critical():
            try:
                self._apply(Twist())
            except Exception as exc:  # the device may be gone; closing must still finish
                log.warning("could not command zero while closing %s base: %s", self.kind, exc)
            finally:
                self._opened = False
                try:
                    self._close()
                finally:
                    STOP_PATH.release(self)

    @property
    def is_open(self) -> bool:
        return self._opened

    # --- commands ----------------------------------------------------------------------------

    def send(self, twist: Twist) -> None:
        """Command a body-frame twist (m/s, rad/s), clamped to the robot's limits.

        Raises DriverError once the base is offline or faulted (after it was stopped)."""
        if not self._opened:
            raise DriverError(f"{self.kind} base is not open")
        if self._fault is not None:
            raise DriverError(self._fault)
        now = self.clock.now_s()
        with STOP_PATH.critical():
            if self._estopped:
                self._apply(Twist())
                return
            clamped = self.clamp(twist)
            self._last_command_s = now
            self._command_active = not clamped.is_zero()
            self._apply(clamped)

    def clamp(self, twist: Twist) -> Twist:
        """Limit linear speed (vector norm) and yaw rate; a non-finite component gives zero."""
        return clamp_twist(twist, self.robot)

    def estop(self) -> None:
        """Latch an emergency stop: zero and brake now, ignore commands until release_estop()."""
        self._estopped = True
        self._command_active = False
        if self._opened:
            with STOP_PATH.critical():
                self._apply(Twist())
                self._brake()

    def release_estop(self) -> None:
        self._estopped = False

    @property
    def estopped(self) -> bool:
        return self._estopped

    @property
    def fault(self) -> str | None:
        """Why the base was stopped for good (offline, device fault), or None."""
        return self._fault

    def _apply(self, twist: Twist) -> None:
        self.commanded = twist
        self._write(twist)

    # --- periodic ----------------------------------------------------------------------------

    def tick(self) -> None:
        """Call periodically (every physics step in simulation): bus I/O, then the watchdogs.

        Raises DriverError (after zero + brake) when the base went offline or reports a fault."""
        if not self._opened:
            return
        if self._fault is not None:
            raise DriverError(self._fault)
        with STOP_PATH.critical():
            self._service_and_watch()

    def _service_and_watch(self) -> None:
        self._service()
        now = self.clock.now_s()
        self._check_heartbeat(now)
        faults = self._device_faults()
        if faults:
            self._fail(f"{self.kind} base reports a fault: {', '.join(faults)}; stopped")
        if (
            self._command_active
            and self._last_command_s is not None
            and now - self._last_command_s > self.safety.command_timeout_s
        ):
            log.warning(
                "no velocity command for %.2f s: commanding zero", now - self._last_command_s
            )
            self._command_active = False
            self._apply(Twist())

    def _check_heartbeat(self, now_s: float) -> None:
        if not self.heartbeat_required:
            return
        last = self._last_heartbeat_s()
        if last is None:
            if now_s - self._opened_at_s > self.safety.discovery_timeout_s:
                self._fail(
                    f"{self.kind} base did not answer within {self.safety.discovery_timeout_s:.1f}"
                    f" s (no heartbeat): check power, wiring and {self._link_hint()}"
                )
        elif now_s - last > self.safety.heartbeat_timeout_s:
            self._fail(
                f"{self.kind} base stopped answering: last heartbeat {now_s - last:.2f} s ago"
                f" (limit {self.safety.heartbeat_timeout_s:.1f} s); commanded zero and brake"
            )

    def _fail(self, message: str) -> None:
        self._fault = message
        self._command_active = False
        try:
            self._apply(Twist())
            self._brake()
        except Exception as exc:  # stopping is best effort once the link is gone
            log.warning("could not stop %s base: %s", self.kind, exc)
        log.info("%s", message)  # the caller reports the DriverError
        raise DriverError(message)

    # --- backend hooks -----------------------------------------------------------------------

    def _service(self) -> None:
        """Bus I/O and device state machine; called first by tick()."""

    def _brake(self) -> None:
        """Engage the brake, if the device has one (zero velocity was already commanded)."""

    def _last_heartbeat_s(self) -> float | None:
        """Clock time of the device's latest heartbeat, None before the first one."""
        return None

    def _device_faults(self) -> tuple[str, ...]:
        """Errors that must stop the base (names), empty when none."""
        return ()

    def _link_hint(self) -> str:
        return "the connection settings"

    @abc.abstractmethod
    def state(self) -> BaseState: ...

    @abc.abstractmethod
    def _open(self) -> None: ...

    @abc.abstractmethod
    def _close(self) -> None: ...

    @abc.abstractmethod
    def _write(self, twist: Twist) -> None: ...
