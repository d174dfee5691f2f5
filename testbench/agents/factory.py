"""Build the agent a scenario asks for (`agent.kind`)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from gcvln.config import AgentConfig
from gcvln.ports import Agent, Detector, LabelMatcher
from gcvln.types import FloatArray
from testbench.errors import BadInputError
from testbench.robot_model import RobotModel
from testbench.runner.context import EpisodeContext
from testbench.scenario import Scenario
from testbench.sim.simulation import Simulation


def build_agent(
    scenario: Scenario,
    ctx: EpisodeContext,
    robot: RobotModel,
    config: AgentConfig,
    sim: Simulation | None = None,
) -> Agent:
    """The agent of `scenario.agent.kind`. `sim` gives simulated perception (the segmentation
    detector and its faults); on the robot it is None and real detectors are used."""
    kind = scenario.agent.kind
    if kind == "reference":
        from testbench.agents.reference import ReferenceAgent

        return ReferenceAgent(
            ctx.world_to_odom(_reference_route(scenario, ctx, robot)), robot.spec()
        )
    if kind in ("gcvln", "landmark"):
        return _perceiving_agent(kind, scenario, robot, config, sim)
    raise BadInputError(f"agent kind '{kind}' is not available yet in this build")


def _perceiving_agent(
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

    detector = FaultedSegmentationDetector(sim, matcher.matches)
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


# The default reference path hugs obstacles at exactly the footprint radius; the reference
# agent drives the same geodesic with this much extra clearance so it does not brush them.
REFERENCE_CLEARANCE_MARGIN_M = 0.12
REFERENCE_CORRIDOR_M = 0.6


def _reference_route(scenario: Scenario, ctx: EpisodeContext, robot: RobotModel) -> FloatArray:
    """The path the reference agent drives (world frame): the scenario's own reference path,
    or the same geodesic with a clearance margin, kept within a corridor around it (so it
    takes the same way round every obstacle), when the scenario gives none."""
    if scenario.reference_path:
        return ctx.reference_path_xy
    from scipy import ndimage

    from testbench.world.ground_truth import GroundTruth, ground_truth

    radius = robot.geometry.footprint_radius_m + REFERENCE_CLEARANCE_MARGIN_M
    margin = ground_truth(ctx.layout, radius)
    frame = margin.frame
    on_path = np.zeros(frame.shape, dtype=bool)
    for a, b in zip(ctx.reference_path_xy[:-1], ctx.reference_path_xy[1:], strict=True):
        n = max(int(np.linalg.norm(b - a) / (frame.cell_m / 2)) + 2, 2)
        cells = frame.to_cell(np.linspace(a, b, n))
        inside = frame.inside(cells)
        on_path[cells[inside, 0], cells[inside, 1]] = True
    corridor = ndimage.distance_transform_edt(~on_path) * frame.cell_m <= REFERENCE_CORRIDOR_M
    narrowed = GroundTruth(frame, margin.occupied, margin.blocked | ~corridor, radius)
    start = (ctx.start.x, ctx.start.y)
    goal = (float(ctx.goal_xy[0]), float(ctx.goal_xy[1]))
    route = narrowed.shortest_path(start, goal)
    return np.asarray(route, dtype=float) if route else ctx.reference_path_xy
