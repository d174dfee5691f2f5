"""Build the perceiving agents (GC-VLN, the landmark baseline) over a detector.

The runner builds an episode's agent (testbench.runner.episode.agent_setup); this module knows how
GC-VLN and the baseline are put together from a scenario, in simulation or on the robot.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

from gcvln.config import AgentConfig
from gcvln.ports import Agent, Detector, LabelMatcher
from testbench.errors import BadInputError
from testbench.robot_model import RobotModel
from testbench.scenario import Scenario
from testbench.sim.simulation import Simulation


def sim_perceiving_agent(
    kind: str,
    scenario: Scenario,
    robot: RobotModel,
    config: AgentConfig,
    sim: Simulation | None,
) -> Agent:
    """GC-VLN or the landmark baseline in simulation: the segmentation detector (with the
    scenario's faults) and the asset catalogue as its closed vocabulary."""
    from gcvln.perception import make_label_matcher
    from testbench.world.assets import default_catalogue

    if sim is None:
        raise BadInputError(f"agent '{kind}' needs a detector: run it in simulation")
    matcher = make_label_matcher(config)
    from testbench.agents.sim_detector import FaultedSegmentationDetector

    detector = FaultedSegmentationDetector(sim, matcher.matches, matcher)
    # The catalogue is the simulated detector's closed vocabulary (every class it could ever
    # report), not the objects of this world.
    return perceiving_agent(
        kind, scenario, robot, config, detector, matcher, default_catalogue().labels
    )


def perceiving_agent(
    kind: str,
    scenario: Scenario,
    robot: RobotModel,
    config: AgentConfig,
    detector: Detector,
    matcher: LabelMatcher | None = None,
    known_labels: Sequence[str] | None = None,
    where: str = "",
) -> Agent:
    """GcvlnAgent (kind 'gcvln') or LandmarkAgent ('landmark') over `detector`, with no ground
    truth: the instruction, the config (the scenario's ablation applied unless agent.params
    names one), the robot's spec, the label matcher (default: the config's), the budget
    (config.budget.fraction of the scenario's limits) and the detector's closed vocabulary
    `known_labels` (None for an open-vocabulary detector). `where` prefixes error messages
    ("on the robot"). BadInputError (exit 2) when the agent cannot be built."""
    from gcvln.agent import Budget, GcvlnAgent, LandmarkAgent
    from gcvln.errors import GcvlnError
    from gcvln.perception import make_label_matcher

    prefix = f"{scenario.name}: {where + ': ' if where else ''}"
    if "ablation" not in scenario.agent.params:
        config = replace(config, ablation=scenario.agent.ablation)
    spec = robot.spec()
    try:
        matcher = matcher or make_label_matcher(config)
        budget = Budget.from_limits(
            scenario.limits.time_s, scenario.limits.distance_m, config.budget.fraction
        )
        if kind == "landmark":
            return LandmarkAgent(
                scenario.instruction, spec, detector, config, matcher,
                scenario.agent.decomposer, budget,
            )  # fmt: skip
        if kind != "gcvln":
            raise BadInputError(f"{prefix}agent kind '{kind}' does not perceive")
        return GcvlnAgent(
            scenario.instruction, spec, detector, config, matcher, scenario.agent.decomposer,
            budget, known_labels,
        )  # fmt: skip
    except GcvlnError as exc:
        raise BadInputError(f"{prefix}{exc}") from exc
