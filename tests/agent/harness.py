"""A scripted synthetic world for agent tests: kinematic holonomic base, analytic RGB-D camera
(gcvln.mapping.synthetic) at 5 Hz, a segmentation detector; no simulator."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from gcvln.mapping.synthetic import Box, camera_pose, render
from gcvln.types import (
    CameraIntrinsics,
    Detection,
    Observation,
    Pose2D,
    PoseStamped,
    RgbdFrame,
    RobotSpec,
    Stop,
    Twist,
)

ROBOT = RobotSpec("test_base", 0.3, 1.0, 0.88, 0.8, 1.5, 1.0, 2.0)
INTRINSICS = CameraIntrinsics.from_hfov(96, 60, 90.0)
CONTROL_HZ = 20
CAMERA_EVERY = 4  # control steps per frame: 5 Hz


def room(width_m: float, depth_m: float, thickness_m: float = 0.1) -> list[Box]:
    """Walls of a room from (-1, -depth/2) to (width - 1, depth/2): the robot starts at the
    origin facing +x."""
    x0, x1, y0, y1, h = -1.0, width_m - 1.0, -depth_m / 2, depth_m / 2, 2.0
    t = thickness_m
    return [
        Box((x0 - t, y0 - t, 0), (x1 + t, y0, h)),
        Box((x0 - t, y1, 0), (x1 + t, y1 + t, h)),
        Box((x0 - t, y0, 0), (x0, y1, h)),
        Box((x1, y0, 0), (x1 + t, y1, h)),
    ]


class SegDetector:
    """Detections straight from the synthetic segmentation: instance id -> label."""

    def __init__(self, labels: dict[int, str]) -> None:
        self.labels = labels

    def detect(self, frame: RgbdFrame, labels: Sequence[str]) -> list[Detection]:
        seg = frame.segmentation
        assert seg is not None
        out = []
        for iid, label in self.labels.items():
            mask = seg == iid
            if mask.sum() >= 20:
                out.append(Detection(label, 0.9, mask, iid))
        return out


@dataclass
class Episode:
    """What happened: the poses, the final action, the agent's events."""

    poses: list[Pose2D] = field(default_factory=list)
    action: Twist | Stop | None = None
    steps: int = 0
    events: list[dict] = field(default_factory=list)


def run(agent, boxes: list[Box], max_steps: int, start: Pose2D | None = None) -> Episode:
    """Step the agent until it stops or max_steps; integrate its twists exactly."""
    pose = start or Pose2D()
    dt = 1.0 / CONTROL_HZ
    ep = Episode()
    for k in range(max_steps):
        t = k * dt
        frame = None
        if k % CAMERA_EVERY == 0:
            cam = camera_pose(pose.x, pose.y, ROBOT.camera_height_m, pose.yaw, math.radians(20))
            frame = render(boxes, cam, INTRINSICS, stamp_s=t)
        obs = Observation(t, PoseStamped(pose, t), frame)
        action = agent.step(obs)
        ep.poses.append(pose)
        ep.action, ep.steps = action, k + 1
        if isinstance(action, Stop):
            break
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        pose = Pose2D(
            pose.x + (c * action.vx - s * action.vy) * dt,
            pose.y + (s * action.vx + c * action.vy) * dt,
            pose.yaw + action.wz * dt,
        )
    ep.events = agent.drain_events()
    return ep


def box_at(x: float, y: float, sx: float, sy: float, h: float, iid: int) -> Box:
    return Box((x - sx / 2, y - sy / 2, 0.0), (x + sx / 2, y + sy / 2, h), iid)


__all__ = ["ROBOT", "Episode", "SegDetector", "box_at", "np", "room", "run"]
