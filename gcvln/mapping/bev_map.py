"""The agent's map: one call folds an RGB-D frame and its detections into occupancy and objects."""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from gcvln.config import AgentConfig
from gcvln.mapping.mask_edges import trim_bleed
from gcvln.mapping.objects import LandmarkEvidence, ObjectMap, ObjectMapConfig
from gcvln.mapping.occupancy import OccupancyConfig, OccupancyGrid
from gcvln.mapping.projection import backproject_image
from gcvln.types import Detection, RgbdFrame, RobotSpec

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class MapConfig:
    """Everything the map needs; build it with `from_config` from the agent config and robot."""

    occupancy: OccupancyConfig = field(default_factory=OccupancyConfig)
    objects: ObjectMapConfig = field(default_factory=ObjectMapConfig)
    robot_radius_m: float = 0.37
    depth_stride: int = 0  # 0: chosen from the image width, see BevMap.depth_stride
    occupancy_columns: int = 160
    min_depth_m: float = 0.15
    max_depth_m: float = 20.0
    detection_min_score: float = 0.3
    min_sightings: int = 2
    # Beyond the sightings count: the best scores and the in-view detection rate an instance
    # needs before it is a landmark (gcvln.mapping.objects.LandmarkEvidence; 0 = off).
    min_top_score: float = 0.0
    score_top_k: int = 3
    min_detection_rate: float = 0.0
    # Mask pixels within this many pixels of a nearer mask pixel, and well behind it, are
    # background the mask spilled onto (gcvln.mapping.mask_edges; 0 = every mask pixel).
    mask_bleed_px: int = 0

    @classmethod
    def from_config(cls, config: AgentConfig, robot: RobotSpec, **overrides: object) -> MapConfig:
        occ = replace(
            OccupancyConfig(),
            cell_m=config.perception.map_cell_m,
            obstacle_min_height_m=config.perception.obstacle_min_height_m,
            obstacle_max_height_m=robot.full_height_m,
            max_range_m=config.perception.perception_range_m,
        )
        base = cls(
            occupancy=occ,
            objects=replace(ObjectMapConfig(), voxel_m=config.perception.map_cell_m),
            robot_radius_m=robot.footprint_radius_m,
            detection_min_score=config.perception.detection_min_score,
            min_sightings=config.perception.min_sightings,
            min_top_score=config.perception.landmark_min_score,
            score_top_k=config.perception.landmark_score_top_k,
            min_detection_rate=config.perception.landmark_min_detection_rate,
            mask_bleed_px=config.perception.mask_bleed_px,
        )
        return replace(base, **overrides)  # type: ignore[arg-type]


class BevMap:
    """Bird's-eye occupancy grid plus object instances, in the odom frame."""

    def __init__(self, params: MapConfig | None = None) -> None:
        self.params = params or MapConfig()
        self.grid = OccupancyGrid(self.params.occupancy)
        p = self.params
        evidence = LandmarkEvidence(
            p.min_sightings, p.min_top_score, p.score_top_k, p.min_detection_rate
        )
        self.objects = ObjectMap(p.objects, evidence=evidence)
        self.frames_integrated = 0

    def depth_stride(self, width_px: int) -> int:
        """Column stride for occupancy: about `occupancy_columns` columns across the image, which
        at 90 degrees HFOV samples one 5 cm cell per column at 4 m. Rows are sampled twice as
        densely, since floors and table tops seen at a grazing angle stretch along the rows."""
        if self.params.depth_stride > 0:
            return self.params.depth_stride
        return max(1, round(width_px / self.params.occupancy_columns))

    def update(self, frame: RgbdFrame, detections: Sequence[Detection] = ()) -> None:
        """Fold one frame into the occupancy grid and its detections into the object layer."""
        p = self.params
        h, w = frame.depth_m.shape
        if (w, h) != (frame.intrinsics.width, frame.intrinsics.height):
            raise ValueError(
                f"depth image is {w}x{h} but the intrinsics are for "
                f"{frame.intrinsics.width}x{frame.intrinsics.height}"
            )
        stride = self.depth_stride(w)
        row_stride = max(1, stride // 2)
        image = backproject_image(frame, stride, p.min_depth_m, p.max_depth_m, row_stride)
        cloud = image.select()
        self.grid.integrate(cloud.xyz, frame.camera_pose.position)
        self.frames_integrated += 1
        reported: set[int] = set()
        fine = image if stride == 1 else None
        for det in detections:
            if det.score < p.detection_min_score:
                continue
            if det.mask.shape != (h, w):
                log.warning(
                    "detection %s has a %s mask for a %s image: ignored",
                    det.label,
                    det.mask.shape,
                    (h, w),
                )
                continue
            mask = trim_bleed(det.mask, frame.depth_m, p.mask_bleed_px, box_xyxy=det.box_xyxy)
            pixels = int(np.count_nonzero(mask))
            # Small or distant objects keep every pixel; big ones are thinned to ~max points.
            if pixels / (stride * row_stride) >= 4 * p.objects.min_points:
                pts = image.select(mask, det.box_xyxy)
            else:
                if fine is None:
                    fine = backproject_image(frame, 1, p.min_depth_m, p.max_depth_m)
                pts = fine.select(mask, det.box_xyxy)
            xyz = pts.xyz
            d = np.hypot(xyz[:, 0] - frame.camera_pose.position[0],
                         xyz[:, 1] - frame.camera_pose.position[1])  # fmt: skip
            # Floor pixels inside a loose mask are not the object; beyond range depth is poor.
            xyz = xyz[(xyz[:, 2] >= 0.02) & (d <= p.occupancy.max_range_m)]
            joined = self.objects.add_observation(xyz, det.label, det.score, frame.stamp_s)
            if joined is not None:
                reported.add(joined.instance_id)
        # Every frame, with detections or without, is evidence for what it had in view.
        self.objects.note_views(frame, reported)
