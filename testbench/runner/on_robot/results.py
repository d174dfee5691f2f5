"""What an on-robot run leaves behind: result.json, trace.json and the exit status."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from testbench.hal.stop_path import STOP_SIGNALS, signal_exit_status
from testbench.runner.episode.run import EpisodeTrace, RunConfig, episode_result
from testbench.runner.evaluation.expectations import EXIT_FAULT, exit_status
from testbench.runner.evaluation.result import Result
from testbench.runner.on_robot.task import OdomContext, Task
from testbench.runner.on_robot.trace import DriveTrace
from testbench.scenario import Scenario

EXIT_BAD_INPUT, EXIT_SIGINT, EXIT_SIGTERM = 2, 130, 143
# 128 + signum for every stop signal: SIGINT 130, SIGTERM 143, SIGHUP 129, SIGQUIT 131.
SIGNAL_EXIT = {s.name: signal_exit_status(s.name) for s in STOP_SIGNALS}
METRICS_NOTE = (
    "on the robot: path = pose-source trace in the start frame (odom origin = robot.start);"
    " ne/osr = Euclidean distance to the goal in that frame (no geodesic without a world);"
    " collisions not measured"
)


def on_robot_result(
    scenario: Scenario,
    task: Task,
    trace: DriveTrace,
    base_kind: str,
    wall_time_s: float,
    seed: int | None = None,
) -> Result:
    """result.json's Result from the pose trace (start frame); see METRICS_NOTE.

    The simulated runner's metrics and expectations, with the Euclidean goal distance of an
    OdomContext in place of the world's geodesic; `seed` defaults to the scenario's."""
    ctx = OdomContext.from_task(scenario, task, seed)
    episode_trace = EpisodeTrace(
        path_xy=[(float(x), float(y)) for x, y in trace.path_xy],
        stamps_s=list(trace.stamps_s),
        planning_ms=list(trace.planning_ms),
        stop_reason=trace.stop_reason,
        fault=trace.fault,
        agent_stopped=trace.agent_stopped,
        events=trace.events,
        agent_state=trace.agent_state,
    )
    result = episode_result(
        scenario,
        ctx.seed,
        ctx,  # type: ignore[arg-type]
        episode_trace,
        0,
        trace.duration_s,
        wall_time_s,
        RunConfig(base=base_kind),
    )
    result.sim_rtf = 1.0  # the robot runs on the wall clock
    return result


def result_json(result: Result, trace: DriveTrace, hardware_file: str) -> dict[str, Any]:
    """result.json on the robot: the simulation's keys plus how the figures were obtained."""
    data = result.to_json_dict()
    data.update(
        mode="hardware",
        hardware_config=hardware_file,
        metrics_note=METRICS_NOTE,
        ne_kind="euclidean",
        collisions_measured=False,
        interrupted_by=trace.interrupted_by,
        control_steps=trace.control_steps,
        control_overruns=trace.overruns,
        pose_readings=trace.pose_readings,
        camera_frames=trace.camera_frames,
        held_still_steps=trace.held_still_steps,
        settle_s=trace.settle_s,
    )
    return data


def write_outputs(out: Path, result: Result, trace: DriveTrace, hardware_file: str) -> None:
    """DIR/result.json (result_json) and DIR/trace.json (the poses, start frame)."""
    out.mkdir(parents=True, exist_ok=True)
    data = result_json(result, trace, hardware_file)
    (out / "result.json").write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")
    rows = [
        {"t_s": round(t, 4), "x": round(p.x, 4), "y": round(p.y, 4), "yaw": round(p.yaw, 5)}
        for t, p in zip(trace.stamps_s, trace.poses, strict=True)
    ]
    (out / "trace.json").write_text(json.dumps({"frame": "start", "poses": rows}) + "\n")


def exit_code(scenario: Scenario, result: Result, trace: DriveTrace) -> int:
    """128 + signum after a stop signal (130 SIGINT, 143 SIGTERM, 129 SIGHUP, 131 SIGQUIT),
    3 after a fault, else the expectation's 0 / 1."""
    if trace.interrupted_by is not None:
        return SIGNAL_EXIT.get(trace.interrupted_by, EXIT_SIGINT)
    return exit_status(scenario.expect, result)


__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_FAULT",
    "EXIT_SIGINT",
    "EXIT_SIGTERM",
    "METRICS_NOTE",
    "SIGNAL_EXIT",
    "exit_code",
    "on_robot_result",
    "result_json",
    "write_outputs",
]
