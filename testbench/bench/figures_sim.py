"""Simulator figures: real-time factor of an episode, render rates, peak memory of an episode.

sim_rtf: simulated seconds per wall second (sim_rtf_cpu: per CPU second, less sensitive to other
load on the machine) for scenarios/hall.yaml with the camera at 5 Hz,
320x200, physics at 240 Hz, the robot following the scenario's reference path with a
proportional holonomic controller at 20 Hz (30 simulated s; 10 s with --quick).
render_fps_WxH: camera frames per wall second (TinyRenderer) from the hall's start pose.
peak_rss_mb_episode: peak resident memory of a fresh process that runs one such episode.
sim_rtf_agent: the same ratio for the flagship as a user runs it (`testbench run
scenarios/hall.yaml --no-record`, the GC-VLN agent, to the end of the episode); wall time from
the episode's start to its end (sim_rtf_agent_cpu: per CPU second), picture and start-up left out.
`python -m testbench.bench.figures_sim [--sim-s S]` runs one episode and prints its figures.
"""

from __future__ import annotations

import argparse
import json
import math
import resource
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

from gcvln.types import Pose2D, Twist
from testbench.robot_model import find_robot
from testbench.scenario.loader import load_scenario
from testbench.scenario.models import CameraConfig, PoseConfig
from testbench.sim.simulation import SensorConfig, Simulation
from testbench.world.layout import build_layout

HALL = Path(__file__).resolve().parents[2] / "scenarios" / "hall.yaml"
CONTROL_RATE_HZ = 20.0
CRUISE_M_S = 0.6
WAYPOINT_REACHED_M = 0.1


def _hall_simulation(
    width: int = 320, height: int = 200, rate_hz: float = 5.0
) -> tuple[Simulation, list[tuple[float, float]]]:
    scenario = load_scenario(HALL)
    if scenario.world is None:
        raise ValueError(f"{HALL} has no world")
    layout = build_layout(scenario.world)
    start = scenario.robot.start
    pose = Pose2D(float(start.at[0]), float(start.at[1]), math.radians(float(start.yaw)))
    sensors = SensorConfig(
        CameraConfig.model_validate(
            {"width": width, "height": height, "rate_hz": rate_hz, "depth_noise": True}
        ),
        PoseConfig(drift_per_m=scenario.sensors.pose.drift_per_m),
    )
    sim = Simulation(
        layout,
        find_robot(scenario.robot.model),
        pose,
        sensors,
        scenario.faults,
        scenario.seed,
        control_rate_hz=CONTROL_RATE_HZ,
    )
    path = [(float(x), float(y)) for x, y in (scenario.reference_path or [])]
    return sim, path


def _follow(pose: Pose2D, target: tuple[float, float]) -> Twist:
    """Holonomic P-controller toward a point: body-frame velocity at cruise speed."""
    dx, dy = target[0] - pose.x, target[1] - pose.y
    dist = math.hypot(dx, dy)
    speed = min(CRUISE_M_S, 1.5 * dist)
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    bx, by = (c * dx + s * dy) / max(dist, 1e-9), (-s * dx + c * dy) / max(dist, 1e-9)
    heading_err = math.atan2(by, bx)
    return Twist(speed * bx, speed * by, 1.0 * heading_err)


def run_episode(sim_s: float) -> dict[str, Any]:
    """One scripted hall episode; returns its timing and what happened."""
    sim, path = _hall_simulation()
    try:
        waypoints = list(path[1:]) or [(sim.true_pose().x + 5.0, sim.true_pose().y)]
        frames = 0
        wall0, cpu0 = time.perf_counter(), time.process_time()
        steps = round(sim_s * sim.physics_rate_hz)
        for _ in range(steps):
            if sim.is_control_step():
                reading = sim.read_pose()
                if reading is not None and waypoints:
                    odom_target = _to_odom(sim, waypoints[0])
                    if (
                        math.dist((reading.pose.x, reading.pose.y), odom_target)
                        < WAYPOINT_REACHED_M
                    ):
                        waypoints.pop(0)
                    sim.send(_follow(reading.pose, odom_target) if waypoints else Twist())
            sim.step()
            if sim.read_camera() is not None:
                frames += 1
        wall_s = time.perf_counter() - wall0
        cpu_s = time.process_time() - cpu0
        return {
            "sim_s": sim.now_s(),
            "wall_s": wall_s,
            "cpu_s": cpu_s,
            "frames": frames,
            "collisions": sim.collisions,
            "distance_m": sim.pose_sensor.distance_m,
        }
    finally:
        sim.close()


def _to_odom(sim: Simulation, xy: tuple[float, float]) -> tuple[float, float]:
    # The script knows the map (it is a benchmark driver, not an agent): world -> odom.
    start = sim.pose_sensor.start
    local = start.inverse().compose(Pose2D(xy[0], xy[1], 0.0))
    return (local.x, local.y)


def render_fps(width: int, height: int, frames: int) -> float:
    sim, _ = _hall_simulation(width, height)
    try:
        sim.render()  # warm-up
        t0 = time.perf_counter()
        for _ in range(frames):
            sim.render()
        return frames / (time.perf_counter() - t0)
    finally:
        sim.close()


def peak_rss_mb_episode(sim_s: float) -> float:
    """Peak RSS (MB) of a fresh interpreter running one episode (ru_maxrss, KiB on Linux)."""
    out = subprocess.run(
        [sys.executable, "-m", "testbench.bench.figures_sim", "--sim-s", str(sim_s)],
        capture_output=True,
        text=True,
        check=True,
        timeout=600,
    )
    return float(json.loads(out.stdout.strip().splitlines()[-1])["peak_rss_mb"])


def agent_episode() -> dict[str, float]:
    """The flagship with the GC-VLN agent, unrecorded, in this process: its timing."""
    import tempfile

    from testbench.runner.api import run

    with tempfile.TemporaryDirectory() as out:
        cpu0 = time.process_time()
        result = run(HALL, record=False, out_dir=out)
        cpu_s = time.process_time() - cpu0
    return {
        "sim_s": float(result.sim_time_s),
        "wall_s": float(result.wall_time_s),
        "cpu_s": cpu_s,
        "success": bool(result.success),
    }


def measure(quick: bool) -> dict[str, Any]:
    sim_s = 10.0 if quick else 30.0
    episode = run_episode(sim_s)
    agent = agent_episode()
    return {
        "sim_rtf_agent": round(agent["sim_s"] / agent["wall_s"], 2),
        # CPU time of the whole call (the picture included): a lower bound on an idle core's rate
        "sim_rtf_agent_cpu": round(agent["sim_s"] / agent["cpu_s"], 2),
        "sim_agent_episode_sim_s": round(agent["sim_s"], 2),
        "sim_agent_episode_success": agent["success"],
        "sim_rtf": round(episode["sim_s"] / episode["wall_s"], 2),
        # Simulated seconds per CPU second of this process: what sim_rtf is on an idle core.
        "sim_rtf_cpu": round(episode["sim_s"] / episode["cpu_s"], 2),
        "sim_episode_sim_s": episode["sim_s"],
        "sim_episode_frames": episode["frames"],
        "sim_episode_collisions": episode["collisions"],
        "sim_episode_distance_m": round(episode["distance_m"], 2),
        "render_fps_320x200": round(render_fps(320, 200, 20 if quick else 60), 1),
        "render_fps_640x400": round(render_fps(640, 400, 10 if quick else 30), 1),
        "peak_rss_mb_episode": round(peak_rss_mb_episode(sim_s), 1),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="Run one scripted hall episode; print figures.")
    parser.add_argument("--sim-s", type=float, default=30.0, help="simulated seconds")
    args = parser.parse_args(argv)
    episode = run_episode(args.sim_s)
    episode["rtf"] = episode["sim_s"] / episode["wall_s"]
    episode["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(json.dumps(episode))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
