"""The Hexmove base over HEX-STD: discovery, enable, CAN mode, the speed stream and feedback.

Transport-agnostic (CAN or CAN2COM serial, see transport.py); the CAN and serial backends only
build the transport. Bring-up is a state machine advanced by tick(), so the driver runs on
simulated time as well as on the wall clock: discovering (wait for a heartbeat, keep its
device ID) -> enabling (send enable until the heartbeat says enabled) -> mode (send state set
mode 2 until the state frame says mode 2) -> ready (stream speed set at speed_rate_hz; a
periodic frame goes out on the first tick at or after its due time).

Odometry readings that jump further than the base can drive are not integrated
(odometry_jumps.py): each is counted in `odometry_jumps` and named `odometry_jump` in the
state's errors for a second; a burst of them is a device fault (zero + brake, DriverError).
"""

from __future__ import annotations

import logging
from collections.abc import Callable

from gcvln.ports import Clock
from gcvln.types import BaseState, Pose2D, RobotSpec, Twist
from testbench.errors import DriverError
from testbench.hal import hexstd
from testbench.hal.base import BaseDriver, SafetyConfig
from testbench.hal.constants import (
    CLASS_CHASSIS,
    DEFAULT_GEOMETRY,
    DEFAULT_TIMING,
    MODE_CAN,
    MODE_STANDBY,
    TRIGGER_A_SPEC,
    DeltaOmniGeometry,
    HexStdTiming,
)
from testbench.hal.kinematics import WheelOdometry
from testbench.hal.odometry_jumps import JumpBurst, JumpLimit
from testbench.hal.transport import Transport

log = logging.getLogger(__name__)

# Reported but not a reason to stop: the driver's own link loss is handled by its watchdogs.
WARNING_ERRORS = frozenset({"battery_low", "host_lost"})

PHASES = ("discovering", "enabling", "mode", "ready")


def twist_to_speed_set(twist: Twist) -> hexstd.SpeedSet:
    """Round a body twist (m/s, rad/s) to the frame's mm/s and mrad/s, within int16."""

    def q(value: float) -> int:
        return max(-32768, min(32767, round(value * 1000.0)))

    return hexstd.SpeedSet(q(twist.vx), q(twist.vy), q(twist.wz), 0)


class HexStdBaseDriver(BaseDriver):
    """A HEX-STD chassis behind a Transport; `transport_factory` is called by open()."""

    kind = "hexstd"
    heartbeat_required = True
    drives_hardware = True

    def __init__(
        self,
        transport_factory: Callable[[], Transport],
        clock: Clock,
        robot: RobotSpec = TRIGGER_A_SPEC,
        *,
        timing: HexStdTiming = DEFAULT_TIMING,
        geometry: DeltaOmniGeometry = DEFAULT_GEOMETRY,
        type_code: int | None = None,
        safety: SafetyConfig | None = None,
    ) -> None:
        super().__init__(
            clock,
            robot,
            safety=safety
            or SafetyConfig(
                command_timeout_s=timing.command_timeout_s,
                heartbeat_timeout_s=timing.heartbeat_timeout_s,
                discovery_timeout_s=timing.discovery_timeout_s,
            ),
        )
        self._transport_factory = transport_factory
        self.transport: Transport | None = None
        self.timing = timing
        self.geometry = geometry
        self._want_type = type_code
        self._reset_link_state()

    def _reset_link_state(self) -> None:
        self.device_id: int | None = None
        self.phase = "discovering"
        self._last_hb_s: float | None = None
        self._chassis_enabled = False
        self._mode = MODE_STANDBY
        self._battery_v: float | None = None
        self._state_error = 0
        self._brake_on = False
        self._errors: tuple[str, ...] = ()
        self._measured = Twist()
        jump_limit = JumpLimit.for_robot(self.robot, self.geometry)
        self._odometry = WheelOdometry(self.geometry, jump_limit)
        self._jump_burst = JumpBurst()
        self._odometry_fault: str | None = None
        self._feedback_s: float | None = None
        self._next_retry_s = 0.0
        self._next_speed_s = 0.0
        self._target = hexstd.SpeedSet()
        self.malformed = 0  # HEX-STD frames dropped (too short, unknown function)
        self.malformed_transport = 0  # frames dropped by the transport (serial framing)
        self.frames_in = 0
        self._jumps_seen = 0

    # --- BaseDriver hooks --------------------------------------------------------------------

    def _open(self) -> None:
        self._reset_link_state()
        self.transport = self._transport_factory()

    def _close(self) -> None:
        if self.transport is None:
            return
        try:
            if self.device_id is not None:
                # Zero once more without waiting for the stream, then leave CAN mode.
                self._send(hexstd.SpeedSet())
                self._send(hexstd.StateSet(mode=MODE_STANDBY, brake=1))
        except DriverError as exc:
            log.warning("could not stop the base while closing: %s", exc)
        finally:
            self.transport.close()
            self.transport = None

    def _write(self, twist: Twist) -> None:
        target = twist_to_speed_set(twist)
        changed_to_zero = target != self._target and twist.is_zero()
        self._target = target
        if changed_to_zero and self.phase == "ready":
            # Stopping should not wait for the next stream slot.
            self._send(target)
            self._next_speed_s = self.clock.now_s() + 1.0 / self.timing.speed_rate_hz

    def _brake(self) -> None:
        if self.device_id is not None and self.transport is not None:
            self._send(hexstd.SpeedSet())
            self._send(hexstd.StateSet(mode=MODE_CAN, brake=1))

    def _last_heartbeat_s(self) -> float | None:
        return self._last_hb_s

    def _device_faults(self) -> tuple[str, ...]:
        faults = [e for e in self._errors if e not in WARNING_ERRORS]
        if self._state_error:
            faults.append(f"state_error:0x{self._state_error:02X}")
        if self._odometry_fault is not None:
            faults.append(self._odometry_fault)
        return tuple(faults)

    def _service(self) -> None:
        assert self.transport is not None
        now = self.clock.now_s()
        for arbitration_id, payload in self.transport.receive():
            self._on_frame(arbitration_id, payload, now)
        self.malformed_transport = self.transport.malformed
        self._advance_bring_up(now)
        if self.phase != "ready" and now - self._opened_at_s > self.timing.bring_up_timeout_s:
            self._fail(
                f"{self.kind} base answered but did not reach CAN mode within"
                f" {self.timing.bring_up_timeout_s:.1f} s (stuck in '{self.phase}':"
                f" enabled={int(self._chassis_enabled)}, mode={self._mode});"
                " is the remote control in charge?"
            )
        if self.phase == "ready" and now >= self._next_speed_s:
            self._send(self._target)
            self._next_speed_s += 1.0 / self.timing.speed_rate_hz
            if self._next_speed_s <= now:  # fell behind (a stall): skip, do not burst
                self._next_speed_s = now + 1.0 / self.timing.speed_rate_hz

    # --- protocol ----------------------------------------------------------------------------

    def _send(self, message: hexstd.Message) -> None:
        if self.transport is None or self.device_id is None:
            return
        arbitration_id, payload = hexstd.encode(message, self.device_id)
        self.transport.send(arbitration_id, payload)

    def _advance_bring_up(self, now: float) -> None:
        if self.phase == "enabling" and self._chassis_enabled:
            self.phase = "mode"
            self._next_retry_s = now
        if self.phase == "mode" and self._chassis_enabled and self._mode == MODE_CAN:
            self.phase = "ready"
            self._next_speed_s = now
            log.info("base 0x%08X ready (CAN mode)", self.device_id or 0)
        if now < self._next_retry_s:
            return
        if self.phase == "enabling":
            cls, type_code, num, _ = hexstd.split_id(self.device_id or 0)
            self._send(hexstd.Enable(cls, type_code, num, 1))
            self._next_retry_s = now + self.timing.retry_period_s
        elif self.phase == "mode":
            self._send(hexstd.StateSet(mode=MODE_CAN))
            self._next_retry_s = now + self.timing.retry_period_s
        elif self.phase == "ready" and self._mode != MODE_CAN:
            # The chassis left CAN mode (remote took over, reset): ask again, at the retry rate.
            self._send(hexstd.StateSet(mode=MODE_CAN))
            self._next_retry_s = now + self.timing.retry_period_s

    def _on_frame(self, arbitration_id: int, payload: bytes, now: float) -> None:
        cls, type_code, _, func = hexstd.split_id(arbitration_id)
        if self.device_id is None:
            wanted = self._want_type is None or type_code == self._want_type
            if cls == CLASS_CHASSIS and func == hexstd.Heartbeat.FUNC and wanted:
                self.device_id = arbitration_id & hexstd.DEVICE_MASK
                self.phase = "enabling"
                self._next_retry_s = now
                log.info("discovered chassis 0x%08X", self.device_id)
            else:
                return
        if arbitration_id & hexstd.DEVICE_MASK != self.device_id:
            return  # another device on the bus
        try:
            message = hexstd.decode(arbitration_id, payload)
        except hexstd.MalformedFrame as exc:
            self.malformed += 1
            log.debug("dropped malformed frame: %s", exc)
            return
        self.frames_in += 1
        if isinstance(message, hexstd.Heartbeat):
            self._last_hb_s = now
            self._chassis_enabled = bool(message.enabled)
        elif isinstance(message, hexstd.ChassisState):
            self._mode = message.mode
            self._battery_v = message.battery_dv / 10.0
            self._state_error = message.error
            self._brake_on = bool(message.brake)
        elif isinstance(message, hexstd.SpeedFeedback):
            self._measured = Twist(
                message.vx_mm_s / 1000.0, message.vy_mm_s / 1000.0, message.wz_mrad_s / 1000.0
            )
            self._feedback_s = now
        elif isinstance(message, hexstd.Odometry):
            self._odometry.on_odometry(message.dl_mm, message.dr_mm, now)
            self._check_odometry_jump(now)
        elif isinstance(message, hexstd.Odometry2):
            self._odometry.on_odometry2(message.dl2_mm, now)
            self._check_odometry_jump(now)
        elif isinstance(message, hexstd.ErrorReport):
            self._errors = message.names()
        # Host-to-chassis frames seen on a shared bus (another host) are ignored.

    def _check_odometry_jump(self, now: float) -> None:
        if self._odometry.rejected == self._jumps_seen:
            return
        self._jumps_seen = self._odometry.rejected
        log.warning(
            "odometry reading rejected: a wheel counter jumped further than the base can drive"
            " (%d rejected so far)",
            self._jumps_seen,
        )
        if self._jump_burst.note(now) and self._odometry_fault is None:
            burst = self._jump_burst
            self._odometry_fault = (
                f"odometry_jumps: {burst.count} impossible readings within {burst.window_s:g} s"
            )

    # --- public ------------------------------------------------------------------------------

    @property
    def ready(self) -> bool:
        """Enabled and in CAN mode: speed commands reach the wheels."""
        return self.phase == "ready"

    @property
    def odom(self) -> Pose2D:
        return self._odometry.pose

    @property
    def odometry_jumps(self) -> int:
        """Odometry readings rejected as impossible jumps since open()."""
        return self._odometry.rejected

    def state(self) -> BaseState:
        errors = list(self._errors)
        if self._state_error:
            errors.append(f"state_error:0x{self._state_error:02X}")
        if self._jump_burst.recent(self.clock.now_s()):
            errors.append("odometry_jump")
        stamp = self._feedback_s if self._feedback_s is not None else self._opened_at_s
        return BaseState(
            twist=self._measured,
            odom=self._odometry.pose,
            battery_v=self._battery_v,
            mode=self._mode,
            errors=tuple(errors),
            online=self.is_open and self.fault is None and self._last_hb_s is not None,
            stamp_s=stamp,
        )

    def clear_errors(self) -> None:
        self._send(hexstd.ClearErrors())

    def clear_odometry(self) -> None:
        self._send(hexstd.ClearOdometry())
        self._odometry.reset()
