"""The simulated detector of an agent in simulation: segmentation, the detector model, the faults.

With the `ideal` model the detector is today's exact segmentation (SegmentationDetector). Any
other model (testbench.sim.detector_model) decides per prompt what is reported; the scenario's
faults (detector_miss, detector_false_positive, detector_confusion) act on top, with activity
windows in simulated time, so the noise is set from the schedule at each frame's stamp. Labels
come from the world's instance table (the object's own label when it has one), which the
detector (not the agent) reads. Every frame's answers are counted against the ground truth
(DetectorStats, published as `sim.detector_stats`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from gcvln.ports import LabelMatcher
from gcvln.types import Detection, RgbdFrame
from testbench.sim.detector import DetectorNoise, LabelConfusion, SegmentationDetector
from testbench.sim.detector_model import Capture, DetectorModel, ObjectGeometry, place_phantoms
from testbench.sim.detector_stats import DetectorStats
from testbench.sim.faults import FaultSchedule
from testbench.sim.simulation import Simulation
from testbench.world.assets import default_catalogue


def _remembered(label_filter: Callable[[str, str], bool]) -> Callable[[str, str], bool]:
    """The filter with its answers kept: every frame asks the same few (prompt, class) pairs,
    and a label matcher's answer for a pair does not change."""
    answers: dict[tuple[str, str], bool] = {}

    def matches(prompt: str, label: str) -> bool:
        key = (prompt, label)
        if key not in answers:
            answers[key] = label_filter(prompt, label)
        return answers[key]

    return matches


def noise_at(faults: FaultSchedule, t_s: float) -> DetectorNoise:
    """The detector noise of the faults active at simulated time t_s."""
    fps = faults.active("detector_false_positive", t_s)
    return DetectorNoise(
        miss_probability=faults.probability("detector_miss", t_s),
        false_positive_rate_per_frame=sum(float(p["rate_per_frame"]) for p in fps),
        false_positive_label=str(fps[0]["label"]) if fps else "chair",
        confusions=tuple(
            LabelConfusion(float(p["probability"]), str(p["from"]), str(p["to"]))
            for p in faults.active("detector_confusion", t_s)
        ),
    )


def build_model(sim: Simulation, matcher: LabelMatcher) -> DetectorModel:
    """The detector model of the simulation's `sensors.detector` over its world."""
    objects = {
        iid: ObjectGeometry(
            obj.class_name,
            obj.label,
            obj.centre_xy,
            obj.yaw_rad,
            obj.size_m,
            obj.base_z_m,
            str(getattr(obj.shape, "value", obj.shape)),
        )
        for iid, obj in enumerate(sim.layout.all_objects, start=1)
    }
    params = sim.sensors.detector
    labels = default_catalogue().labels
    phantoms = place_phantoms(sim.layout.walls, labels, params.phantoms_per_m, sim.seed)
    threshold = float(getattr(matcher, "threshold", 0.7))
    return DetectorModel(params, objects, matcher.similarity, threshold, sim.seed, phantoms)


class FaultedSegmentationDetector:
    """Detector port: the scenario's detector model with the fault schedule on top."""

    uses_color = False  # it reads the segmentation mask: the camera may skip the colour image

    def __init__(
        self,
        sim: Simulation,
        label_filter: Callable[[str, str], bool],
        matcher: LabelMatcher | None = None,
    ) -> None:
        labels = {iid: info.label for iid, info in sim.instances.items()}
        self._sim = sim
        self._faults = sim.faults
        self._filter = label_filter
        self._inner = SegmentationDetector(
            labels, sim.faults.rng("detector"), label_filter=_remembered(label_filter)
        )
        params = sim.sensors.detector
        self.model: DetectorModel | None = None
        if not params.is_ideal:
            if matcher is None:
                raise ValueError("a detector model other than ideal needs the label matcher")
            self.model = build_model(sim, matcher)
        catalogue = default_catalogue()
        self.stats = DetectorStats(
            {iid: (info.class_name, info.label) for iid, info in sim.instances.items()},
            {c.name: c.label for c in catalogue.classes},
            label_filter,
            params.preset,
        )
        sim.detector_stats = self.stats
        self._effects: dict[str, int] = {}

    def detect(self, frame: RgbdFrame, labels: Sequence[str]) -> list[Detection]:
        noise = noise_at(self._faults, frame.stamp_s)
        if self.model is None:
            self._inner.noise = noise
            out = self._inner.detect(frame, labels)
            effects = self._inner.last_effects
        else:
            capture = self._sim.capture_of(frame.stamp_s)
            if capture is None:  # not a frame of this simulation (a test's own frame)
                capture = self._sim_capture_now()
            out = self._faulted(self.model.detect(frame, labels, capture), frame, labels, noise)
            effects = self._effects
        t_s = frame.stamp_s
        self._faults.note("detector_miss", t_s, "detections_removed", effects.get("missed", 0))
        self._faults.note("detector_confusion", t_s, "labels_swapped", effects.get("swapped", 0))
        self._faults.note(
            "detector_false_positive", t_s, "false_detections", effects.get("false", 0)
        )
        self.stats.record(frame, labels, out)
        return out

    def _sim_capture_now(self) -> Capture:
        return Capture(self._sim.camera.optical_pose_world(), float(self._sim.base.twist.wz))

    def _faulted(
        self,
        detections: list[Detection],
        frame: RgbdFrame,
        prompts: Sequence[str],
        noise: DetectorNoise,
    ) -> list[Detection]:
        """The faults on top of the model: misses, label swaps by true class, false boxes
        (what they did in self._effects)."""
        self._effects = {}
        if noise == DetectorNoise():
            return detections
        rng: np.random.Generator = self._inner._rng
        info = self._sim.instances
        out: list[Detection] = []
        missed = swapped = false = 0
        for det in detections:
            if rng.random() < noise.miss_probability:
                missed += 1
                continue
            true_label = info[det.instance_id].label if det.instance_id in info else None
            for conf in noise.confusions:
                if rng.random() < conf.probability and true_label == conf.from_label:
                    det = Detection(conf.to_label, det.score, det.mask, det.instance_id,
                                    det.box_xyxy)  # fmt: skip
                    swapped += 1
                    break
            out.append(det)
        for _ in range(int(rng.poisson(noise.false_positive_rate_per_frame))):
            fp = self._inner._false_positive(frame)
            if not prompts or any(self._filter(p, fp.label) for p in prompts):
                out.append(fp)
                false += 1
        self._effects = {"missed": missed, "swapped": swapped, "false": false}
        return out
