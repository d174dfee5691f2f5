"""Simulated detector: ground truth from segmentation, and each kind of noise at its rate."""

from __future__ import annotations

import numpy as np
import pytest

from gcvln.mapping.synthetic import Box, camera_pose, render
from gcvln.perception import LexicalMatcher
from gcvln.ports import Detector
from gcvln.types import CameraIntrinsics, RgbdFrame
from testbench.errors import SensorFault
from testbench.sim.detector import DetectorNoise, LabelConfusion, SegmentationDetector

INTR = CameraIntrinsics.from_hfov(160, 100, 90.0)
BOXES = [
    Box((2.0, 0.5, 0.0), (2.9, 1.8, 0.8), 7),
    Box((2.2, -1.4, 0.0), (2.7, -0.9, 0.9), 8),
    Box((4.0, -5.0, 0.0), (4.2, 5.0, 2.5), 1),  # a wall: not an object class
]
LABELS = {7: "sofa", 8: "chair"}


@pytest.fixture(scope="module")
def frame() -> RgbdFrame:
    return render(BOXES, camera_pose(0, 0, 0.88, 0.0), INTR)


def test_noise_free_detections_are_the_segmentation(frame: RgbdFrame) -> None:
    det = SegmentationDetector(LABELS, np.random.default_rng(0))
    assert isinstance(det, Detector)
    out = {d.label: d for d in det.detect(frame, [])}
    assert set(out) == {"sofa", "chair"}
    assert frame.segmentation is not None
    assert np.array_equal(out["sofa"].mask, frame.segmentation == 7)
    assert out["sofa"].instance_id == 7 and 0.75 <= out["sofa"].score <= 0.95
    x0, y0, x1, y1 = out["chair"].box_xyxy or (0, 0, 0, 0)
    rows, cols = np.nonzero(frame.segmentation == 8)
    assert (x0, y0, x1, y1) == (cols.min(), rows.min(), cols.max() + 1, rows.max() + 1)


def test_prompts_select_classes_with_an_optional_matcher(frame: RgbdFrame) -> None:
    det = SegmentationDetector(LABELS, np.random.default_rng(0))
    assert [d.label for d in det.detect(frame, ["chair"])] == ["chair"]
    assert det.detect(frame, ["couch"]) == []
    syn = SegmentationDetector(
        LABELS, np.random.default_rng(0), label_filter=LexicalMatcher().matches
    )
    assert [d.label for d in syn.detect(frame, ["couch"])] == ["sofa"]


def test_miss_rate_matches_probability(frame: RgbdFrame) -> None:
    det = SegmentationDetector(
        LABELS, np.random.default_rng(1), DetectorNoise(miss_probability=0.3)
    )
    n = 2000
    found = sum(len(det.detect(frame, [])) for _ in range(n // 2))
    assert abs(1 - found / n - 0.3) < 0.04


def test_false_positive_rate_and_label(frame: RgbdFrame) -> None:
    noise = DetectorNoise(false_positive_rate_per_frame=0.5, false_positive_label="piano")
    det = SegmentationDetector(LABELS, np.random.default_rng(2), noise)
    frames = 1000
    ghosts = [d for _ in range(frames) for d in det.detect(frame, []) if d.label == "piano"]
    assert abs(len(ghosts) / frames - 0.5) < 0.07
    assert all(d.instance_id is None and d.mask.any() for d in ghosts)


def test_label_confusion_rate(frame: RgbdFrame) -> None:
    noise = DetectorNoise(confusions=(LabelConfusion(0.25, "sofa", "bed"),))
    det = SegmentationDetector(LABELS, np.random.default_rng(3), noise)
    labels = [d.label for _ in range(1000) for d in det.detect(frame, []) if d.instance_id == 7]
    assert abs(labels.count("bed") / len(labels) - 0.25) < 0.04
    assert "chair" in [d.label for d in det.detect(frame, [])]  # other classes untouched


def test_same_seed_same_detections(frame: RgbdFrame) -> None:
    noise = DetectorNoise(0.3, 1.0, "lamp", (LabelConfusion(0.5, "chair", "armchair"),))

    def run(seed: int) -> list[tuple[str, float]]:
        det = SegmentationDetector(LABELS, np.random.default_rng(seed), noise)
        return [(d.label, d.score) for _ in range(20) for d in det.detect(frame, [])]

    assert run(5) == run(5)
    assert run(5) != run(6)


def test_missing_segmentation_and_bad_noise_are_clear_errors(frame: RgbdFrame) -> None:
    from dataclasses import replace

    det = SegmentationDetector(LABELS, np.random.default_rng(0))
    with pytest.raises(SensorFault, match="segmentation"):
        det.detect(replace(frame, segmentation=None), [])
    with pytest.raises(ValueError, match="probabilities"):
        DetectorNoise(miss_probability=1.5)
