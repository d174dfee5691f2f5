"""The `testbench` command: one subcommand per module in testbench/cli/commands/.

Each command module defines NAME, HELP, add_arguments(parser) and run(args) -> exit status.
Exit 2 always means bad input with a one-line reason; libraries log, only this layer prints.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import logging
import os
import pkgutil
import sys
from collections.abc import Sequence
from types import ModuleType

from testbench import __version__
from testbench.errors import TestbenchError

LOG_LEVELS = ("debug", "info", "warning", "error")
EXIT_BROKEN_PIPE = 141  # 128 + SIGPIPE


def _command_modules() -> list[ModuleType]:
    import testbench.cli.commands as package

    modules = []
    for info in sorted(pkgutil.iter_modules(package.__path__), key=lambda i: i.name):
        if info.name.startswith("_"):
            continue
        modules.append(importlib.import_module(f"{package.__name__}.{info.name}"))
    return sorted(modules, key=lambda m: (getattr(m, "ORDER", 100), m.NAME))


def _log_level_parent() -> argparse.ArgumentParser:
    parent = argparse.ArgumentParser(add_help=False)
    parent.add_argument(
        "--log-level",
        choices=LOG_LEVELS,
        default=argparse.SUPPRESS,
        help="logging verbosity (default: warning)",
    )
    return parent


def build_parser() -> argparse.ArgumentParser:
    parent = _log_level_parent()
    parser = argparse.ArgumentParser(
        prog="testbench",
        description="GC-VLN testbench: run instruction scenarios in simulation or on the robot.",
        parents=[parent],
    )
    parser.add_argument("--version", action="version", version=f"testbench {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module in _command_modules():
        command = sub.add_parser(
            module.NAME, help=module.HELP, description=module.HELP, parents=[parent]
        )
        module.add_arguments(command)
        command.set_defaults(_run=module.run, _parser=command)
    return parser


def configure_logging(level_name: str) -> None:
    logging.basicConfig(
        level=getattr(logging, level_name.upper()),
        format="%(levelname)s %(name)s: %(message)s",
        stream=sys.stderr,
    )


def main(argv: Sequence[str] | None = None) -> int:
    try:
        return _main(argv)
    except BrokenPipeError:
        # the reader went away (`testbench schema | head`): say nothing more, exit as the shell
        # does for a pipe closed under a writer
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_BROKEN_PIPE


def _main(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    args, unknown = parser.parse_known_args(argv)
    if unknown:
        # reported by the subcommand's parser, so the usage shown is the command's own
        own = getattr(args, "_parser", parser)
        own.error(f"unrecognized arguments: {' '.join(unknown)}")
    configure_logging(getattr(args, "log_level", "warning"))
    if not getattr(args, "_run", None):
        parser.print_help()
        return 2
    try:
        return int(args._run(args))
    except TestbenchError as exc:
        print(f"testbench {args.command}: {exc}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt as exc:  # Ctrl-C, or any stop signal (hal.stop_path.SignalStop)
        name = getattr(exc, "signal_name", "SIGINT")
        with contextlib.suppress(OSError):  # after SIGHUP the terminal may be gone
            print(f"testbench {args.command}: interrupted by {name}", file=sys.stderr)
        return int(getattr(exc, "exit_code", 130))
    except Exception as exc:  # the method's own errors are bad input too
        from gcvln.errors import GcvlnError

        if isinstance(exc, GcvlnError):
            print(f"testbench {args.command}: {exc}", file=sys.stderr)
            return 2
        raise


if __name__ == "__main__":
    sys.exit(main())
