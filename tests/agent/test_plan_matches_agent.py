"""`testbench plan` shows what the agent solves: the GC-VLN agent, given the plan's fully known
map as its map view and standing where each decision sends it, grows the same navigation tree
as `plan_scenario` on every library scenario (same branches, points and scores, same relaxed
nodes). The agent is built as a run builds it (K, sort, relaxation by its detector's
vocabulary, its own NodeSolver); only its map differs from a run."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import pytest

from gcvln.agent import GcvlnAgent
from gcvln.instruction import make_decomposer
from gcvln.perception import make_label_matcher
from gcvln.tree import Done, NavigationTree
from gcvln.types import Detection, Pose2D, RgbdFrame
from testbench.plan.known_map import KnownMapView, object_candidates
from testbench.plan.planner import plan_scenario
from testbench.scenario import load_scenario
from tests.conftest import SCENARIOS_DIR

LIBRARY = sorted(SCENARIOS_DIR.glob("*.yaml"))


class _Blind:
    """A detector that is never asked: the known map needs no frames."""

    def detect(self, frame: RgbdFrame, labels: Sequence[str]) -> list[Detection]:
        raise AssertionError("the known map needs no detector")


def _branches(tree: NavigationTree, count: int | None = None) -> list[tuple]:
    nodes = sorted(tree.nodes, key=lambda n: n.id)[:count]
    return [(n.id, n.node, n.parent, n.kind.value, n.xy, round(n.score, 9)) for n in nodes]


@pytest.mark.parametrize("path", LIBRARY, ids=[p.stem for p in LIBRARY])
def test_the_agent_on_a_known_map_solves_what_the_plan_shows(path: Path) -> None:
    scenario = load_scenario(path)
    config = scenario.agent_config()
    graph = make_decomposer(scenario.agent.decomposer).decompose(scenario.instruction)
    plan = plan_scenario(scenario, graph, config)

    matcher = make_label_matcher(config)
    view = KnownMapView(
        scenario.ground_truth(), object_candidates(scenario.layout()), matcher,
        config.rooms.margin_m,
    )  # fmt: skip
    agent = GcvlnAgent(
        scenario.instruction, scenario.robot_model().spec(), _Blind(), config, matcher,
        graph=graph, known_labels=view.labels, map_view=view,
    )  # fmt: skip
    yaw = math.radians(float(scenario.robot.start.yaw))
    pose = Pose2D(float(scenario.robot.start.at[0]), float(scenario.robot.start.at[1]), yaw)
    agent.start(pose, 0.0)
    assert agent.tree is not None
    decision = agent.search(pose)
    # The first stage: everything the agent solves before it first drives.
    first = len(agent.tree.nodes)
    assert first > 1
    assert _branches(agent.tree) == _branches(plan.tree, first)
    # Then on, arriving wherever each decision sends it (the plan does not drive).
    for _ in range(200):
        if isinstance(decision, Done):
            break
        decision = agent.search(Pose2D(decision.drive_xy[0], decision.drive_xy[1], yaw))
    assert isinstance(decision, Done)
    assert _branches(agent.tree) == _branches(plan.tree)
    assert decision.reason == plan.done.reason
    assert agent.k.constraints == plan.k.constraints  # the same nodes relaxed
