"""`testbench jog`: drive the real base (CAN or serial) at a fixed twist for a few seconds."""

from __future__ import annotations

import argparse
import math
import sys
import time
from typing import Any

from gcvln.types import BaseState, Twist
from testbench.errors import BadInputError

NAME = "jog"
HELP = "bring-up tool: connect to the base, enable it and drive a fixed twist for S seconds"
ORDER = 60

FEEDBACK_PERIOD_S = 0.5
COMMAND_PERIOD_S = 0.05  # refresh well inside the 0.5 s command watchdog
LOOP_PERIOD_S = 0.002
TAIL_S = 0.1  # keep ticking after the final zero so the zero frames go out
SETTLE_S = 1.0  # at most this long after the zero for the base to report rest
REST_M_S = 0.0005  # below the feedback resolution (1 mm/s, 1 mrad/s): at rest
STALE_AFTER_S = 0.3  # feedback older than this is marked stale (the base sends it at 50 Hz)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from testbench.hal.constants import CAN_BITRATE, SERIAL_BAUD

    parser.add_argument("--base", choices=("can", "serial"), required=True, help="base backend")
    can_group = parser.add_argument_group("CAN (--base can)")
    can_group.add_argument("--interface", default="socketcan", help="python-can interface")
    can_group.add_argument("--channel", default="can0", help="CAN channel (default can0)")
    can_group.add_argument("--bitrate", type=int, default=CAN_BITRATE, help="bit/s (500000)")
    serial_group = parser.add_argument_group("serial (--base serial)")
    serial_group.add_argument("--port", help="serial device, e.g. /dev/ttyUSB0")
    serial_group.add_argument("--baud", type=int, default=SERIAL_BAUD, help="baud (460800)")
    parser.add_argument("--vx", type=float, default=0.0, metavar="M_S", help="forward m/s")
    parser.add_argument("--vy", type=float, default=0.0, metavar="M_S", help="leftward m/s")
    parser.add_argument("--wz", type=float, default=0.0, metavar="RAD_S", help="yaw rate rad/s")
    parser.add_argument(
        "--duration-s", type=float, required=True, metavar="S", help="how long to drive"
    )


def _facts() -> Any:
    from testbench.hal.robot_facts import load_base_facts

    return load_base_facts()


def _options(args: argparse.Namespace) -> dict[str, Any]:
    if args.base == "serial":
        if not args.port:
            raise BadInputError("--base serial needs --port DEV (e.g. /dev/ttyUSB0)")
        return {"port": args.port, "baud": args.baud}
    return {"interface": args.interface, "channel": args.channel, "bitrate": args.bitrate}


def mode_name(mode: int | None) -> str:
    """HEX-STD's mode byte for a person: mode 2 ("CAN" in the protocol) is external command,
    the same over CAN and over the serial link."""
    from testbench.hal.constants import MODE_CAN, MODE_NAMES

    if mode == MODE_CAN:
        return "command"
    return str(MODE_NAMES.get(mode, mode)) if mode is not None else "?"


def format_state(t_s: float, state: BaseState, now_s: float | None = None) -> str:
    """One feedback line; `now_s` (the clock's time) marks feedback older than STALE_AFTER_S."""
    tw, od = state.twist, state.odom
    battery = f"{state.battery_v:.1f} V" if state.battery_v is not None else "?"
    errors = ", ".join(state.errors) or "none"
    line = (
        f"t={t_s:5.2f} s  speed vx={tw.vx:+.3f} vy={tw.vy:+.3f} m/s wz={tw.wz:+.3f} rad/s"
        f"  odom x={od.x:+.3f} y={od.y:+.3f} m yaw={math.degrees(od.yaw):+.1f} deg"
        f"  battery {battery}  mode {mode_name(state.mode)}  errors {errors}"
    )
    age_s = None if now_s is None else now_s - state.stamp_s
    if not state.online or (age_s is not None and age_s > STALE_AFTER_S):
        old = f" {age_s:.1f} s old" if age_s is not None else ""
        line = f"{line}  [STALE: no feedback from the base, values{old}]"
    return line


def _at_rest(driver: Any) -> bool:
    tw = driver.state().twist
    return max(abs(tw.vx), abs(tw.vy), abs(tw.wz)) < REST_M_S


def run(args: argparse.Namespace) -> int:
    from testbench.hal import open_base
    from testbench.hal.base import clamp_twist
    from testbench.hal.clock import MonotonicClock

    for name in ("vx", "vy", "wz", "duration_s"):
        if not math.isfinite(getattr(args, name)):
            raise BadInputError(f"--{name.replace('_', '-')} must be a finite number")
    if args.duration_s <= 0:
        raise BadInputError("--duration-s must be > 0")
    options = _options(args)
    facts = _facts()
    wanted = Twist(args.vx, args.vy, args.wz)
    twist = clamp_twist(wanted, facts.spec)
    if twist != wanted:
        print(
            f"clamped to the robot's limits: vx={twist.vx:+.3f} vy={twist.vy:+.3f} m/s"
            f" wz={twist.wz:+.3f} rad/s",
            file=sys.stderr,
            flush=True,
        )
    where = options.get("port") or f"{args.interface}:{args.channel}"
    print(f"connecting to the {args.base} base on {where} ...", file=sys.stderr, flush=True)
    clock = MonotonicClock()
    driver: Any = open_base(
        args.base,
        clock=clock,
        robot=facts.spec,
        timing=facts.timing,
        geometry=facts.geometry,
        **options,
    )
    try:
        while not driver.ready:  # the driver raises DriverError if the base never answers
            driver.tick()
            time.sleep(LOOP_PERIOD_S)
        print(
            f"connected to base 0x{driver.device_id:08X} over {args.base}: enabled,"
            " external command mode",
            flush=True,
        )
        start = clock.now_s()
        next_command = start
        next_feedback = start + FEEDBACK_PERIOD_S
        while (now := clock.now_s()) - start < args.duration_s:
            if now >= next_command:
                driver.send(twist)
                next_command += COMMAND_PERIOD_S
            driver.tick()
            if now >= next_feedback:
                print(format_state(now - start, driver.state(), now), flush=True)
                next_feedback += FEEDBACK_PERIOD_S
            time.sleep(LOOP_PERIOD_S)
        driver.send(Twist())
        stop_at = clock.now_s() + TAIL_S
        settle_by = stop_at + SETTLE_S
        while (now := clock.now_s()) < stop_at or (now < settle_by and not _at_rest(driver)):
            driver.tick()
            time.sleep(LOOP_PERIOD_S)
        head = "stopped: " if _at_rest(driver) else "zero commanded, still moving: "
        print(head + format_state(now - start, driver.state(), now), flush=True)
    finally:
        driver.close()
    return 0
