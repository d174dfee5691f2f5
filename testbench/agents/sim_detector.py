"""The simulated detector of an agent in simulation: segmentation + the scenario's faults.

The faults (detector_miss, detector_false_positive, detector_confusion) have activity windows in
simulated time, so the noise is set from the schedule at each frame's stamp. Labels come from the
world's instance table, which the detector (not the agent) reads.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from gcvln.types import Detection, RgbdFrame
from testbench.sim.detector import DetectorNoise, LabelConfusion, SegmentationDetector
from testbench.sim.faults import FaultSchedule
from testbench.sim.simulation import Simulation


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


class FaultedSegmentationDetector:
    """Detector port: SegmentationDetector whose noise follows the fault schedule."""

    uses_color = False  # it reads the segmentation mask: the camera may skip the colour image

    def __init__(self, sim: Simulation, label_filter: Callable[[str, str], bool]) -> None:
        labels = {iid: info.label for iid, info in sim.instances.items()}
        self._faults = sim.faults
        self._inner = SegmentationDetector(
            labels, sim.faults.rng("detector"), label_filter=_remembered(label_filter)
        )

    def detect(self, frame: RgbdFrame, labels: Sequence[str]) -> list[Detection]:
        self._inner.noise = noise_at(self._faults, frame.stamp_s)
        return self._inner.detect(frame, labels)
