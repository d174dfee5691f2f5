"""The agent's perception: every camera frame and its detections folded into the BEV map.

Shared by the GC-VLN agent and the landmark baseline, so both see the world the same way.
Odom frame; the detector is prompted with the instruction's object names (and room markers).
"""

from __future__ import annotations

import logging
import time
from collections.abc import Sequence
from typing import Any

from gcvln.agent.views import ObjectView, occupancy_values
from gcvln.config import AgentConfig
from gcvln.errors import PerceptionError
from gcvln.geometry.grid import GridFrame
from gcvln.mapping.bev_map import BevMap, MapConfig
from gcvln.mapping.objects import ObjectInstance
from gcvln.ports import Detector, LabelMatcher
from gcvln.types import RgbdFrame, RobotSpec

log = logging.getLogger(__name__)


class Perception:
    """BevMap + detector + label matcher; `integrate(frame)` once per camera frame."""

    def __init__(
        self,
        config: AgentConfig,
        robot: RobotSpec,
        detector: Detector,
        matcher: LabelMatcher,
        prompts: Sequence[str],
    ) -> None:
        self.map = BevMap(MapConfig.from_config(config, robot))
        self.detector = detector
        self.matcher = matcher
        self.prompts = tuple(dict.fromkeys(prompts))
        self.update_ms: list[float] = []
        self.last_frame_stamp_s: float | None = None
        # A detector that fails now and then costs those frames' objects; one that keeps
        # failing for longer than the sensor timeout is a fault, as a silent camera is.
        self.detector_timeout_s = config.sensor_timeout_s
        self._failing_since_s: float | None = None

    def integrate(self, frame: RgbdFrame) -> None:
        tic = time.perf_counter()
        try:
            detections = self.detector.detect(frame, self.prompts)
        except (ValueError, RuntimeError, PerceptionError) as exc:
            if self._failing_since_s is None:
                self._failing_since_s = frame.stamp_s
            failing_s = frame.stamp_s - self._failing_since_s
            if failing_s > self.detector_timeout_s:
                raise PerceptionError(
                    f"detector failing for {failing_s:.1f} s "
                    f"(limit {self.detector_timeout_s:g} s): {exc}"
                ) from exc
            # A detector failure costs the objects of this frame, not the occupancy.
            log.warning("detector failed on the frame at %.2f s: %s", frame.stamp_s, exc)
            detections = []
        else:
            self._failing_since_s = None
        self.map.update(frame, detections)
        self.last_frame_stamp_s = frame.stamp_s
        self.update_ms.append((time.perf_counter() - tic) * 1000.0)

    def instances(self, name: str) -> list[ObjectInstance]:
        """Confirmed instances whose label names `name` (label matcher), most confident first."""
        return self.map.objects.query(lambda label: self.matcher.matches(name, label))

    def confirmed(self) -> list[ObjectInstance]:
        return self.map.objects.query()

    def map_view(self) -> tuple[Any, GridFrame]:
        grid = self.map.grid
        return occupancy_values(grid.occupied, grid.free), grid.frame

    def objects_view(self) -> list[ObjectView]:
        out = []
        for inst in self.confirmed():
            lo, hi = inst.extent_min_xyz, inst.extent_max_xyz
            c = 0.5 * (lo + hi)
            size = hi - lo
            out.append(
                ObjectView(
                    f"{inst.label}#{inst.instance_id}",
                    inst.label,
                    (float(c[0]), float(c[1]), float(c[2])),
                    (float(size[0]), float(size[1]), float(size[2])),
                    float(inst.confidence),
                    int(inst.sightings),
                )
            )
        return out
