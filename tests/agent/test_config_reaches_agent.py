"""`--set agent.params.GROUP.FIELD=...` (and a flat name) reaches the agent a run builds: one
field of every group, read back from the built agent's parts, and the speed cap observed in
the commands its navigator gives."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from gcvln.agent import GcvlnAgent
from gcvln.types import Detection, Pose2D, RgbdFrame
from testbench.agents.factory import perceiving_agent
from testbench.scenario import Scenario, load_scenario
from tests.conftest import SCENARIOS_DIR

HALL = SCENARIOS_DIR / "hall.yaml"
SETS = [
    "agent.params.navigator.max_linear_speed_m_s=0.3",
    "agent.params.solver.r_max_m=5.0",
    "agent.params.tree.max_expansions=7",
    "agent.params.perception.map_cell_m=0.1",
    "agent.params.scan.views=6",
    "agent.params.rooms.margin_m=1.5",
    "agent.params.budget.fraction=0.5",
    "agent.params.exclusion_radius_m=0.8",  # a flat name, as before the groups
]


class _Blind:
    def detect(self, frame: RgbdFrame, labels: Sequence[str]) -> list[Detection]:
        return []


def _agent(scenario: Scenario) -> GcvlnAgent:
    agent = perceiving_agent(
        "gcvln", scenario, scenario.robot_model(), scenario.agent_config(), _Blind()
    )
    assert isinstance(agent, GcvlnAgent)
    return agent


def _top_speed(agent: GcvlnAgent, seconds: float = 6.0, rate_hz: float = 20.0) -> float:
    """The fastest command the agent's navigator gives along a straight 10 m path, the pose
    following each command exactly."""
    follower = agent.nav.follower
    path = np.stack([np.linspace(0.0, 10.0, 201), np.zeros(201)], axis=1)
    pose, fastest = Pose2D(), 0.0
    for i in range(int(seconds * rate_hz)):
        cmd = follower.command(pose, path, i / rate_hz)
        fastest = max(fastest, math.hypot(cmd.vx, cmd.vy))
        pose = Pose2D(pose.x + cmd.vx / rate_hz, pose.y + cmd.vy / rate_hz, pose.yaw)
    return fastest


def test_one_field_of_every_group_reaches_the_built_agent() -> None:
    scenario = load_scenario(HALL, SETS)
    agent = _agent(scenario)
    cfg = agent.config
    assert cfg.navigator.max_linear_speed_m_s == 0.3
    assert agent.nav.follower.top_speed_m_s == 0.3
    assert agent.node_solver.config.solver.r_max_m == 5.0
    assert agent.node_solver.config.solver.exclusion_radius_m == 0.8
    assert agent.perception.map.grid.params.cell_m == 0.1
    assert agent.scan.views == 6
    assert agent.node_solver.view.room_margin_m == 1.5
    assert scenario.limits.time_s is not None
    assert agent.budget.time_s == 0.5 * scenario.limits.time_s
    agent.start(Pose2D(), 0.0)
    assert agent.tree is not None and agent.tree.config.tree.max_expansions == 7


def test_the_speed_cap_is_what_the_navigator_commands() -> None:
    capped = _top_speed(_agent(load_scenario(HALL, SETS[:1])))
    free = _top_speed(_agent(load_scenario(HALL)))
    assert 0.29 <= capped <= 0.3 + 1e-9
    assert free > 0.5  # the robot's own limit (0.8 m/s) is reached without the cap
