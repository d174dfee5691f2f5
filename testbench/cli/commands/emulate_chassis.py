"""`testbench emulate-chassis`: run the emulated Hexmove chassis alone on the wall clock."""

from __future__ import annotations

import argparse
import signal
import sys
import time
from types import FrameType
from typing import IO

from testbench.errors import BadInputError

NAME = "emulate-chassis"
HELP = "run an emulated Hexmove chassis on a serial pty or a CAN interface (Ctrl-C ends it)"
ORDER = 61

ERROR_CHOICES = ("motor", "estop", "bump", "battery_low", "battery_critical", "odometry_jump")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    link = parser.add_mutually_exclusive_group(required=True)
    link.add_argument("--serial-pty", action="store_true", help="serve on a new pseudo-terminal")
    link.add_argument("--interface", help="python-can interface (e.g. socketcan)")
    parser.add_argument("--channel", help="CAN channel (with --interface), e.g. vcan0")
    parser.add_argument("--record", metavar="FILE", help="write every frame as JSON lines")
    parser.add_argument("--duration-s", type=float, help="stop after this long (default: never)")
    faults = parser.add_argument_group("faults")
    faults.add_argument("--drop-prob", type=float, default=0.0, help="lose sent frames (0..1)")
    faults.add_argument("--delay-s", type=float, default=0.0, help="delay every sent frame")
    faults.add_argument("--silent-after-s", type=float, help="go silent after this long")
    faults.add_argument("--silent-for-s", type=float, help="... for this long (default: for good)")
    faults.add_argument(
        "--silence-on-sigusr1", action="store_true", help="kill -USR1 toggles silence (a dead base)"
    )
    faults.add_argument("--error-after-s", type=float, help="raise --error after this long")
    faults.add_argument(
        "--error",
        choices=ERROR_CHOICES,
        default="motor",
        help="which error (odometry_jump: every other odometry reading jumps by 2^31 mm)",
    )
    faults.add_argument("--seed", type=int, default=0, help="seed of the frame drops")


def _faults(args: argparse.Namespace) -> object:
    from testbench.chassis.faults import ChassisFaults
    from testbench.hal import hexstd

    flag = {
        "estop": hexstd.FLAG_ESTOP,
        "bump": hexstd.FLAG_BUMP,
        "battery_low": hexstd.FLAG_BATTERY_LOW,
        "battery_critical": hexstd.FLAG_BATTERY_CRITICAL,
    }.get(args.error, 0)
    odometry = args.error == "odometry_jump"
    try:
        return ChassisFaults(
            can_frame_drop=args.drop_prob,
            delay_s=args.delay_s,
            silent_after_s=args.silent_after_s,
            silent_for_s=args.silent_for_s,
            error_after_s=None if odometry else args.error_after_s,
            odometry_jump_after_s=args.error_after_s if odometry else None,
            error_motor=1 if args.error == "motor" else 0,
            error_flags=flag,
            seed=args.seed,
        )
    except ValueError as exc:
        raise BadInputError(str(exc)) from exc


def _terminate(signum: int, frame: FrameType | None) -> None:
    raise KeyboardInterrupt


def run(args: argparse.Namespace) -> int:
    from testbench.chassis.links import chassis_on_can, chassis_on_pty, serve
    from testbench.hal.clock import MonotonicClock
    from testbench.hal.framelog import FrameLog

    if args.interface and not args.channel:
        raise BadInputError("--interface needs --channel NAME")
    faults = _faults(args)
    clock = MonotonicClock()
    sink: IO[str] | None = open(args.record, "w", encoding="utf-8") if args.record else None  # noqa: SIM115 (closed below)
    frame_log = FrameLog(max_records=10_000, sink=sink)
    signal.signal(signal.SIGTERM, _terminate)
    link = None
    try:
        if args.serial_pty:
            chassis, link = chassis_on_pty(clock, frame_log, faults=faults)
            print(link.path, flush=True)
            print(f"emulated chassis on {link.path} (Ctrl-C ends it)", file=sys.stderr, flush=True)
        else:
            if args.interface == "virtual":
                print(
                    "note: python-can's virtual bus reaches only this process; use --serial-pty",
                    file=sys.stderr,
                )
            try:
                chassis = chassis_on_can(
                    clock,
                    interface=args.interface,
                    channel=args.channel,
                    frame_log=frame_log,
                    faults=faults,
                )
            except Exception as exc:  # python-can raises several types for a bad interface
                raise BadInputError(
                    f"cannot open CAN {args.interface}:{args.channel}: {exc}"
                ) from exc
            print(f"emulated chassis on CAN {args.interface}:{args.channel}", file=sys.stderr)
        if args.silence_on_sigusr1:

            def toggle(signum: int, frame: FrameType | None) -> None:
                chassis.silenced = not chassis.silenced

            signal.signal(signal.SIGUSR1, toggle)
        end = None if args.duration_s is None else time.monotonic() + args.duration_s
        try:
            serve(chassis, until=lambda: end is not None and time.monotonic() >= end)
        except KeyboardInterrupt:
            print("emulated chassis stopped", file=sys.stderr)
        finally:
            chassis.close()
    finally:
        if link is not None:
            link.close()
        if sink is not None:
            sink.close()
    return 0
