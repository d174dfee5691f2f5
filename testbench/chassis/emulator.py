"""The emulated Hexmove chassis: the HEX-STD device side, stepped on the Clock port.

It answers like the firmware described in hardware.md: heartbeat, enable, modes (0 standby,
1 remote, 2 CAN, 3 free), brake, speed commands only when enabled and in CAN mode, its own
command timeout (no 0x12 for chassis_command_timeout_s: stop and flag host_lost until commands
resume), feedback (state, speed, odometry, errors) at feedback_rate_hz. The wheels are a small
coupling: `apply_twist(twist)` receives the body twist to drive and `measured_twist()` returns
the twist the base really has (the simulated base, or the built-in IdealPlant).
"""

from __future__ import annotations

import logging
from collections import deque
from collections.abc import Callable

import numpy as np

from gcvln.ports import Clock
from gcvln.types import Twist
from testbench.chassis.faults import ChassisFaults
from testbench.chassis.plant import IdealPlant
from testbench.hal import hexstd
from testbench.hal.constants import (
    CLASS_CHASSIS,
    DEFAULT_GEOMETRY,
    DEFAULT_TIMING,
    DEVICE_NUM,
    EMULATED_BATTERY_V,
    MODE_CAN,
    MODE_NAMES,
    MODE_STANDBY,
    TYPE_TRIGGER_A,
    DeltaOmniGeometry,
    HexStdTiming,
)
from testbench.hal.kinematics import inverse
from testbench.hal.transport import Transport

log = logging.getLogger(__name__)

FIRMWARE_VERSION = (0x0001_0000, 0x0001_0000)  # (hardware, software) reported by 0xA2


def _i32(value_mm: float) -> int:
    return (round(value_mm) + 2**31) % 2**32 - 2**31


class EmulatedChassis:
    """One HEX-STD chassis on a transport (CAN bus or serial stream)."""

    def __init__(
        self,
        transport: Transport,
        clock: Clock,
        *,
        apply_twist: Callable[[Twist], None] | None = None,
        measured_twist: Callable[[], Twist] | None = None,
        type_code: int = TYPE_TRIGGER_A,
        num: int = DEVICE_NUM,
        timing: HexStdTiming = DEFAULT_TIMING,
        geometry: DeltaOmniGeometry = DEFAULT_GEOMETRY,
        faults: ChassisFaults | None = None,
        battery_v: float = EMULATED_BATTERY_V,
    ) -> None:
        if (apply_twist is None) != (measured_twist is None):
            raise ValueError("give both apply_twist and measured_twist, or neither")
        self.transport = transport
        self.clock = clock
        self.plant: IdealPlant | None = None
        if apply_twist is None or measured_twist is None:
            self.plant = IdealPlant()
            apply_twist, measured_twist = self.plant.apply, self.plant.measured
        self._apply_twist = apply_twist
        self._measured_twist = measured_twist
        self.device_id = hexstd.make_id(0, CLASS_CHASSIS, type_code, num)
        self.timing = timing
        self.geometry = geometry
        self.faults = faults or ChassisFaults()
        self.battery_v = battery_v
        self._rng = np.random.default_rng(self.faults.seed)
        # Device state.
        self.enabled = False
        self.mode = MODE_STANDBY
        self.brake = False
        self.beep = 0
        self.host_lost = False
        self.errors = hexstd.ErrorReport()
        self._error_injected = False
        self._command = Twist()
        self._last_command_s: float | None = None
        self._wheel_m = [0.0, 0.0, 0.0]
        self._odometry_pairs_faulted = 0  # pairs sent since odometry_jump_after_s
        self.odometry_jumps_sent = 0
        # Bookkeeping.
        now = clock.now_s()
        self._last_tick_s = now
        self._next_heartbeat_s = now
        self._next_feedback_s = now
        self._outbox: deque[tuple[float, int, bytes]] = deque()
        self.silenced = False  # set at run time (e.g. by a signal) to go silent like base_silence
        self.speed_commands = 0
        self.malformed = 0
        self.dropped_tx = 0
        self.dropped_rx = 0

    # --- what the simulator's base reads -----------------------------------------------------

    @property
    def commanded_twist(self) -> Twist:
        """The body twist the chassis drives now (zero unless enabled, in CAN mode, unbraked)."""
        if not self.enabled or self.mode != MODE_CAN or self.brake or self._fatal_error():
            return Twist()
        return self._command

    @property
    def wheel_distances_m(self) -> tuple[float, float, float]:
        """Cumulative rim distances s0, s1, s2 of the wheels at 60, 180, -60 degrees."""
        return (self._wheel_m[0], self._wheel_m[1], self._wheel_m[2])

    # --- stepping ----------------------------------------------------------------------------

    def tick(self) -> None:
        """Handle received frames, run the command timeout, move the wheels, send what is due."""
        now = self.clock.now_s()
        dt = max(0.0, now - self._last_tick_s)
        self._last_tick_s = now
        for arbitration_id, payload in self.transport.receive():
            if self.faults.rx_frame_drop and self._rng.random() < self.faults.rx_frame_drop:
                self.dropped_rx += 1
                continue
            self._on_frame(arbitration_id, payload, now)
        self._check_command_timeout(now)
        self._inject_errors(now)
        self._apply_twist(self.commanded_twist)
        if self.plant is not None:
            self.plant.step(dt)
        measured = self._measured_twist()
        for i, v in enumerate(inverse(measured, self.geometry)):
            self._wheel_m[i] += v * dt
        self._queue_periodic(now, measured)
        self._flush(now)

    def _check_command_timeout(self, now: float) -> None:
        if self.mode != MODE_CAN or self._last_command_s is None:
            return
        if now - self._last_command_s > self.timing.chassis_command_timeout_s:
            if not self.host_lost:
                log.warning(
                    "chassis: no speed command for %.2f s, stopping (host lost)",
                    now - self._last_command_s,
                )
            self.host_lost = True
            self._command = Twist()

    def _inject_errors(self, now: float) -> None:
        f = self.faults
        if f.error_after_s is not None and not self._error_injected and now >= f.error_after_s:
            self._error_injected = True
            self.errors = hexstd.ErrorReport(
                motor=self.errors.motor | f.error_motor,
                driver=self.errors.driver,
                driver_offline=self.errors.driver_offline,
                flags=self.errors.flags | f.error_flags,
                power=self.errors.power,
            )
            log.warning("chassis: injected error %s", self.errors.names())

    def _fatal_error(self) -> bool:
        e = self.errors
        return bool(
            e.motor
            or e.driver
            or e.driver_offline
            or e.power
            or e.flags & (hexstd.FLAG_ESTOP | hexstd.FLAG_BUMP | hexstd.FLAG_BATTERY_CRITICAL)
        )

    # --- receiving ---------------------------------------------------------------------------

    def _on_frame(self, arbitration_id: int, payload: bytes, now: float) -> None:
        if arbitration_id & hexstd.DEVICE_MASK != self.device_id:
            return
        try:
            message = hexstd.decode(arbitration_id, payload)
        except hexstd.MalformedFrame as exc:
            self.malformed += 1
            log.debug("chassis dropped malformed frame: %s", exc)
            return
        cls, type_code, num, _ = hexstd.split_id(self.device_id)
        if isinstance(message, hexstd.SpeedSet):
            self.speed_commands += 1
            if self.enabled and self.mode == MODE_CAN:
                self._command = Twist(
                    message.vx_mm_s / 1000.0, message.vy_mm_s / 1000.0, message.wz_mrad_s / 1000.0
                )
                self._last_command_s = now
                self.host_lost = False
        elif isinstance(message, hexstd.Enable):
            if (message.cls, message.type_code, message.num) == (cls, type_code, num):
                self.enabled = message.enable == 1
                if not self.enabled:
                    self._set_mode(MODE_STANDBY, now)
        elif isinstance(message, hexstd.StateSet):
            if message.mode not in MODE_NAMES:
                self.malformed += 1
                return
            self.brake = bool(message.brake)
            self.beep = message.beep
            if self.enabled or message.mode == MODE_STANDBY:
                self._set_mode(message.mode, now)
        elif isinstance(message, hexstd.Reset):
            if (message.cls, message.type_code, message.num) == (cls, type_code, num):
                self.enabled = False
                self._set_mode(MODE_STANDBY, now)
        elif isinstance(message, hexstd.ClearErrors):
            if message.magic == hexstd.CLEAR_MAGIC:
                self.errors = hexstd.ErrorReport()
        elif isinstance(message, hexstd.ClearOdometry):
            if message.magic == hexstd.CLEAR_MAGIC:
                self._wheel_m = [0.0, 0.0, 0.0]
        elif isinstance(message, hexstd.VersionQuery):
            self._queue(hexstd.VersionReply(*FIRMWARE_VERSION), now)

    def _set_mode(self, mode: int, now: float) -> None:
        if mode != self.mode:
            log.info("chassis: mode %s -> %s", MODE_NAMES[self.mode], MODE_NAMES[mode])
        if mode == MODE_CAN and self.mode != MODE_CAN:
            self._last_command_s = now  # the command timeout starts with CAN mode
        self.mode = mode
        if mode != MODE_CAN:
            self._command = Twist()
            self._last_command_s = None

    # --- sending -----------------------------------------------------------------------------

    def _queue_periodic(self, now: float, measured: Twist) -> None:
        if now >= self._next_heartbeat_s:
            self._queue(hexstd.Heartbeat(int(self.enabled)), now)
            self._next_heartbeat_s = _next_due(
                self._next_heartbeat_s, now, self.timing.heartbeat_rate_hz
            )
        if now >= self._next_feedback_s:
            self._next_feedback_s = _next_due(
                self._next_feedback_s, now, self.timing.feedback_rate_hz
            )
            flags = self.errors.flags | (hexstd.FLAG_HOST_LOST if self.host_lost else 0)
            errors = hexstd.ErrorReport(
                self.errors.motor,
                self.errors.driver,
                self.errors.driver_offline,
                flags,
                self.errors.power,
            )
            shift_mm = self._odometry_shift_mm(now)
            s0, s1, s2 = (s * 1000.0 + shift_mm for s in self._wheel_m)
            self._queue(
                hexstd.ChassisState(
                    error=int(self._fatal_error()),
                    mode=self.mode,
                    battery_dv=round(self.battery_v * 10.0),
                    beep=self.beep,
                    remote_lost=0,
                    brake=int(self.brake),
                    special=0,
                ),
                now,
            )
            self._queue(
                hexstd.SpeedFeedback(
                    _i16(measured.vx * 1000.0),
                    _i16(measured.vy * 1000.0),
                    _i16(measured.wz * 1000.0),
                    0,
                ),
                now,
            )
            self._queue(hexstd.Odometry(_i32(-s0), _i32(s2)), now)
            self._queue(hexstd.Odometry2(_i32(-s1), 0), now)
            self._queue(errors, now)

    def _odometry_shift_mm(self, now: float) -> int:
        """2**31 on every other odometry pair from faults.odometry_jump_after_s, else 0."""
        f = self.faults
        if f.odometry_jump_after_s is None or now < f.odometry_jump_after_s:
            return 0
        if f.odometry_jump_count is not None and self.odometry_jumps_sent >= f.odometry_jump_count:
            return 0
        self._odometry_pairs_faulted += 1
        if self._odometry_pairs_faulted % 2 == 0:
            return 0
        self.odometry_jumps_sent += 1
        return 2**31

    def _queue(self, message: hexstd.Message, now: float) -> None:
        arbitration_id, payload = hexstd.encode(message, self.device_id)
        self._outbox.append((now + self.faults.delay_s, arbitration_id, payload))

    def _flush(self, now: float) -> None:
        silent = self.silenced or self.faults.silent_at(now)
        while self._outbox and self._outbox[0][0] <= now:
            _, arbitration_id, payload = self._outbox.popleft()
            if silent:
                continue
            if self.faults.can_frame_drop and self._rng.random() < self.faults.can_frame_drop:
                self.dropped_tx += 1
                continue
            self.transport.send(arbitration_id, payload)

    def close(self) -> None:
        self.transport.close()


def _next_due(due_s: float, now_s: float, rate_hz: float) -> float:
    period = 1.0 / rate_hz
    due_s += period
    return due_s if due_s > now_s else now_s + period


def _i16(value: float) -> int:
    return max(-32768, min(32767, round(value)))
