"""Simulated object detector: the camera's instance segmentation, labelled by the world, plus noise.

Noise (all drawn from the caller's numpy Generator, so a seed reproduces a run): each true object
is missed with `miss_probability`; its label is swapped by `confusions` (probability, from, to);
`false_positive_rate_per_frame` spurious boxes (Poisson count) with `false_positive_label` appear.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from gcvln.types import Detection, RgbdFrame
from testbench.errors import SensorFault

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class LabelConfusion:
    """With `probability`, an object of class `from_label` is reported as `to_label`."""

    probability: float
    from_label: str
    to_label: str


@dataclass(frozen=True)
class DetectorNoise:
    """Noise of the simulated detector; the defaults are a perfect detector."""

    miss_probability: float = 0.0
    false_positive_rate_per_frame: float = 0.0
    false_positive_label: str = "chair"
    confusions: tuple[LabelConfusion, ...] = ()
    score_range: tuple[float, float] = (0.75, 0.95)
    min_mask_pixels: int = 30

    def __post_init__(self) -> None:
        probs = [self.miss_probability] + [c.probability for c in self.confusions]
        if any(not 0.0 <= p <= 1.0 for p in probs):
            raise ValueError("detector noise probabilities must lie in [0, 1]")
        if self.false_positive_rate_per_frame < 0:
            raise ValueError("false_positive_rate_per_frame must be >= 0")
        lo, hi = self.score_range
        if not 0.0 <= lo <= hi <= 1.0:
            raise ValueError("score_range must satisfy 0 <= low <= high <= 1")


LabelFilter = Callable[[str, str], bool]


class SegmentationDetector:
    """Detector port over ground-truth segmentation (simulation only).

    labels_by_instance: the world's instance id -> class label (ids absent from it, such as walls
    and floor, are never detected). `label_filter(prompt, label)` decides whether a class answers
    a prompt (default: equal after lower-casing; pass a LabelMatcher's `matches` for synonyms).
    """

    def __init__(
        self,
        labels_by_instance: Mapping[int, str],
        rng: np.random.Generator,
        noise: DetectorNoise | None = None,
        label_filter: LabelFilter | None = None,
    ) -> None:
        self._labels = dict(labels_by_instance)
        self._rng = rng
        self.noise = noise or DetectorNoise()
        self._filter = label_filter or (lambda prompt, label: prompt.lower() == label.lower())
        # what the noise did to the last detect() call: prompted objects missed, labels
        # swapped, false boxes reported
        self.last_effects: dict[str, int] = {}

    def _wanted(self, label: str, prompts: Sequence[str]) -> bool:
        return not prompts or any(self._filter(p, label) for p in prompts)

    def detect(self, frame: RgbdFrame, labels: Sequence[str]) -> list[Detection]:
        """Detections of the prompted classes (every class when `labels` is empty)."""
        seg = frame.segmentation
        if seg is None:
            raise SensorFault(
                "the simulated detector needs the camera's segmentation mask; "
                "enable segmentation on the virtual camera"
            )
        n = self.noise
        rng = self._rng
        ids, counts = np.unique(seg[seg >= 0], return_counts=True)
        out: list[Detection] = []
        missed = swapped = false = 0
        for iid, count in zip(ids.tolist(), counts.tolist(), strict=True):
            label = self._labels.get(int(iid))
            if label is None or count < n.min_mask_pixels:
                continue
            # Draw every random number for every object, wanted or not, so the stream (and a
            # seeded run) does not depend on which labels were asked for.
            miss = rng.random() < n.miss_probability
            swaps = [rng.random() < c.probability for c in n.confusions]
            score = float(rng.uniform(*n.score_range))
            true_label = label
            for conf, hit in zip(n.confusions, swaps, strict=True):
                if hit and conf.from_label == label:
                    label = conf.to_label
                    break
            if miss and self._wanted(label, labels):
                missed += 1
            if miss or not self._wanted(label, labels):
                continue
            swapped += label != true_label
            mask = seg == iid
            out.append(Detection(label, score, mask, int(iid), _box(mask)))
        for _ in range(int(rng.poisson(n.false_positive_rate_per_frame))):
            det = self._false_positive(frame)
            if self._wanted(det.label, labels):
                out.append(det)
                false += 1
        self.last_effects = {"missed": missed, "swapped": swapped, "false": false}
        return out

    def _false_positive(self, frame: RgbdFrame) -> Detection:
        h, w = frame.depth_m.shape
        rng = self._rng
        bw = int(rng.integers(max(w // 16, 2), max(w // 4, 3)))
        bh = int(rng.integers(max(h // 16, 2), max(h // 4, 3)))
        x0 = int(rng.integers(0, w - bw + 1))
        y0 = int(rng.integers(0, h - bh + 1))
        mask = np.zeros((h, w), dtype=bool)
        mask[y0 : y0 + bh, x0 : x0 + bw] = True
        score = float(rng.uniform(*self.noise.score_range))
        box = (float(x0), float(y0), float(x0 + bw), float(y0 + bh))
        return Detection(self.noise.false_positive_label, score, mask, None, box)


def _box(mask: np.ndarray) -> tuple[float, float, float, float]:
    rows = np.flatnonzero(mask.any(axis=1))
    cols = np.flatnonzero(mask.any(axis=0))
    return (float(cols[0]), float(rows[0]), float(cols[-1] + 1), float(rows[-1] + 1))
