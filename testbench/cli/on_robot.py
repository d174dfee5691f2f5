"""`testbench run SCENARIO --hardware CONFIG`: the plan, the confirmation, progress and summary."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TextIO

from gcvln.ports import Clock
from testbench.cli.progress import ProgressLine, print_result_table
from testbench.errors import BadInputError
from testbench.runner.on_robot import (
    EXIT_SIGINT,
    METRICS_NOTE,
    SIGNAL_EXIT,
    DeviceOpener,
    Interrupted,
    OnRobotConfig,
    OnRobotOutcome,
    Waiter,
    prepare_on_robot,
)


def on_robot_config(args: argparse.Namespace, *, check_sdks: bool = True) -> OnRobotConfig:
    """The run's typed options from `testbench run`'s arguments."""
    return OnRobotConfig(
        scenario_file=Path(args.scenario),
        hardware_file=Path(args.hardware),
        out_dir=Path(args.out) if getattr(args, "out", None) else None,
        overrides=tuple(getattr(args, "overrides", None) or ()),
        seed=getattr(args, "seed", None),
        check_sdks=check_sdks,
    )


def run_on_robot(
    args: argparse.Namespace,
    *,
    stdin: TextIO | None = None,
    stdout: TextIO | None = None,
    stderr: TextIO | None = None,
    opener: DeviceOpener | None = None,
    clock: Clock | None = None,
    waiter: Waiter | None = None,
) -> int:
    """`testbench run SCENARIO --hardware CONFIG [--yes] [--out DIR] [--set ...]`.

    Nothing moves before the last step: prepare (load, check the SDKs, the detector and the
    agent: exit 2 or 3), print the plan, confirm (exit 2), open the devices (exit 3), drive.
    opener/clock/waiter default to the real devices, the wall clock and wall-clock sleeping;
    tests inject emulated ones (and no SDK is checked then)."""
    stdin = stdin if stdin is not None else sys.stdin
    stdout = stdout if stdout is not None else sys.stdout
    stderr = stderr if stderr is not None else sys.stderr
    prepared = prepare_on_robot(on_robot_config(args, check_sdks=opener is None))
    stdout.write(prepared.plan() + "\n")
    stdout.flush()
    if not getattr(args, "yes", False):
        confirm(stdin, stderr)
    line = ProgressLine(prepared.scenario.name, stderr)
    try:
        outcome = prepared.drive(
            opener=opener,
            clock=clock,
            waiter=waiter,
            progress=line.update,
            announce=lambda text: print(text, file=stderr),
        )
    except Interrupted as exc:
        stderr.write(f"testbench run: {exc.signal_name} while starting: nothing was driven\n")
        return SIGNAL_EXIT.get(exc.signal_name, EXIT_SIGINT)
    finally:
        line.close()
    _print_summary(outcome, stdout)
    return outcome.exit_status


def confirm(stdin: TextIO, stderr: TextIO) -> None:
    """Ask y/N on stdin; BadInputError (exit 2, nothing started) unless the answer is yes."""
    isatty = getattr(stdin, "isatty", None)
    if stdin is None or isatty is None or not isatty():
        raise BadInputError(
            "no terminal to confirm on: pass --yes to drive the robot without asking;"
            " nothing was started"
        )
    stderr.write("The robot will move. Area clear and e-stop in reach? [y/N] ")
    stderr.flush()
    answer = stdin.readline()
    if answer.strip().lower() not in ("y", "yes"):
        raise BadInputError("not confirmed: nothing was started")


def _print_summary(outcome: OnRobotOutcome, stream: TextIO) -> None:
    print_result_table(outcome.result, stream)
    if outcome.trace.interrupted_by:
        stream.write(f"stopped by {outcome.trace.interrupted_by}: zero commanded, devices closed\n")
    stream.write(METRICS_NOTE + "\n")


__all__ = ["confirm", "on_robot_config", "run_on_robot"]
