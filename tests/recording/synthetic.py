"""Synthetic episodes for the recording tests: a straight-ish drive with rendered-like images."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from gcvln.geometry.grid import GridFrame
from gcvln.types import CameraIntrinsics, Pose2D, Pose3D, RgbdFrame, Twist
from testbench.runner.recording.recorder import (
    Backtrack,
    EpisodeRecorder,
    ObjectMark,
    PlanSnapshot,
    PlanWaypoint,
    RecorderConfig,
    matrix_quaternion,
    pose2d_matrix,
)

SCENARIO_YAML = """\
format: testbench/v1
name: synthetic_hall
seed: 3
world:
  rooms:
    - {name: hall, min: [0, 0], max: [12, 4]}
    - {name: lounge, min: [12, 0], max: [18, 8]}
  doors:
    - {at: [12, 2], width: 1.0}
  objects:
    - {class: sofa, at: [16, 6.5], yaw: 180}
robot:
  model: hexmove_trigger_a
  start: {at: [1, 2], yaw: 0}
instruction: Walk down the hall, go through the door and stop next to the sofa.
goal:
  at: [16, 5.5]
  radius: 1.0
"""

CAMERA = CameraIntrinsics.from_hfov(320, 200, 90.0)
CAMERA_HEIGHT_M = 0.88
CONTROL_HZ = 20.0
CAMERA_HZ = 5.0


def route_xy(t_s: float, duration_s: float) -> tuple[float, float]:
    """Along the hall to the door, then up to the sofa; the same for every call."""
    corners = np.array([[1.0, 2.0], [12.0, 2.0], [15.5, 4.5], [16.0, 5.4]])
    seg = np.linalg.norm(np.diff(corners, axis=0), axis=1)
    s = min(t_s / duration_s, 1.0) * seg.sum()
    cumulative = np.concatenate([[0.0], np.cumsum(seg)])
    x = float(np.interp(s, cumulative, corners[:, 0]))
    y = float(np.interp(s, cumulative, corners[:, 1]))
    return x, y


@functools.lru_cache(maxsize=1)
def _base_image() -> npt.NDArray[np.int16]:
    h, w = CAMERA.height, CAMERA.width
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    horizon = h * 0.45
    wall = np.clip(200 - 0.2 * np.abs(xx - w / 2) + 10 * np.sin(xx / 23), 0, 255)
    floor = np.clip(120 + 0.6 * (yy - horizon), 0, 255)
    base = np.where(yy < horizon, wall, floor)
    img = np.stack([base, base * 0.95, base * 0.9], axis=-1)
    for k in range(3):
        cx = 60 + 90 * k
        img[int(horizon) - 20 : int(horizon) + 30, cx - 20 : cx + 20] = (
            70 + 60 * k,
            40 + 30 * k,
            160 - 40 * k,
        )
    return img.astype(np.int16)


def synthetic_image(rng: np.random.Generator, t_s: float) -> npt.NDArray[np.uint8]:
    """A shaded floor, walls and boxes panning with time, with fresh sensor noise per frame
    (what a renderer gives; fresh noise keeps the compressed size honest)."""
    shifted = np.roll(_base_image(), int(25 * t_s), axis=1)
    noise = rng.integers(-3, 4, shifted.shape, dtype=np.int16)
    return np.clip(shifted + noise, 0, 255).astype(np.uint8)


@functools.lru_cache(maxsize=1)
def _base_depth() -> npt.NDArray[np.float32]:
    h, w = CAMERA.height, CAMERA.width
    v = np.arange(h, dtype=np.float32)[:, None] - CAMERA.cy + 0.5
    floor = np.where(v > 1, CAMERA_HEIGHT_M * CAMERA.fy / np.maximum(v, 1), 0)
    depth = np.where(floor > 0, np.minimum(floor, 4.0), 4.0) * np.ones((1, w), np.float32)
    return depth.astype(np.float32)


def synthetic_depth(rng: np.random.Generator) -> npt.NDArray[np.float32]:
    """A floor plane below the horizon, a wall at 4 m above, with stereo-like z^2 noise
    (sigma 1.6 cm at 2 m, the nominal Gemini 336L model)."""
    depth = _base_depth()
    noise = rng.standard_normal(depth.shape, dtype=np.float32)
    return depth + noise * np.float32(0.004) * depth * depth


def camera_pose(odom: Pose2D) -> Pose3D:
    """Optical frame on the mast: x right, y down, z forward, at CAMERA_HEIGHT_M."""
    base_from_optical = np.eye(4)
    base_from_optical[:3, :3] = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]
    base_from_optical[:3, 3] = [0.1, 0.0, CAMERA_HEIGHT_M]
    m = pose2d_matrix(odom) @ base_from_optical
    x, y, z = (float(v) for v in m[:3, 3])
    return Pose3D((x, y, z), matrix_quaternion(m[:3, :3]))


@dataclass(frozen=True)
class SyntheticEpisode:
    """What was fed to the recorder: the ground-truth path (map), collisions and stop."""

    path_xy: npt.NDArray[np.float64]
    collisions: int
    stop_reason: str
    duration_s: float
    color_frames: int
    pose_samples: int


def record_synthetic(
    path: Path,
    duration_s: float = 10.0,
    *,
    options: RecorderConfig | None = None,
    collisions_at_s: tuple[float, ...] = (3.0,),
    stop_reason: str = "stopped",
    result: dict[str, object] | None = None,
    seed: int = 3,
) -> SyntheticEpisode:
    """Drive the route in duration_s at 20 Hz control and 5 Hz camera, recording everything."""
    rng = np.random.default_rng(seed)
    grid = GridFrame((-1.0, -1.0), 0.05, (200, 400))
    occupancy = np.full(grid.shape, -1, np.int8)
    steps = round(duration_s * CONTROL_HZ)
    per_frame = round(CONTROL_HZ / CAMERA_HZ)
    driven: list[tuple[float, float]] = []
    frames = 0
    pending_collisions = sorted(collisions_at_s)
    with EpisodeRecorder(
        path,
        scenario_name="synthetic_hall",
        scenario_source=SCENARIO_YAML,
        overrides=("goal.radius=1.0",),
        seed=seed,
        agent="synthetic",
        scenario_file="synthetic_hall.yaml",
        options=options,
    ) as rec:
        previous = route_xy(0.0, duration_s)
        for i in range(steps + 1):
            t = i / CONTROL_HZ
            x, y = route_xy(t, duration_s)
            yaw = math.atan2(y - previous[1], x - previous[0]) if i else 0.0
            previous = (x, y)
            truth = Pose2D(x, y, yaw)
            drift = 0.01 * t
            odom = Pose2D(x - 1.0 + drift, y - 2.0, yaw)
            rec.record_pose(t, truth, odom)
            step_m = math.dist((x, y), driven[-1]) if driven else 0.0
            rec.record_command(t, Twist(step_m * CONTROL_HZ, 0.0, 0.0))
            driven.append((x, y))
            if pending_collisions and t >= pending_collisions[0]:
                pending_collisions.pop(0)
                rec.record_collision(t, truth, other="wall")
            if i % per_frame == 0:
                frame = RgbdFrame(
                    synthetic_image(rng, t), synthetic_depth(rng), CAMERA, camera_pose(odom), t
                )
                rec.record_frame(t, frame)
                frames += 1
                r, c = grid.to_cell((x, y))
                occupancy[max(r - 30, 0) : r + 30, max(c - 30, 0) : c + 30] = 0
                occupancy[max(r - 40, 0) : r - 35, max(c - 30, 0) : c + 30] = 100
                rec.record_map(t, occupancy, grid)
                rec.record_objects(
                    t,
                    [ObjectMark("3", "sofa", (15.0, 4.5, 0.4), (2.0, 0.9, 0.8), math.pi, 0.8)],
                )
            if i % 40 == 0:
                rec.record_event(t, "waypoint_reached", {"level": i // 40, "xy": [x, y]})
        rec.record_plan(
            duration_s,
            PlanSnapshot(
                waypoints=(
                    PlanWaypoint(1, (11.0, 0.0), "w1", 1, "reached"),
                    PlanWaypoint(2, (14.0, -1.0), "o1", 2, "abandoned"),
                    PlanWaypoint(3, (15.0, 3.4), "w2", 3, "reached"),
                ),
                backtracks=(Backtrack((14.0, -1.0), (11.0, 0.0), 1),),
            ),
        )
        rec.record_base_frames([_Frame(0.02 * k, "tx", 0x01110112, "00000000") for k in range(50)])
        rec.record_stop(duration_s, stop_reason)
        rec.close(result)
    return SyntheticEpisode(
        np.array(driven), len(collisions_at_s), stop_reason, duration_s, frames, steps + 1
    )


@dataclass(frozen=True)
class _Frame:
    stamp_s: float
    direction: str
    id: int
    data: str
