"""The scenario's agent on the robot, built without ground truth (no world, no simulator)."""

from __future__ import annotations

from gcvln.config import AgentConfig
from gcvln.ports import Agent, Detector, LabelMatcher
from testbench.errors import BadInputError
from testbench.robot_model import RobotModel
from testbench.runner.on_robot.task import Task, reference_path_odom
from testbench.scenario import Scenario

PERCEIVING_KINDS = ("gcvln", "landmark")


def needs_detector(scenario: Scenario) -> bool:
    """Whether the scenario's agent perceives (and so needs the config's detector)."""
    return scenario.agent.kind in PERCEIVING_KINDS


def label_matcher(scenario: Scenario, config: AgentConfig) -> LabelMatcher:
    """The agent config's label matcher; BadInputError (exit 2) when it cannot be made (an
    embedding matcher without its extra, say)."""
    from gcvln.errors import GcvlnError
    from gcvln.perception import make_label_matcher

    try:
        return make_label_matcher(config)
    except GcvlnError as exc:
        raise BadInputError(f"{scenario.name}: on the robot: {exc}") from exc


def build_on_robot_agent(
    scenario: Scenario,
    robot: RobotModel,
    config: AgentConfig,
    detector: Detector | None = None,
    matcher: LabelMatcher | None = None,
) -> Agent:
    """The scenario's agent without ground truth; BadInputError (exit 2) when it cannot run.

    reference: drives the scenario's reference_path (start frame), refused without one.
    gcvln / landmark: GcvlnAgent / LandmarkAgent with `detector` (refused without one), the
    label matcher of the agent config (or `matcher`), the scenario's ablation unless
    agent.params names one, the budget config.budget_fraction of the scenario's limits, and the
    detector's closed vocabulary as known labels when it has one (`class_names`; None for an
    open-vocabulary server)."""
    kind = scenario.agent.kind
    task = Task.from_scenario(scenario)
    if kind == "reference":
        if not task.reference_path_xy:
            raise BadInputError(
                f"{scenario.name}: agent kind 'reference' on the robot needs the scenario's"
                " reference_path (in the start frame): there is no world to plan one on"
            )
        from testbench.agents.reference import ReferenceAgent

        return ReferenceAgent(reference_path_odom(task), robot.spec())
    if kind not in PERCEIVING_KINDS:
        raise BadInputError(f"{scenario.name}: on the robot: agent kind '{kind}' is not available")
    if detector is None:
        raise BadInputError(
            f"{scenario.name}: on the robot: agent '{kind}' needs a detector: add a `detector:`"
            " block (backend: http or torchscript) to the hardware config"
        )
    return _perceiving_agent(kind, scenario, robot, config, detector, matcher)


def _perceiving_agent(
    kind: str,
    scenario: Scenario,
    robot: RobotModel,
    config: AgentConfig,
    detector: Detector,
    matcher: LabelMatcher | None,
) -> Agent:
    from testbench.agents.factory import perceiving_agent

    matcher = matcher or label_matcher(scenario, config)
    known_labels = getattr(detector, "class_names", None)
    return perceiving_agent(
        kind, scenario, robot, config, detector, matcher, known_labels, "on the robot"
    )


__all__ = ["PERCEIVING_KINDS", "build_on_robot_agent", "label_matcher", "needs_detector"]
