"""`testbench export RUN.mcap --ros2 OUT_DIR`: a recording as a ROS 2 bag (MCAP storage, CDR)."""

from __future__ import annotations

import argparse
from pathlib import Path

from testbench.cli.options import add_recording_argument
from testbench.errors import BadInputError

NAME = "export"
HELP = "convert a run.mcap recording into a ROS 2 bag (`ros2 bag play OUT_DIR`)"
ORDER = 45


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from testbench.runner.ros2.message_types import DEFAULT_DISTRO, DISTROS

    add_recording_argument(parser)
    parser.add_argument(
        "--ros2",
        metavar="OUT_DIR",
        type=Path,
        required=True,
        help="write a rosbag2 folder here (metadata.yaml + MCAP); it must not exist or be empty",
    )
    parser.add_argument(
        "--ros-distro",
        choices=DISTROS,
        default=DEFAULT_DISTRO,
        help=f"whose message definitions the bag carries (default {DEFAULT_DISTRO})",
    )
    parser.add_argument(
        "--no-reference-path",
        action="store_true",
        help="do not rebuild the scenario's reference path for /path/reference",
    )


def run(args: argparse.Namespace) -> int:
    from testbench.runner.ros2.export import export_ros2

    if args.ros2.resolve() == args.recording.resolve():
        raise BadInputError("--ros2 must name a folder, not the recording itself")
    output = export_ros2(
        args.recording,
        args.ros2,
        distro=args.ros_distro,
        reference_path=not args.no_reference_path,
    )
    width = max((len(t) for t in output.message_counts), default=5)
    print(f"{'topic':<{width}}  {'messages':>8}  type")
    for topic in sorted(output.message_counts):
        print(f"{topic:<{width}}  {output.message_counts[topic]:>8}  {output.types[topic]}")
    for reason, count in sorted(output.skipped.items()):
        print(f"not exported: {count} x {reason}")
    print(f"wrote {output.out_dir} (play it with: ros2 bag play {output.out_dir})")
    return 0
