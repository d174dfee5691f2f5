"""Ground-truth counts of a simulated detector's answers: TP, FN and FP per class.

Per frame and prompt: every visible instance (at least MIN_MASK_PIXELS) whose label the prompt
names (label matcher) is a TP when a detection answering the prompt covers it, else an FN
(counted under the instance's class); a detection answering the prompt on anything else (another
class, a phantom, a fault's rectangle) is an FP, counted under the class the prompt names.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from gcvln.types import Detection, RgbdFrame
from testbench.sim.detector_model import MIN_MASK_PIXELS


@dataclass
class ClassCounts:
    tp: int = 0
    fn: int = 0
    fp: int = 0

    @property
    def recall(self) -> float | None:
        n = self.tp + self.fn
        return self.tp / n if n else None

    @property
    def precision(self) -> float | None:
        n = self.tp + self.fp
        return self.tp / n if n else None


@dataclass
class DetectorStats:
    """Counts over a run. instances: id -> (class name, label); classes: the class names a
    prompt may name (the asset catalogue's), with their labels."""

    instances: Mapping[int, tuple[str, str]]
    class_labels: Mapping[str, str]
    matches: Callable[[str, str], bool]
    preset: str = "ideal"
    per_class: dict[str, ClassCounts] = field(default_factory=dict)
    frames: int = 0
    empty_prompt_frames: int = 0  # (frame, prompt) pairs whose prompt names nothing in view
    empty_prompt_hits: int = 0  # ... of which something was reported
    _named: dict[str, str] = field(default_factory=dict)

    def _counts(self, class_name: str) -> ClassCounts:
        return self.per_class.setdefault(class_name, ClassCounts())

    def named_class(self, prompt: str) -> str:
        """The catalogue class a prompt names (first match), else the prompt itself."""
        if prompt not in self._named:
            hit = next(
                (c for c, label in self.class_labels.items() if self.matches(prompt, label)),
                prompt,
            )
            self._named[prompt] = hit
        return self._named[prompt]

    def record(
        self, frame: RgbdFrame, prompts: Sequence[str], detections: Sequence[Detection]
    ) -> None:
        seg = frame.segmentation
        if seg is None:
            return
        self.frames += 1
        ids, counts = np.unique(seg[seg >= 0], return_counts=True)
        visible = [
            int(i)
            for i, n in zip(ids.tolist(), counts.tolist(), strict=True)
            if n >= MIN_MASK_PIXELS and int(i) in self.instances
        ]
        for prompt in prompts:
            eligible = {i for i in visible if self.matches(prompt, self.instances[i][1])}
            answers = [d for d in detections if self.matches(prompt, d.label)]
            hit = {d.instance_id for d in answers if d.instance_id in eligible}
            for i in eligible:
                c = self._counts(self.instances[i][0])
                if i in hit:
                    c.tp += 1
                else:
                    c.fn += 1
            false = [d for d in answers if d.instance_id not in eligible]
            if false:
                self._counts(self.named_class(prompt)).fp += len(false)
            if not eligible:
                self.empty_prompt_frames += 1
                self.empty_prompt_hits += bool(answers)

    def to_json(self) -> dict[str, Any]:
        """What result.json holds under `detector_stats`."""
        return {
            "preset": self.preset,
            "frames": self.frames,
            "empty_prompt_frames": self.empty_prompt_frames,
            "empty_prompt_hits": self.empty_prompt_hits,
            "per_class": {
                name: {
                    "tp": c.tp,
                    "fn": c.fn,
                    "fp": c.fp,
                    "recall": c.recall,
                    "precision": c.precision,
                }
                for name, c in sorted(self.per_class.items())
            },
        }
