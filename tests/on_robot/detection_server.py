"""A small Grounded-SAM-2-style detection server on 127.0.0.1 for on-robot tests: answers
POST /detect with the detections it is given (a box per label it is prompted for), records
every request, and can be made slow."""

from __future__ import annotations

import base64
import contextlib
import json
import socket
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any

import cv2
import numpy as np


@dataclass
class ServerState:
    """What the server answers and what it was asked (requests: decoded JSON bodies)."""

    labels: tuple[str, ...] = ()  # answered with a box when prompted for
    delay_s: float = 0.0
    fail_after: int | None = None  # answer HTTP 500 once this many requests were answered
    requests: list[dict[str, Any]] = field(default_factory=list)
    image_shapes: list[tuple[int, ...]] = field(default_factory=list)


class _Server(ThreadingHTTPServer):
    daemon_threads = True
    state: ServerState


class _Handler(BaseHTTPRequestHandler):
    server: _Server

    def log_message(self, *args: object) -> None:
        pass

    def do_POST(self) -> None:
        state = self.server.state
        body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
        state.requests.append(body)
        if state.fail_after is not None and len(state.requests) > state.fail_after:
            self.send_response(500)
            self.send_header("Content-Length", "0")
            self.end_headers()
            return
        png = np.frombuffer(base64.b64decode(body["image_png_b64"]), np.uint8)
        image = cv2.imdecode(png, cv2.IMREAD_COLOR)
        assert image is not None, "the request's image is not a PNG"
        state.image_shapes.append(tuple(image.shape))
        time.sleep(state.delay_s)
        h, w = image.shape[:2]
        prompted = {p.strip() for p in str(body["text_prompt"]).split(".") if p.strip()}
        detections = [
            {"label": label, "score": 0.9, "box_xyxy": [w // 4, h // 4, w // 2, h // 2]}
            for label in state.labels
            if label in prompted
        ]
        reply = json.dumps({"detections": detections}).encode()
        with contextlib.suppress(BrokenPipeError, ConnectionResetError):
            self.send_response(200)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(reply)))
            self.end_headers()
            self.wfile.write(reply)


@contextlib.contextmanager
def detection_server(state: ServerState | None = None) -> Iterator[tuple[str, ServerState]]:
    """(base URL, state) of a server running for the block, in a thread."""
    server = _Server(("127.0.0.1", 0), _Handler)
    server.state = state or ServerState()
    thread = threading.Thread(target=server.serve_forever, name="detection-server", daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}", server.state
    finally:
        server.shutdown()
        server.server_close()
        thread.join(timeout=2.0)


def closed_port_url() -> str:
    """A loopback URL nothing listens on (the port was just free)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    return f"http://127.0.0.1:{port}"
