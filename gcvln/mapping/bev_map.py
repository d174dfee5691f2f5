"""The agent's map: one call folds an RGB-D frame and its detections into occupancy and objects."""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from gcvln.config import AgentConfig
from gcvln.mapping.objects import ObjectMap, ObjectParams
from gcvln.mapping.occupancy import OccupancyGrid, OccupancyParams
from gcvln.mapping.projection import backproject
from gcvln.types import Detection, RgbdFrame, RobotSpec

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class MapParams:
    """Everything the map needs; build it with `from_config` from the agent config and robot."""

    occupancy: OccupancyParams = field(default_factory=OccupancyParams)
    objects: ObjectParams = field(default_factory=ObjectParams)
    robot_radius_m: float = 0.37
    depth_stride: int = 1
    min_depth_m: float = 0.15
    max_depth_m: float = 20.0
    detection_min_score: float = 0.3
    min_sightings: int = 2

    @classmethod
    def from_config(cls, config: AgentConfig, robot: RobotSpec, **overrides: object) -> MapParams:
        occ = replace(
            OccupancyParams(),
            cell_m=config.map_cell_m,
            obstacle_min_height_m=config.obstacle_min_height_m,
            obstacle_max_height_m=robot.full_height_m,
            max_range_m=config.perception_range_m,
        )
        base = cls(
            occupancy=occ,
            objects=replace(ObjectParams(), voxel_m=config.map_cell_m),
            robot_radius_m=robot.footprint_radius_m,
            detection_min_score=config.detection_min_score,
            min_sightings=config.min_sightings,
        )
        return replace(base, **overrides)  # type: ignore[arg-type]


class BevMap:
    """Bird's-eye occupancy grid plus object instances, in the odom frame."""

    def __init__(self, params: MapParams | None = None) -> None:
        self.params = params or MapParams()
        self.grid = OccupancyGrid(self.params.occupancy)
        self.objects = ObjectMap(self.params.objects, self.params.min_sightings)
        self.frames_integrated = 0

    def update(self, frame: RgbdFrame, detections: Sequence[Detection] = ()) -> None:
        """Fold one frame into the occupancy grid and its detections into the object layer."""
        p = self.params
        h, w = frame.depth_m.shape
        if (w, h) != (frame.intrinsics.width, frame.intrinsics.height):
            raise ValueError(
                f"depth image is {w}x{h} but the intrinsics are for "
                f"{frame.intrinsics.width}x{frame.intrinsics.height}"
            )
        cloud = backproject(frame, p.depth_stride, p.min_depth_m, p.max_depth_m)
        self.grid.integrate(cloud.xyz, frame.camera_pose.position)
        self.frames_integrated += 1
        if not detections:
            return
        depth = frame.depth_m
        valid = np.isfinite(depth) & (depth >= p.min_depth_m)
        valid &= depth <= min(p.max_depth_m, p.occupancy.max_range_m)
        for det in detections:
            if det.score < p.detection_min_score:
                continue
            if det.mask.shape != depth.shape:
                log.warning(
                    "detection %s has a %s mask for a %s image: ignored",
                    det.label,
                    det.mask.shape,
                    depth.shape,
                )
                continue
            pts = backproject(frame, 1, p.min_depth_m, p.occupancy.max_range_m, det.mask & valid)
            # Floor pixels inside a loose mask are not the object.
            xyz = pts.xyz[pts.xyz[:, 2] >= 0.02]
            self.objects.add_observation(xyz, det.label, det.score, frame.stamp_s)
