"""TorchScript detector: a tiny scripted model built by the test (skipped without torch)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from gcvln.errors import PerceptionError
from gcvln.types import CameraIntrinsics, Pose3D, RgbdFrame

torch: Any = pytest.importorskip("torch")


class _Tiny(torch.nn.Module):
    """Finds bright-red pixels as one 'sofa' and bright-green as one 'plant'."""

    def __init__(self) -> None:
        super().__init__()
        self.class_names = ["sofa", "plant"]

    def forward(self, image: torch.Tensor):
        red = (image[0] > 0.5) & (image[1] < 0.5)
        green = (image[1] > 0.5) & (image[0] < 0.5)
        masks = torch.stack([red, green]).float()
        boxes = []
        for m in [red, green]:
            idx = torch.nonzero(m)
            if idx.shape[0] > 0:
                ys, xs = idx[:, 0], idx[:, 1]
                boxes.append(torch.stack([xs.min(), ys.min(), xs.max() + 1, ys.max() + 1]).float())
            else:
                boxes.append(torch.zeros(4))
        scores = torch.tensor([0.9, 0.2])
        return torch.stack(boxes), scores, torch.tensor([0, 1]), masks


@pytest.fixture(scope="module")
def model_path(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("ts") / "tiny.pt"
    torch.jit.script(_Tiny()).save(str(path))
    return path


def _frame() -> RgbdFrame:
    rgb = np.zeros((30, 40, 3), np.uint8)
    rgb[5:15, 10:20, 0] = 255
    rgb[20:25, 0:5, 1] = 255
    return RgbdFrame(
        rgb, np.ones((30, 40), np.float32), CameraIntrinsics.from_hfov(40, 30, 90), Pose3D(), 0.0
    )


def test_scripted_model_detects_with_names_from_the_file(model_path: Path) -> None:
    from gcvln.perception.torchscript_detector import TorchScriptDetector

    det = TorchScriptDetector(model_path, score_threshold=0.3)
    assert det.class_names == ["sofa", "plant"]
    out = det.detect(_frame(), [])
    assert [d.label for d in out] == ["sofa"]  # plant's 0.2 is under the threshold
    assert out[0].mask.sum() == 100 and out[0].box_xyxy == (10.0, 5.0, 20.0, 15.0)
    low = TorchScriptDetector(model_path, score_threshold=0.1)
    assert [d.label for d in low.detect(_frame(), ["plant"])] == ["plant"]


def test_bad_files_are_perception_errors(tmp_path: Path) -> None:
    from gcvln.perception.torchscript_detector import TorchScriptDetector

    with pytest.raises(PerceptionError, match="does not exist"):
        TorchScriptDetector(tmp_path / "none.pt")
    junk = tmp_path / "junk.pt"
    junk.write_bytes(b"not a model")
    with pytest.raises(PerceptionError, match="not a loadable"):
        TorchScriptDetector(junk)
