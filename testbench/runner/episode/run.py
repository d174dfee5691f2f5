"""One episode: world, sensors, base (HAL), agent; physics, control and camera at their rates.

Time is simulated (240 Hz physics, 20 Hz control, the camera at its own rate); with
`realtime` the loop is paced to the wall clock. The agent sees only its ports (pose in the
odom frame, camera frames, base state); ground truth is used for metrics alone.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gcvln.config import AgentConfig
from gcvln.ports import Agent
from testbench.robot_model import RobotModel, find_robot
from testbench.runner.control_loop import LoopLimits, LoopTrace, Progress, run_control_loop
from testbench.runner.episode.context import EpisodeContext, build_context
from testbench.runner.episode.failure_inputs import agent_events, agent_state, failure_facts
from testbench.runner.episode.steps import SimulatedSteps
from testbench.runner.evaluation.expectations import unmet_expectations
from testbench.runner.evaluation.failure import classify_failure
from testbench.runner.evaluation.metrics import episode_metrics
from testbench.runner.evaluation.result import Result
from testbench.scenario import Scenario
from testbench.sim.simulation import SensorConfig, Simulation

log = logging.getLogger(__name__)

CONTROL_RATE_HZ = 20.0


@dataclass(frozen=True)
class RunConfig:
    """How to run an episode (the `testbench run` flags that are not scenario overrides)."""

    seed: int | None = None
    gui: bool = False
    realtime: bool = False
    record_path: Path | None = None
    base: str = "sim"
    control_rate_hz: float = CONTROL_RATE_HZ
    # render every camera frame in colour whether or not anything reads it (as before the
    # camera rendered only what the run needs; the throughput bench's `_full_render` figures)
    full_render: bool = False


@dataclass
class EpisodeTrace(LoopTrace):
    """What happened, in the world frame: for metrics, pictures and recordings."""

    path_xy: list[tuple[float, float]] = field(default_factory=list)
    # one (world x, y, what was hit) per counted collision, where the contact began
    collisions: list[tuple[float, float, str]] = field(default_factory=list)

    def record(self, t_s: float, place: Any) -> None:
        self.path_xy.append(place)
        self.stamps_s.append(t_s)

    def last_xy(self) -> tuple[float, float]:
        return self.path_xy[-1]


def run_episode(
    scenario: Scenario,
    options: RunConfig | None = None,
    progress: Callable[[Progress], None] | None = None,
    recorder_factory: Callable[[EpisodeContext, Simulation, Any, Any], Any] | None = None,
) -> tuple[Result, EpisodeTrace, EpisodeContext]:
    """Run one scenario to its end and return its result, trace and context."""
    options = options or RunConfig()
    seed = scenario.seed if options.seed is None else int(options.seed)
    robot: RobotModel = find_robot(scenario.robot.model)
    ctx = build_context(scenario, robot, seed)
    config = AgentConfig(seed=seed).with_params(scenario.agent.params)
    wall_start = time.perf_counter()
    trace = EpisodeTrace()
    sim = Simulation(
        ctx.layout,
        robot,
        ctx.start,
        SensorConfig.from_scenario(scenario.sensors),
        scenario.faults,
        seed=seed,
        gui=options.gui,
        control_rate_hz=options.control_rate_hz,
    )
    recorder = None
    try:
        from testbench.runner.episode.agent_setup import build_agent
        from testbench.runner.episode.base_link import open_episode_base

        base = open_episode_base(options.base, sim, robot, ctx, seed)
        agent = build_agent(scenario, ctx, robot, config, sim)
        recorder = recorder_factory(ctx, sim, base, agent) if recorder_factory else None
        try:
            _loop(scenario, sim, base, agent, ctx, config, options, trace, progress, recorder)
            solves = getattr(agent, "planning_ms", None)
            if solves:  # the agent's own solve times, rather than every control step's
                trace.planning_ms = [float(v) for v in solves]
        finally:
            base.close()
            trace.events, trace.agent_state = agent_events(agent), agent_state(agent)
    finally:
        sim_time_s = sim.now_s()
        collisions = sim.collisions
        for index in range(collisions):
            _, hit_pose, other = sim.collision(index)
            trace.collisions.append((hit_pose.x, hit_pose.y, other))
        stats = sim.detector_stats
        faults = sim.faults.report(sim_time_s)
        sim.close()
    wall_time_s = time.perf_counter() - wall_start
    result = episode_result(
        scenario, seed, ctx, trace, collisions, sim_time_s, wall_time_s, options
    )
    if stats is not None:
        result.detector_stats = stats.to_json()
    result.faults = faults
    if recorder is not None:
        recorder.finish(result, trace)
    return result, trace, ctx


def _loop(
    scenario: Scenario,
    sim: Simulation,
    base: Any,
    agent: Agent,
    ctx: EpisodeContext,
    config: AgentConfig,
    options: RunConfig,
    trace: EpisodeTrace,
    progress: Callable[[Progress], None] | None,
    recorder: Any,
) -> None:
    trace.record(0.0, (float(ctx.start.xy[0]), float(ctx.start.xy[1])))
    needs_camera = bool(getattr(agent, "needs_camera", True)) or recorder is not None
    if not options.full_render:
        _render_only_what_is_read(sim, agent, recorder, needs_camera)
    steps = SimulatedSteps(sim, base, agent, needs_camera, recorder, options.realtime)
    limits = LoopLimits(scenario.limits.time_s, scenario.limits.distance_m, config.sensor_timeout_s)
    run_control_loop(
        steps,
        agent,
        trace,
        limits,
        lambda xy: float(ctx.goal_distance(np.asarray(xy, dtype=float)[None, :])[0]),
        progress,
    )


def _render_only_what_is_read(sim: Simulation, agent: Agent, recorder: Any, needs: bool) -> None:
    """No frames when nothing reads them (the reference agent, unrecorded); no colour image
    when no recording and the agent's detector declares it works without one
    (`uses_color = False`, as the segmentation detector does). Depth, segmentation and every
    random draw stay as they were, so results do not change."""
    if not needs:
        sim.stop_rendering()
    perception = getattr(agent, "perception", None)
    detector = getattr(perception, "detector", None)
    sim.camera.color = recorder is not None or bool(getattr(detector, "uses_color", True))


def episode_result(
    scenario: Scenario,
    seed: int,
    ctx: EpisodeContext,
    trace: EpisodeTrace,
    collisions: int,
    sim_time_s: float,
    wall_time_s: float,
    options: RunConfig,
) -> Result:
    """The Result of an episode from its trace (world frame) and ground truth in `ctx`; the
    on-robot runner builds its result.json through this too."""
    path = np.asarray(trace.path_xy, dtype=float)
    metrics = episode_metrics(
        path,
        ctx.reference_path_xy,
        ctx.goal_distance,
        ctx.shortest_path_m,
        scenario.goal.radius,
        trace.agent_stopped,
        collisions,
    )
    planning = np.asarray(trace.planning_ms or [0.0])
    result = Result(
        scenario=scenario.name,
        seed=seed,
        **metrics.as_dict(),
        stop_reason=trace.stop_reason,
        sim_time_s=round(sim_time_s, 6),
        wall_time_s=wall_time_s,
        planning_ms_median=float(np.median(planning)),
        planning_ms_p95=float(np.percentile(planning, 95)),
        agent=scenario.agent.kind,
        ablation=str(getattr(scenario.agent.ablation, "value", scenario.agent.ablation)),
        base=options.base,
        shortest_path_m=ctx.shortest_path_m,
        goal_radius_m=scenario.goal.radius,
        final_xy=[float(path[-1, 0]), float(path[-1, 1])],
        sim_rtf=sim_time_s / wall_time_s if wall_time_s > 0 else 0.0,
        fault=trace.fault,
    )
    result.failure = classify_failure(
        result.to_json_dict(),
        trace.events,
        trace.agent_state,
        failure_facts(ctx, trace.path_xy, trace.stamps_s),
    )
    failures = unmet_expectations(scenario.expect, result)
    result.expect_met = not failures
    result.expect_failures = failures
    if not math.isfinite(result.ne):
        log.warning("the robot ended where the goal is unreachable on the ground-truth map")
    return result


__all__ = ["EpisodeTrace", "Progress", "RunConfig", "episode_result", "run_episode"]
