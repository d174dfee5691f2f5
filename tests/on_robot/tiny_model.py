"""A scripted stand-in detection model (torch needed): one 'couch' covering the whole image."""

from __future__ import annotations

import warnings
from pathlib import Path

import torch


class TinyDetector(torch.nn.Module):
    """TorchScriptDetector's contract: image (3, H, W) -> boxes, scores, class_ids, masks."""

    def __init__(self) -> None:
        super().__init__()
        self.class_names = ["couch", "plant"]

    def forward(
        self, image: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
        h, w = image.shape[1], image.shape[2]
        box = torch.tensor([[0.0, 0.0, float(w), float(h)]])
        return box, torch.tensor([0.9]), torch.tensor([0]), torch.ones(1, h, w)


def save_tiny_model(path: Path) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)  # torch >= 2.9 flags TorchScript
        torch.jit.script(TinyDetector()).save(str(path))
