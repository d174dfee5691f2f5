"""`testbench run --live`: a Foxglove WebSocket client sees the episode's topics while it runs."""

from __future__ import annotations

import base64
import json
import os
import socket
import struct
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
HALL = ROOT / "scenarios" / "hall.yaml"
# foxglove-sdk's server speaks the foxglove.websocket.v1 protocol under its newer name
# foxglove.sdk.v1 (the same messages); a client offers both, the server picks one
SUBPROTOCOLS = ["foxglove.sdk.v1", "foxglove.websocket.v1"]
MESSAGE_DATA = 0x01  # binary opcode: subscription id (u32), log time (u64), payload
TIME = 0x02  # binary opcode: server time (u64)
CONNECT_TIMEOUT_S = 180.0  # the run imports, builds the world, then starts the server
RECEIVE_TIMEOUT_S = 120.0


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def _live_run(port: int, out: Path, **popen: Any) -> subprocess.Popen[str]:
    """`testbench run hall.yaml --live --live-port PORT --out OUT` in a process of its own."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    args = ["run", str(HALL), "--live", "--live-port", str(port), "--out", str(out)]
    return subprocess.Popen([sys.executable, "-m", "testbench", *args], env=env, text=True, **popen)


def _connect(port: int, process: subprocess.Popen[str]) -> Any:
    from websockets.sync.client import connect

    deadline = time.monotonic() + CONNECT_TIMEOUT_S
    while True:
        try:
            return connect(f"ws://127.0.0.1:{port}", subprotocols=SUBPROTOCOLS, open_timeout=5)
        except OSError:
            if process.poll() is not None:
                pytest.fail(f"testbench run ended (status {process.returncode}) before serving")
            if time.monotonic() > deadline:
                pytest.fail(f"no live view on port {port} within {CONNECT_TIMEOUT_S} s")
            time.sleep(0.2)


def _decoder(channel: dict[str, Any]) -> Any:
    from mcap.records import Schema
    from mcap_protobuf.decoder import DecoderFactory

    schema = Schema(
        id=1,
        name=channel["schemaName"],
        encoding="protobuf",
        data=base64.b64decode(channel["schema"]),
    )
    return DecoderFactory().decoder_for("protobuf", schema)


@pytest.mark.slow
def test_a_websocket_client_receives_pose_and_images_before_the_run_ends(tmp_path: Path) -> None:
    port = _free_port()
    process = _live_run(port, tmp_path / "run", stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        ws = _connect(port, process)
        with ws:
            assert ws.subprotocol in SUBPROTOCOLS
            channels: dict[str, dict[str, Any]] = {}
            server_info: dict[str, Any] = {}
            deadline = time.monotonic() + RECEIVE_TIMEOUT_S
            while not {"/robot/pose", "/camera/color"} <= channels.keys():
                frame = ws.recv(timeout=max(deadline - time.monotonic(), 0.1))
                if isinstance(frame, str):
                    op = json.loads(frame)
                    if op["op"] == "serverInfo":
                        server_info = op
                    elif op["op"] == "advertise":
                        channels.update({c["topic"]: c for c in op["channels"]})
            assert "time" in server_info.get("capabilities", [])
            # the same topics and schemas as run.mcap
            assert channels["/robot/pose"]["schemaName"] == "foxglove.PoseInFrame"
            assert channels["/camera/color"]["schemaName"] == "foxglove.CompressedImage"
            assert channels["/camera/color"]["encoding"] == "protobuf"
            assert {"/tf", "/camera/depth", "/eval/pose", "/cmd_vel"} <= channels.keys()
            subscriptions = {1: channels["/robot/pose"], 2: channels["/camera/color"]}
            ws.send(
                json.dumps(
                    {
                        "op": "subscribe",
                        "subscriptions": [
                            {"id": sid, "channelId": c["id"]} for sid, c in subscriptions.items()
                        ],
                    }
                )
            )
            decoders = {sid: _decoder(c) for sid, c in subscriptions.items()}
            received: dict[int, tuple[int, Any]] = {}
            server_time_ns = None
            while len(received) < 2 or server_time_ns is None:
                frame = ws.recv(timeout=max(deadline - time.monotonic(), 0.1))
                if isinstance(frame, str):
                    continue
                if frame[0] == TIME:
                    (server_time_ns,) = struct.unpack_from("<Q", frame, 1)
                elif frame[0] == MESSAGE_DATA:
                    sid, log_time_ns = struct.unpack_from("<IQ", frame, 1)
                    received[sid] = (log_time_ns, decoders[sid](frame[13:]))
            assert process.poll() is None  # all of it before the run ended
        pose_time_ns, pose = received[1]
        assert pose.frame_id == "map" and 0.0 <= pose.pose.position.x <= 18.0
        assert pose_time_ns < 300 * 10**9  # simulated time, not the wall clock
        assert server_time_ns < 300 * 10**9
        _, image = received[2]
        assert image.format == "jpeg"
        pixels = cv2.imdecode(np.frombuffer(image.data, np.uint8), cv2.IMREAD_COLOR)
        assert pixels is not None and pixels.shape == (200, 320, 3)
    finally:
        process.kill()
        process.communicate(timeout=30)


def test_a_port_in_use_is_bad_input(tmp_path: Path) -> None:
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        process = _live_run(port, tmp_path / "run", stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        try:
            _, stderr = process.communicate(timeout=120)
        finally:
            process.kill()
    assert process.returncode == 2
    assert f"127.0.0.1:{port}" in stderr and "in use" in stderr
    assert "Traceback" not in stderr
    assert not (tmp_path / "run" / "result.json").exists()  # nothing ran
