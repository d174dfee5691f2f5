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


def format_state(t_s: float, state: BaseState) -> str:
    from testbench.hal.constants import MODE_NAMES

    tw, od = state.twist, state.odom
    battery = f"{state.battery_v:.1f} V" if state.battery_v is not None else "?"
    errors = ", ".join(state.errors) or "none"
    return (
        f"t={t_s:5.2f} s  speed vx={tw.vx:+.3f} vy={tw.vy:+.3f} m/s wz={tw.wz:+.3f} rad/s"
        f"  odom x={od.x:+.3f} y={od.y:+.3f} m yaw={math.degrees(od.yaw):+.1f} deg"
        f"  battery {battery}  mode {MODE_NAMES.get(state.mode, state.mode)}  errors {errors}"
    )


def run(args: argparse.Namespace) -> int:
    from testbench.hal import open_base
    from testbench.hal.clock import MonotonicClock

    for name in ("vx", "vy", "wz", "duration_s"):
        if not math.isfinite(getattr(args, name)):
            raise BadInputError(f"--{name.replace('_', '-')} must be a finite number")
    if args.duration_s <= 0:
        raise BadInputError("--duration-s must be > 0")
    options = _options(args)
    facts = _facts()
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
        wanted = Twist(args.vx, args.vy, args.wz)
        twist = driver.clamp(wanted)
        if twist != wanted:
            print(f"clamped to the robot's limits: {twist}", file=sys.stderr)
        while not driver.ready:  # the driver raises DriverError if the base never answers
            driver.tick()
            time.sleep(LOOP_PERIOD_S)
        print(f"connected to base 0x{driver.device_id:08X}: enabled, CAN mode", flush=True)
        start = clock.now_s()
        next_command = start
        next_feedback = start + FEEDBACK_PERIOD_S
        while (now := clock.now_s()) - start < args.duration_s:
            if now >= next_command:
                driver.send(twist)
                next_command += COMMAND_PERIOD_S
            driver.tick()
            if now >= next_feedback:
                print(format_state(now - start, driver.state()), flush=True)
                next_feedback += FEEDBACK_PERIOD_S
            time.sleep(LOOP_PERIOD_S)
        driver.send(Twist())
        stop_at = clock.now_s() + TAIL_S
        while clock.now_s() < stop_at:
            driver.tick()
            time.sleep(LOOP_PERIOD_S)
        print("stopped: " + format_state(clock.now_s() - start, driver.state()), flush=True)
    finally:
        driver.close()
    return 0
