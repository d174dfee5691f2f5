"""The agent of one episode in simulation, as the scenario's `agent.kind` asks for.

The reference agent drives the scenario's reference path (or the same geodesic with some
clearance), given in the odom frame; the perceiving agents get the simulated detector
(testbench.agents.factory).
"""

from __future__ import annotations

import numpy as np

from gcvln.config import AgentConfig
from gcvln.ports import Agent
from gcvln.types import FloatArray
from testbench.agents.factory import sim_perceiving_agent
from testbench.errors import BadInputError
from testbench.robot_model import RobotModel
from testbench.runner.episode.context import EpisodeContext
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
        return sim_perceiving_agent(kind, scenario, robot, config, sim)
    raise BadInputError(f"agent kind '{kind}' is not available yet in this build")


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
