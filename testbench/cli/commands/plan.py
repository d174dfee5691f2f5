"""`testbench plan`: the method on a scenario's fully known map, no driving; writes plan.png."""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import TYPE_CHECKING

from testbench.cli.options import add_set_option
from testbench.errors import BadInputError

if TYPE_CHECKING:
    from gcvln.instruction.graph import InstructionGraph
    from testbench.plan.planner import PlanResult

NAME = "plan"
HELP = "solve a scenario's instruction on its known map (no driving) and draw plan.png"
ORDER = 40


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scenario", metavar="SCENARIO", help="scenario file (testbench/v1)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument(
        "--out", metavar="DIR", help="output folder (default runs/plan-<name>-<time>/)"
    )
    parser.add_argument(
        "--graph",
        metavar="FILE",
        help="instruction graph (the paper's stage JSON, or `testbench decompose` output) instead"
        " of decomposing the instruction",
    )
    add_set_option(parser, "override a scenario key, e.g. agent.params.near_distance_m=1.5")


def _load_graph(path: str) -> InstructionGraph:
    """The paper's stage JSON, or `testbench decompose`'s output ({"instruction", "graph",
    "error"}) as it is."""
    from gcvln.errors import InstructionError
    from gcvln.instruction.graph import InstructionGraph

    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise BadInputError(f"cannot read the graph file {path}: {exc.strerror}") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise BadInputError(f"{path}:{exc.lineno}: not JSON ({exc.msg})") from None
    if isinstance(data, dict) and {"instruction", "graph", "error"} >= data.keys() >= {"graph"}:
        if data.get("error"):
            raise BadInputError(f"{path}: the decomposition failed: {data['error']}")
        text = json.dumps(data["graph"])
    try:
        return InstructionGraph.from_json(text)
    except InstructionError as exc:
        raise BadInputError(f"{path}: {exc}") from None


def run(args: argparse.Namespace) -> int:
    from gcvln.errors import GcvlnError
    from testbench.plan.figure import draw_plan
    from testbench.plan.planner import plan_scenario
    from testbench.runner.api import default_out_dir
    from testbench.scenario import load_scenario

    scenario = load_scenario(Path(args.scenario), args.overrides)
    if scenario.world is None:
        raise BadInputError(f"scenario '{scenario.name}' has no world: there is no map to plan on")
    if args.graph:
        graph = _load_graph(args.graph)
    else:
        from gcvln.instruction.factory import make_decomposer

        try:
            graph = make_decomposer(scenario.agent.decomposer).decompose(scenario.instruction)
        except GcvlnError as exc:
            raise BadInputError(f"cannot decompose the instruction: {exc}") from None
    result = plan_scenario(scenario, graph)
    out = Path(args.out) if args.out else default_out_dir(scenario.name, prefix="plan-")
    out.mkdir(parents=True, exist_ok=True)
    picture = draw_plan(
        result,
        scenario.layout(),
        scenario.ground_truth(),
        scenario.instruction,
        math.radians(float(scenario.robot.start.yaw)),
        out / "plan.png",
    )
    data = result.to_json()
    (out / "plan.json").write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    if args.json:
        print(json.dumps(data))
    else:
        _summary(result, picture)
    return 0 if result.success else 1


def _summary(result: PlanResult, picture: Path) -> None:
    print(f"plan {result.scenario}")
    print(f"  order       {' '.join(result.order)}")
    print("  waypoints   " + "  ".join(f"({x:.2f}, {y:.2f})" for x, y in result.waypoints))
    back = sum(1 for e in result.tree.events if e.kind == "backtrack")
    print(
        f"  tree        {len(result.tree.nodes) - 1} branches, {back} backtracks, "
        f"{result.tree.expansions} expansions, stop: {result.done.reason}"
    )
    for name, why in sorted(result.relaxed.items()):
        print(f"  relaxed     {name}: {why}")
    dist = (
        f"{result.goal_distance_m:.2f} m ({result.goal_distance_kind})"
        if math.isfinite(result.goal_distance_m)
        else "unreachable"
    )
    verdict = "within" if result.success else "outside"
    print(f"  goal        {dist}, {verdict} the {result.goal_radius_m:g} m radius")
    print(f"  picture     {picture}")
