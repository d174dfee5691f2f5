"""`testbench plan` on the scenario library: the method on each fully known map puts its last
waypoint inside the goal radius wherever the goal is meant to be reached."""

from __future__ import annotations

from pathlib import Path

import pytest

from gcvln.instruction import make_decomposer
from testbench.plan.planner import plan_scenario
from testbench.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]
# Every scenario whose goal is meant to be reached: those that expect success and the agent's
# known failures (no expect); not the deliberate give-up and fault scenarios.
SUCCESS = [
    p
    for p in sorted((ROOT / "scenarios").glob("*.yaml"))
    if (e := load_scenario(p).expect) is None or e.success
]


# map_lab: "go into the office on your left": the lab's desk marks it an office as much as the
# office's bookshelf does (rooms as map regions, named by their markers); the plan enters the
# lab first and its stop by the sofa, approached from there, is 1.10 m from the goal (radius
# 1.0). The driving run succeeds. (hallway_second_door, once a miss here, is reached since
# "the foot of the bed" names the bed's end away from its wall: solver.object_side.)
# kitchen: "stop at the far end of the table": with the shorter drive measured along the map
# (solver.tie_break_along_map) the plan's stop beyond the table's far end is 1.08 m from the
# goal (radius 1.0; 0.98 m with the straight line). Its driving run succeeds.
KNOWN_MAP_MISSES = {
    "kitchen": "the stop beyond the table's far end is 1.08 m from the goal (radius 1.0)",
    "map_lab": "the lab's desk names it an office too: the stop by the sofa is 1.10 m away",
}
CASES = [
    pytest.param(
        p,
        id=p.stem,
        marks=[pytest.mark.xfail(reason=KNOWN_MAP_MISSES[p.stem], strict=True)]
        if p.stem in KNOWN_MAP_MISSES
        else [],
    )
    for p in SUCCESS
]


@pytest.mark.parametrize("path", CASES)
def test_plan_reaches_the_goal(path: Path) -> None:
    scenario = load_scenario(path)
    graph = make_decomposer(scenario.agent.decomposer).decompose(scenario.instruction)
    result = plan_scenario(scenario, graph)
    assert result.goal_distance_m <= result.goal_radius_m, (
        f"final {result.waypoints[-1]} is {result.goal_distance_m:.2f} m "
        f"({result.goal_distance_kind}) from the goal, radius {result.goal_radius_m} m"
    )
