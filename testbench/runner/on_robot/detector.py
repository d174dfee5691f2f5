"""The on-robot detector from hardware.yaml's `detector` block, checked before anything moves.

`open_detector` builds it and runs the pre-flight check: an http server must answer one
request with a tiny image (DriverError, exit 3: the device does not answer), a TorchScript file
must load (BadInputError, exit 2; MissingDependencyError without torch). The detector it returns
is a ServicedDetector: once the devices are up, a detection that takes longer than a control
period keeps the base's bus serviced meanwhile (the speed stream and the watchdogs do not stall;
the base's command watchdog zeroes a command that grows old while the detector works).
"""

from __future__ import annotations

import importlib.util
import logging
import threading
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from gcvln.errors import PerceptionError
from gcvln.ports import Detector
from gcvln.types import CameraIntrinsics, Detection, Pose3D, RgbdFrame
from testbench.errors import BadInputError, DriverError, MissingDependencyError
from testbench.runner.on_robot.hardware_config import (
    DetectorConfig,
    HttpDetectorConfig,
    TorchScriptDetectorConfig,
)
from testbench.runner.on_robot.pacing import SERVICE_PERIOD_S

log = logging.getLogger(__name__)

PROBE_SIZE_PX = 32  # the pre-flight image: black, PROBE_SIZE_PX square
PROBE_PROMPT = ("object",)


class ServicedDetector:
    """Detector port around another: with `service` set, detect() runs the inner detector in a
    worker thread and calls service() every period_s on the calling thread until it is done.

    service() may raise (a base fault): that ends the detection call with the fault; when it
    returns False (a stop was requested) the call stops waiting and returns no detections (the
    worker ends on its own, within the inner detector's timeout)."""

    def __init__(self, detector: Detector, period_s: float = SERVICE_PERIOD_S) -> None:
        self.detector = detector
        self.period_s = period_s
        self.service: Callable[[], bool | None] | None = None
        self.abandoned = 0  # detections given up on a stop request
        self.calls = 0
        self.serviced = 0  # service() calls made while a detection ran

    @property
    def class_names(self) -> list[str] | None:
        """The inner detector's closed vocabulary, None when it is open."""
        names = getattr(self.detector, "class_names", None)
        return list(names) if names is not None else None

    def detect(self, frame: RgbdFrame, labels: Sequence[str]) -> list[Detection]:
        self.calls += 1
        service = self.service
        if service is None:
            return self.detector.detect(frame, labels)
        outcome: dict[str, Any] = {}
        done = threading.Event()

        def work() -> None:
            try:
                outcome["detections"] = self.detector.detect(frame, labels)
            except BaseException as exc:  # handed to the calling thread
                outcome["error"] = exc
            finally:
                done.set()

        threading.Thread(target=work, name="detector", daemon=True).start()
        while not done.wait(self.period_s):
            self.serviced += 1
            if service() is False:
                self.abandoned += 1
                log.warning("stop requested: not waiting for the detection in progress")
                return []
        if "error" in outcome:
            raise outcome["error"]
        detections: list[Detection] = outcome["detections"]
        return detections


def open_detector(
    config: DetectorConfig,
    config_dir: Path,
    label_filter: Callable[[str, str], bool] | None = None,
    config_file: str = "the hardware config",
) -> ServicedDetector:
    """Build the configured detector and check it answers (see the module docstring).

    `label_filter(prompt, label)` decides which of a closed-vocabulary model's labels answer a
    prompt (the agent's label matcher); `config_dir` is where a relative model path starts."""
    if isinstance(config, HttpDetectorConfig):
        detector: Detector = _http(config, config_file)
    else:
        detector = _torchscript(config, config_dir, label_filter, config_file)
    return ServicedDetector(detector)


def _http(config: HttpDetectorConfig, config_file: str) -> Detector:
    from gcvln.perception.http_detector import HttpDetector

    try:
        probe = HttpDetector(config.url, timeout_s=config.timeout_s, retries=0)
        detections = probe.detect(probe_frame(), PROBE_PROMPT)
    except PerceptionError as exc:
        raise DriverError(
            f"detector not answering: {exc} (detector.url in {config_file}); nothing was started"
        ) from exc
    log.info("detection server at %s answered (%d detections)", config.url, len(detections))
    return HttpDetector(config.url, timeout_s=config.timeout_s, retries=config.retries)


def _torchscript(
    config: TorchScriptDetectorConfig,
    config_dir: Path,
    label_filter: Callable[[str, str], bool] | None,
    config_file: str,
) -> Detector:
    from gcvln.perception.torchscript_detector import TorchScriptDetector

    if importlib.util.find_spec("torch") is None:
        raise MissingDependencyError(
            "the TorchScript detector needs torch: pip install 'gcvln-testbench[embed]';"
            " nothing was started"
        )
    path = config.resolved_path(config_dir)
    try:
        return TorchScriptDetector(
            path, config.class_names, config.device, config.score_threshold, label_filter
        )
    except PerceptionError as exc:
        raise BadInputError(f"{config_file}: detector: {exc}; nothing was started") from exc


def probe_frame() -> RgbdFrame:
    """A black PROBE_SIZE_PX square frame at 1 m depth (what the pre-flight request sends)."""
    n = PROBE_SIZE_PX
    return RgbdFrame(
        np.zeros((n, n, 3), np.uint8),
        np.ones((n, n), np.float32),
        CameraIntrinsics.from_hfov(n, n, 90.0),
        Pose3D(),
        0.0,
    )


__all__ = ["PROBE_SIZE_PX", "ServicedDetector", "open_detector", "probe_frame"]
