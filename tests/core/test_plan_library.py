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


# On the known map the agent's reachable domain connects through the 0.8 m gap between the bed
# and the wardrobe (connectivity takes the footprint radius less one cell, for door posts a
# camera map draws a cell too thick), and the stop beside the bed's far side scores best; the
# local planner, which inflates by the full radius, cannot drive there. (In the library suite
# the agent's own map does not offer that point: its hallway_second_door run succeeds.)
# map_lab: "go into the office on your left": the lab's desk marks it an office as much as the
# office's bookshelf does (rooms as map regions, named by their markers); the plan enters the
# lab first and its stop by the sofa, approached from there, is 1.10 m from the goal (radius
# 1.0). The driving run succeeds.
KNOWN_MAP_MISSES = {
    "hallway_second_door": "P1 stops between the bed and the wardrobe, 2.3 m from the goal",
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
