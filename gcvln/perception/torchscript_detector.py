"""Detector from a TorchScript file (torch is the optional extra `embed`).

Model contract: `forward(image)` with image a float tensor (3, H, W), RGB in 0..1, returns
(boxes (N, 4) xyxy pixels, scores (N,), class_ids (N,) int, masks (N, H, W) float or bool).
Class names come from the model's `class_names` attribute (List[str]) or the constructor.
"""

from __future__ import annotations

import logging
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from gcvln.errors import PerceptionError
from gcvln.types import Detection, RgbdFrame

log = logging.getLogger(__name__)


def _import_torch() -> Any:
    try:
        import torch
    except ImportError as exc:
        raise PerceptionError(
            "the TorchScript detector needs torch: pip install 'gcvln-testbench[embed]'"
        ) from exc
    return torch


class TorchScriptDetector:
    """Detector port running a scripted model on the CPU (or `device`)."""

    def __init__(
        self,
        path: str | Path,
        class_names: Sequence[str] | None = None,
        device: str = "cpu",
        score_threshold: float = 0.3,
        label_filter: Callable[[str, str], bool] | None = None,
    ) -> None:
        torch = _import_torch()
        self._torch = torch
        p = Path(path)
        if not p.is_file():
            raise PerceptionError(f"TorchScript detector file {p} does not exist")
        try:
            with warnings.catch_warnings():
                # torch >= 2.9 marks TorchScript deprecated; the file format is still what
                # exported detectors ship as.
                warnings.simplefilter("ignore", DeprecationWarning)
                self._model = torch.jit.load(str(p), map_location=device)
        except Exception as exc:  # torch raises RuntimeError or its own types for bad files
            raise PerceptionError(f"{p} is not a loadable TorchScript file: {exc}") from exc
        self._model.eval()
        names = class_names
        if names is None:
            names = getattr(self._model, "class_names", None)
        if not names:
            raise PerceptionError(
                f"{p} has no class_names attribute: pass class_names to TorchScriptDetector"
            )
        self.class_names = [str(n) for n in names]
        self.device = device
        self.score_threshold = score_threshold
        self._filter = label_filter or (lambda prompt, label: prompt.lower() == label.lower())

    def detect(self, frame: RgbdFrame, labels: Sequence[str]) -> list[Detection]:
        torch = self._torch
        image = torch.from_numpy(np.ascontiguousarray(frame.rgb)).to(self.device)
        image = image.permute(2, 0, 1).float() / 255.0
        try:
            with torch.no_grad():
                boxes, scores, class_ids, masks = self._model(image)
        except Exception as exc:
            raise PerceptionError(f"TorchScript detector failed on a frame: {exc}") from exc
        h, w = frame.rgb.shape[:2]
        boxes_np = boxes.detach().cpu().numpy().reshape(-1, 4)
        scores_np = scores.detach().cpu().numpy().reshape(-1)
        ids_np = class_ids.detach().cpu().numpy().reshape(-1).astype(int)
        masks_np = masks.detach().cpu().numpy()
        if masks_np.shape[1:] != (h, w):
            raise PerceptionError(f"model masks are {masks_np.shape[1:]}, the image is {(h, w)}")
        out = []
        for box, score, cid, mask in zip(boxes_np, scores_np, ids_np, masks_np, strict=True):
            if score < self.score_threshold or not 0 <= cid < len(self.class_names):
                continue
            label = self.class_names[cid]
            if labels and not any(self._filter(p, label) for p in labels):
                continue
            xyxy = (float(box[0]), float(box[1]), float(box[2]), float(box[3]))
            out.append(Detection(label, float(score), mask > 0.5, None, xyxy))
        return out
