"""`testbench run`: one scenario through the full stack, with live progress and a result table."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from testbench.cli.options import add_set_option
from testbench.errors import BadInputError

NAME = "run"
HELP = "run one scenario (simulation, hardware in the loop, or on the robot)"
ORDER = 10


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scenario", metavar="SCENARIO.yaml", help="scenario file (testbench/v1)")
    parser.add_argument("--out", metavar="DIR", help="output folder (default runs/<name>-<time>/)")
    parser.add_argument("--seed", type=int, help="override the scenario's seed")
    add_set_option(
        parser, "override a scenario key by dotted path, e.g. agent.ablation=no_backtracking"
    )
    parser.add_argument("--gui", action="store_true", help="open PyBullet's window")
    parser.add_argument("--realtime", action="store_true", help="pace to the wall clock")
    parser.add_argument("--no-record", action="store_true", help="do not write run.mcap")
    parser.add_argument(
        "--record-format",
        choices=("mcap", "ros2"),
        default="mcap",
        help="mcap: run.mcap (default); ros2: run.mcap and a ROS 2 bag of it in DIR/ros2/",
    )
    parser.add_argument(
        "--live",
        action="store_true",
        help="serve the episode over the Foxglove WebSocket protocol while it runs",
    )
    parser.add_argument(
        "--live-port", type=int, default=8765, metavar="PORT", help="live view port (8765)"
    )
    parser.add_argument(
        "--live-host",
        default="127.0.0.1",
        metavar="HOST",
        help="address the live view listens on (default 127.0.0.1, this machine only)",
    )
    parser.add_argument(
        "--base",
        choices=("sim", "can", "serial"),
        default=None,
        help="base driver: sim, or the real CAN/serial driver against the emulated chassis",
    )
    parser.add_argument(
        "--hardware", metavar="CONFIG", help="run on the robot with this hardware.yaml"
    )
    parser.add_argument("--yes", action="store_true", help="do not ask for confirmation")


def run(args: argparse.Namespace) -> int:
    if args.hardware and args.base:
        raise BadInputError("--hardware and --base exclude each other (the robot has one base)")
    if args.no_record and args.record_format != "mcap":
        raise BadInputError("--no-record and --record-format ros2 exclude each other")
    if args.hardware and args.record_format != "mcap":
        raise BadInputError(
            "--record-format ros2 needs run.mcap, which runs on the robot do not write"
        )
    if args.hardware and args.live:
        raise BadInputError("--live serves simulated runs; it does not run on the robot yet")
    if args.hardware:
        from testbench.cli.on_robot import run_on_robot

        return run_on_robot(args)
    from testbench.scenario import load_scenario

    path = Path(args.scenario)
    scenario = load_scenario(path, args.overrides)  # bad input fails before the heavy imports

    from testbench.cli.progress import ProgressLine, print_result_table
    from testbench.runner.api import run_scenario
    from testbench.runner.episode.run import RunConfig
    from testbench.runner.evaluation.expectations import exit_status

    live = None
    if args.live:
        from testbench.runner.recording.live import LiveConfig, check_port_free

        check_port_free(args.live_host, args.live_port)  # a taken port fails before the run
        live = LiveConfig(args.live_host, args.live_port, announce=_say_live)
    options = RunConfig(
        seed=args.seed, gui=args.gui, realtime=args.realtime, base=args.base or "sim"
    )
    line = ProgressLine(scenario.name, sys.stderr)
    try:
        result = run_scenario(
            scenario,
            options,
            Path(args.out) if args.out else None,
            record=not args.no_record,
            record_format=args.record_format,
            live=live,
            progress=line.update,
            source_text=path.read_text(encoding="utf-8"),
            overrides=args.overrides,
        )
    finally:
        line.close()
    print_result_table(result, sys.stdout)
    if args.record_format == "ros2" and result.out_dir:
        from testbench.runner.artefacts import ROS2_BAG_DIR

        _say_bag(Path(result.out_dir) / ROS2_BAG_DIR)
    return exit_status(scenario.expect, result)


def _say_bag(bag_dir: Path) -> None:
    if (bag_dir / "metadata.yaml").is_file():
        print(f"ROS 2 bag: {bag_dir} (ros2 bag play {bag_dir})")
    else:
        print(f"ROS 2 bag: not written (see the log above); run.mcap is in {bag_dir.parent}")


def _say_live(url: str) -> None:
    print(f"live view: {url} (Foxglove: Open connection > Foxglove WebSocket)", file=sys.stderr)
