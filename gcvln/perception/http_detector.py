"""Client for a Grounded-SAM-2-style detection server over HTTP (JSON, stdlib only).

Protocol (POST `{base_url}/detect`, `application/json`):
request  {"image_png_b64": PNG of the RGB image, "text_prompt": "sofa. chair.",
          "box_threshold": float, "text_threshold": float}
response {"detections": [{"label": str, "score": float, "box_xyxy": [x0, y0, x1, y1] in pixels,
          "mask_png_b64": optional single-channel PNG, non-zero = object}]}
A detection without a mask gets its box filled as the mask.
"""

from __future__ import annotations

import base64
import json
import logging
import time
import urllib.error
import urllib.request
from collections.abc import Sequence
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt

from gcvln.errors import PerceptionError
from gcvln.types import Detection, RgbdFrame

log = logging.getLogger(__name__)


def text_prompt(labels: Sequence[str]) -> str:
    """Grounding DINO's prompt form: lower-case phrases, each ended by a full stop."""
    return " ".join(f"{lab.strip().lower().replace('_', ' ')}." for lab in labels if lab.strip())


def encode_png(image: npt.NDArray[Any]) -> str:
    ok, buf = cv2.imencode(".png", image)
    if not ok:
        raise PerceptionError("could not encode the image as PNG")
    return base64.b64encode(buf.tobytes()).decode("ascii")


def decode_mask(b64: str, shape: tuple[int, int]) -> npt.NDArray[np.bool_]:
    raw = np.frombuffer(base64.b64decode(b64), dtype=np.uint8)
    img = cv2.imdecode(raw, cv2.IMREAD_GRAYSCALE)
    if img is None or img.shape != shape:
        got = None if img is None else img.shape
        raise PerceptionError(f"detection server sent a mask of shape {got}, expected {shape}")
    return img > 0


class HttpDetector:
    """Detector port backed by a detection server; every failure becomes a PerceptionError."""

    def __init__(
        self,
        base_url: str,
        timeout_s: float = 5.0,
        retries: int = 2,
        backoff_s: float = 0.5,
        box_threshold: float = 0.35,
        text_threshold: float = 0.25,
    ) -> None:
        if not base_url.startswith(("http://", "https://")):
            raise PerceptionError(f"detector URL '{base_url}' must start with http:// or https://")
        self.url = base_url.rstrip("/") + "/detect"
        self.timeout_s = timeout_s
        self.retries = retries
        self.backoff_s = backoff_s
        self.box_threshold = box_threshold
        self.text_threshold = text_threshold

    def _post(self, body: bytes) -> Any:
        last: str = ""
        for attempt in range(self.retries + 1):
            if attempt:
                time.sleep(self.backoff_s * attempt)
            req = urllib.request.Request(
                self.url, data=body, headers={"Content-Type": "application/json"}, method="POST"
            )
            try:
                with urllib.request.urlopen(req, timeout=self.timeout_s) as resp:
                    payload = resp.read()
            except urllib.error.HTTPError as exc:
                last = f"HTTP {exc.code} {exc.reason}"
                if exc.code < 500:  # the request itself is wrong: retrying will not help
                    raise PerceptionError(
                        f"detection server at {self.url} refused: {last}"
                    ) from exc
                log.warning("detection server: %s (attempt %d)", last, attempt + 1)
                continue
            except (urllib.error.URLError, TimeoutError, ConnectionError) as exc:
                reason = getattr(exc, "reason", exc)
                last = f"{type(exc).__name__}: {reason}"
                log.warning("detection server unreachable: %s (attempt %d)", last, attempt + 1)
                continue
            try:
                return json.loads(payload)
            except json.JSONDecodeError as exc:
                raise PerceptionError(f"detection server at {self.url} sent invalid JSON") from exc
        raise PerceptionError(
            f"detection server at {self.url} did not answer after {self.retries + 1} attempts "
            f"({last}); start the server or fix the detector URL"
        )

    def detect(self, frame: RgbdFrame, labels: Sequence[str]) -> list[Detection]:
        if not labels:
            return []
        bgr = cv2.cvtColor(frame.rgb, cv2.COLOR_RGB2BGR)
        body = json.dumps(
            {
                "image_png_b64": encode_png(bgr),
                "text_prompt": text_prompt(labels),
                "box_threshold": self.box_threshold,
                "text_threshold": self.text_threshold,
            }
        ).encode()
        reply = self._post(body)
        h, w = frame.rgb.shape[:2]
        try:
            items = reply["detections"]
            out = []
            for item in items:
                box = [float(v) for v in item["box_xyxy"]]
                if len(box) != 4:
                    raise ValueError("box_xyxy needs 4 numbers")
                xyxy = (box[0], box[1], box[2], box[3])
                if item.get("mask_png_b64"):
                    mask = decode_mask(item["mask_png_b64"], (h, w))
                else:
                    mask = np.zeros((h, w), dtype=bool)
                    x0, y0 = max(int(box[0]), 0), max(int(box[1]), 0)
                    mask[y0 : int(np.ceil(box[3])), x0 : int(np.ceil(box[2]))] = True
                out.append(Detection(str(item["label"]), float(item["score"]), mask, None, xyxy))
        except (KeyError, TypeError, ValueError) as exc:
            raise PerceptionError(f"detection server reply is malformed: {exc}") from exc
        return out
