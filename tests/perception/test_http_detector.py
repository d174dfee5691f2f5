"""HTTP detection client against a small server on loopback."""

from __future__ import annotations

import base64
import json
import socket
import threading
import time
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any

import cv2
import numpy as np
import pytest

from gcvln.errors import PerceptionError
from gcvln.perception.http_detector import HttpDetector, text_prompt
from gcvln.types import CameraIntrinsics, Pose3D, RgbdFrame

H, W = 40, 60


class _Server(ThreadingHTTPServer):
    mode = "ok"
    requests: list[dict[str, Any]]


class _Handler(BaseHTTPRequestHandler):
    server: _Server

    def log_message(self, *args: object) -> None:
        pass

    def do_POST(self) -> None:
        body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
        self.server.requests.append(body)
        mode = self.server.mode
        if mode == "slow":
            time.sleep(1.0)
        if mode == "500" or (mode == "flaky" and len(self.server.requests) == 1):
            self.send_response(500)
            self.end_headers()
            return
        if mode == "400":
            self.send_response(400)
            self.end_headers()
            return
        img = cv2.imdecode(np.frombuffer(base64.b64decode(body["image_png_b64"]), np.uint8), 1)
        assert img is not None
        mask = np.zeros(img.shape[:2], np.uint8)
        mask[10:20, 5:25] = 255
        _, png = cv2.imencode(".png", mask)
        dets = [
            {"label": "sofa", "score": 0.8, "box_xyxy": [5, 10, 25, 20],
             "mask_png_b64": base64.b64encode(png.tobytes()).decode()},
            {"label": "tv", "score": 0.6, "box_xyxy": [30, 0, 40, 5]},
        ]  # fmt: skip
        reply = b"not json" if mode == "garbage" else json.dumps({"detections": dets}).encode()
        try:
            self.send_response(200)
            self.send_header("Content-Type", "application/json")
            self.end_headers()
            self.wfile.write(reply)
        except (BrokenPipeError, ConnectionResetError):
            pass  # the client gave up waiting (the timeout test)


@pytest.fixture()
def server() -> Iterator[_Server]:
    srv = _Server(("127.0.0.1", 0), _Handler)
    srv.requests = []
    thread = threading.Thread(target=srv.serve_forever, daemon=True)
    thread.start()
    yield srv
    srv.shutdown()
    srv.server_close()


def _frame() -> RgbdFrame:
    rgb = np.zeros((H, W, 3), np.uint8)
    rgb[..., 0] = 200  # red in RGB
    return RgbdFrame(
        rgb, np.ones((H, W), np.float32), CameraIntrinsics.from_hfov(W, H, 90), Pose3D(), 0.0
    )


def _url(srv: _Server) -> str:
    return f"http://127.0.0.1:{srv.server_address[1]}"


def test_detections_round_trip(server: _Server) -> None:
    dets = HttpDetector(_url(server), timeout_s=2.0).detect(_frame(), ["sofa", "tv"])
    assert [d.label for d in dets] == ["sofa", "tv"]
    assert dets[0].mask.sum() == 200 and dets[0].mask[15, 10]
    assert dets[1].mask.sum() == 50 and dets[1].box_xyxy == (30.0, 0.0, 40.0, 5.0)
    req = server.requests[0]
    assert req["text_prompt"] == "sofa. tv."
    img = cv2.imdecode(np.frombuffer(base64.b64decode(req["image_png_b64"]), np.uint8), 1)
    assert img is not None
    assert tuple(img[0, 0]) == (0, 0, 200)  # sent as PNG in BGR order: red stays red


def test_retries_a_server_error_then_succeeds(server: _Server) -> None:
    server.mode = "flaky"
    dets = HttpDetector(_url(server), retries=2, backoff_s=0.01).detect(_frame(), ["sofa"])
    assert len(server.requests) == 2 and len(dets) == 2


@pytest.mark.parametrize(("mode", "match"), [("500", "did not answer after 3"), ("400", "refused"),
                                             ("garbage", "invalid JSON")])  # fmt: skip
def test_server_faults_are_perception_errors(server: _Server, mode: str, match: str) -> None:
    server.mode = mode
    with pytest.raises(PerceptionError, match=match):
        HttpDetector(_url(server), retries=2, backoff_s=0.01).detect(_frame(), ["sofa"])


def test_timeout_is_bounded(server: _Server) -> None:
    server.mode = "slow"
    t0 = time.monotonic()
    with pytest.raises(PerceptionError, match="did not answer"):
        HttpDetector(_url(server), timeout_s=0.2, retries=1, backoff_s=0.01).detect(_frame(), ["x"])
    assert time.monotonic() - t0 < 1.5


def test_server_down_is_a_clear_error() -> None:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]  # closed again: nothing listens there
    with pytest.raises(PerceptionError, match="start the server"):
        HttpDetector(f"http://127.0.0.1:{port}", retries=1, backoff_s=0.01).detect(_frame(), ["x"])
    with pytest.raises(PerceptionError, match="http://"):
        HttpDetector("localhost:8000")


def test_prompt_format_and_empty_labels() -> None:
    assert text_prompt(["Trash_Can", " sofa ", ""]) == "trash can. sofa."
    assert HttpDetector("http://127.0.0.1:9").detect(_frame(), []) == []
