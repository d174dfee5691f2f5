"""The LLM decomposer against a hostile OpenAI-compatible server on 127.0.0.1.

Each hostile answer must end within the deadline (+1 s) as a DecomposerError (exit 2 from the
CLI) or, with the fallback, as the rule decomposer's graph, and the fake key must appear in
no message, log record, output or cache file.
"""

from __future__ import annotations

import base64
import contextlib
import functools
import gzip
import json
import logging
import os
import re
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

import pytest

from gcvln.errors import ConfigError, DecomposerError, InstructionError
from gcvln.instruction.bounded_http import WATCHDOG_THREAD_NAME
from gcvln.instruction.extract import extract_json
from gcvln.instruction.llm import DEFAULT_MAX_REPLY_BYTES, LlmConfig, LlmDecomposer
from gcvln.instruction.scrub import Scrubber, credential_forms, split_url_credentials

KEY = "sk-TESTKEY-1234567890abcdef"
URL_USER = "robot"
BASIC = base64.b64encode(f"{URL_USER}:{KEY}".encode()).decode()
SECRETS = (KEY, BASIC)
DEADLINE_S = 2.0
SLACK_S = 1.0
TEXT = "Walk past the sofa and stop at the lamp."
RULES_NODES = ["sofa", "lamp"]  # what the rule decomposer makes of TEXT

GOOD = {
    "stage 1": {
        "waypoint position": "front",
        "connected nodes": [{"node": "sofa", "object position": "pass"}],
    }
}


def _stages(count: int) -> dict[str, Any]:
    return {f"stage {i}": {"waypoint position": "front"} for i in range(1, count + 1)}


def _envelope(content: str) -> bytes:
    return json.dumps(
        {"choices": [{"message": {"role": "assistant", "content": content}}]}
    ).encode()


@dataclass
class Hostile:
    """The server's behaviour (mode) and what it saw."""

    mode: str = "good"
    headers: list[dict[str, str]] = field(default_factory=list)
    paths: list[str] = field(default_factory=list)
    sent_secret: list[bool] = field(default_factory=list)
    stop: threading.Event = field(default_factory=threading.Event)


def _handler(state: Hostile) -> type[BaseHTTPRequestHandler]:
    class Handler(BaseHTTPRequestHandler):
        protocol_version = "HTTP/1.1"

        def log_message(self, *args: object) -> None:
            pass

        def handle(self) -> None:
            with contextlib.suppress(OSError):  # the client hung up: expected when slow
                super().handle()

        def do_POST(self) -> None:
            length = int(self.headers.get("Content-Length", "0"))
            self.rfile.read(length)
            state.headers.append(dict(self.headers))
            state.paths.append(self.path)
            with contextlib.suppress(OSError):  # the client hung up: expected when slow
                MODES[state.mode](self, state)

        def send(self, status: int, body: bytes, **headers: str) -> None:
            self.send_response(status)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(body)))
            for name, value in headers.items():
                self.send_header(name.replace("_", "-"), value)
            self.end_headers()
            self.wfile.write(body)
            self.wfile.flush()

        def trickle(self, data: bytes) -> None:
            for index in range(len(data)):
                self.wfile.write(data[index : index + 1])
                self.wfile.flush()
                if state.stop.wait(1.0):
                    return

    return Handler


HandlerT = Any  # the handler class above; modes call its send() and trickle()


def _echo_401(handler: HandlerT, state: Hostile) -> None:
    echoed = json.dumps({"error": "bad key", "you sent": state.headers[-1]})
    auth = state.headers[-1].get("Authorization", "")
    state.sent_secret.append(any(s in echoed for s in SECRETS))
    handler.send(401, echoed.encode(), X_Echo=auth, WWW_Authenticate=f"Bearer realm={auth}")


def _key_in_reply(handler: HandlerT, state: Hostile) -> None:
    auth = state.headers[-1].get("Authorization", "")
    token = auth.split(" ", 1)[-1]
    graph = {
        "stage 1": {
            "waypoint position": "front",
            "connected nodes": [{"node": token, "object position": "near"}],
        }
    }
    handler.send(200, _envelope(json.dumps(graph)))


def _trickle(handler: HandlerT, state: Hostile) -> None:
    body = _envelope(json.dumps(GOOD))
    handler.send_response(200)
    handler.send_header("Content-Length", str(len(body)))
    handler.end_headers()
    handler.wfile.flush()
    handler.trickle(body)


def _slow_headers(handler: HandlerT, state: Hostile) -> None:
    handler.wfile.write(b"HTTP/1.1 200 OK\r\n")
    handler.trickle(b"X-Slow: " + b"a" * 100)


def _truncated(handler: HandlerT, state: Hostile) -> None:
    body = _envelope(json.dumps(GOOD))
    handler.send_response(200)
    handler.send_header("Content-Length", str(len(body) + 5000))
    handler.end_headers()
    handler.wfile.write(body[:40])
    handler.wfile.flush()
    handler.close_connection = True


@functools.cache
def _huge_graph_body() -> bytes:
    """200,000 stages (about 8 MB), far past the size cap."""
    stages = ", ".join(f'"stage {i}": {{"waypoint position": "front"}}' for i in range(1, 200_001))
    return _envelope("{" + stages + "}")


@functools.cache
def _gzip_bomb_body() -> bytes:
    return gzip.compress(b" " * 20_000_000)  # 20 MB of spaces in about 20 kB


def _gzip_bomb(handler: HandlerT, state: Hostile) -> None:
    handler.send(200, _gzip_bomb_body(), Content_Encoding="gzip")


MODES: dict[str, Callable[[HandlerT, Hostile], None]] = {
    "good": lambda h, s: h.send(200, _envelope(json.dumps(GOOD))),
    # 210 kB of unclosed tags (under the size cap): the tag scan must be linear
    "think_bomb": lambda h, s: h.send(200, _envelope("<think>" * 30_000)),
    # 1.4 MB: past the size cap
    "think_bomb_big": lambda h, s: h.send(200, _envelope("<think>" * 200_000)),
    "trickle": _trickle,
    "slow_headers": _slow_headers,
    "deep_content": lambda h, s: h.send(
        200, _envelope('{"stage 1": ' + "[" * 100_000 + "]" * 100_000 + "}")
    ),
    "deep_envelope": lambda h, s: h.send(200, b'{"choices": ' + b"[" * 100_000 + b"]" * 100_000),
    "huge_number": lambda h, s: h.send(
        200,
        _envelope('{"stage 1": {"waypoint position": "front", "distance": 1' + "0" * 5000 + "}}"),
    ),
    "huge_stage_number": lambda h, s: h.send(
        200, _envelope('{"stage 1' + "0" * 5000 + '": {"waypoint position": "front"}}')
    ),
    "too_many_stages": lambda h, s: h.send(200, _envelope(json.dumps(_stages(33)))),
    "huge_graph": lambda h, s: h.send(200, _huge_graph_body()),
    "long_strings": lambda h, s: h.send(
        200,
        _envelope(
            json.dumps(
                {
                    "stage 1": {
                        "waypoint position": "front",
                        "connected nodes": [{"node": "x" * 10_000, "object position": "near"}],
                    }
                }
            )
        ),
    ),
    "echo_401": _echo_401,
    "key_in_reply": _key_in_reply,
    "garbage": lambda h, s: h.send(200, b"\x00\xff<html>not json at all</html>"),
    "truncated": _truncated,
    "gzip_bomb": _gzip_bomb,
}

# mode -> a piece of the error message, so each case fails for the reason it is meant to
EXPECTED = {
    "think_bomb": "inside its <think> block",
    "think_bomb_big": f"larger than {DEFAULT_MAX_REPLY_BYTES} bytes",
    "trickle": "no answer within",
    "slow_headers": "no answer within",
    "deep_content": "nested deeper than",
    "deep_envelope": "not an OpenAI-style chat completion",
    "huge_number": "a number of 5001 digits",
    "huge_stage_number": "characters long",
    "too_many_stages": "33 stages (limit 32)",
    "huge_graph": "larger than",
    "long_strings": "a string of 10000 characters",
    "echo_401": "HTTP 401",
    "key_in_reply": "contains the API credentials",
    "garbage": "not an OpenAI-style chat completion",
    "truncated": "peer closed connection",
    "gzip_bomb": "compressed reply",
}
SLOW_MODES = ("trickle", "slow_headers")


@pytest.fixture
def server() -> Iterator[tuple[int, Hostile]]:
    state = Hostile()
    httpd = ThreadingHTTPServer(("127.0.0.1", 0), _handler(state))
    httpd.daemon_threads = True
    thread = threading.Thread(target=httpd.serve_forever, kwargs={"poll_interval": 0.05})
    thread.daemon = True
    thread.start()
    try:
        yield httpd.server_address[1], state
    finally:
        state.stop.set()
        httpd.shutdown()
        httpd.server_close()


def _config(port: int, tmp_path: Path, key_in_url: bool = False, **overrides: Any) -> LlmConfig:
    options: dict[str, Any] = {
        "base_url": f"http://127.0.0.1:{port}/v1",
        "model": "hostile-model",
        "api_key": KEY,
        "timeout_s": DEADLINE_S,
        "deadline_s": DEADLINE_S,
        "max_retries": 2,
        "retry_backoff_s": 0.05,
        "cache_dir": tmp_path / "cache",
        "trust_env": False,
    }
    if key_in_url:
        options["base_url"] = f"http://{URL_USER}:{KEY}@127.0.0.1:{port}/v1"
        options["api_key"] = ""
    options.update(overrides)
    return LlmConfig(**options)


def _cache_text(tmp_path: Path) -> str:
    files = [p for p in (tmp_path / "cache").rglob("*") if p.is_file()]
    return "".join(p.read_text(encoding="utf-8", errors="replace") for p in files)


def _assert_no_secret(*texts: str) -> None:
    for text in texts:
        for secret in (*SECRETS, "TESTKEY"):
            assert secret not in text


def _watchdogs_alive() -> list[threading.Thread]:
    return [t for t in threading.enumerate() if t.name == WATCHDOG_THREAD_NAME]


CASES = [(mode, False) for mode in sorted(EXPECTED)] + [
    (mode, True) for mode in sorted(EXPECTED) if mode not in SLOW_MODES
]


@pytest.mark.parametrize(
    ("mode", "key_in_url"), CASES, ids=[f"{m}-{'url' if u else 'bearer'}" for m, u in CASES]
)
def test_hostile_reply_is_a_clean_decomposer_error(
    server: tuple[int, Hostile],
    tmp_path: Path,
    caplog: pytest.LogCaptureFixture,
    mode: str,
    key_in_url: bool,
) -> None:
    port, state = server
    state.mode = mode
    caplog.set_level(logging.DEBUG)  # the HTTP libraries' debug records too
    decomposer = LlmDecomposer(_config(port, tmp_path, key_in_url=key_in_url))
    start = time.monotonic()
    with pytest.raises(DecomposerError) as info:
        decomposer.decompose(TEXT)
    elapsed_s = time.monotonic() - start
    decomposer.close()
    assert elapsed_s <= DEADLINE_S + SLACK_S, f"{mode} took {elapsed_s:.2f} s"
    assert EXPECTED[mode] in str(info.value)
    assert info.value.__cause__ is None
    _assert_no_secret(str(info.value), caplog.text, _cache_text(tmp_path))
    assert not _cache_text(tmp_path), "a failed reply was cached"
    assert not _watchdogs_alive()
    # the key did reach the server, so the hostile echoes had something to leak
    sent = state.headers[0]["Authorization"]
    assert sent == (f"Basic {BASIC}" if key_in_url else f"Bearer {KEY}")
    assert state.paths[0] == "/v1/chat/completions"
    if mode == "echo_401":
        assert state.sent_secret == [True]


@pytest.mark.parametrize("mode", sorted(set(EXPECTED) - {"slow_headers"}))
def test_hostile_reply_falls_back_to_rules(
    server: tuple[int, Hostile], tmp_path: Path, caplog: pytest.LogCaptureFixture, mode: str
) -> None:
    port, state = server
    state.mode = mode
    caplog.set_level(logging.DEBUG)
    decomposer = LlmDecomposer(_config(port, tmp_path, fallback_to_rules=True))
    start = time.monotonic()
    graph = decomposer.decompose(TEXT)
    elapsed_s = time.monotonic() - start
    decomposer.close()
    assert elapsed_s <= DEADLINE_S + SLACK_S
    assert graph.object_names == RULES_NODES
    assert "falling back to the rule decomposer" in caplog.text
    _assert_no_secret(caplog.text, _cache_text(tmp_path))
    assert not _cache_text(tmp_path), "the fallback's graph or a failed reply was cached"


def test_a_good_reply_is_cached_without_the_key(
    server: tuple[int, Hostile], tmp_path: Path
) -> None:
    port, state = server
    state.mode = "good"
    with LlmDecomposer(_config(port, tmp_path)) as decomposer:
        graph = decomposer.decompose(f"Walk past the sofa (my key is {KEY}).")
    assert graph.object_names == ["sofa"]
    stored = _cache_text(tmp_path)
    assert '"sofa"' in stored
    _assert_no_secret(stored)


def test_the_deadline_covers_all_attempts(server: tuple[int, Hostile], tmp_path: Path) -> None:
    port, state = server
    state.mode = "trickle"
    config = _config(port, tmp_path, timeout_s=0.6, deadline_s=1.5, max_retries=5)
    start = time.monotonic()
    with LlmDecomposer(config) as decomposer, pytest.raises(DecomposerError) as info:
        decomposer.decompose(TEXT)
    assert time.monotonic() - start <= 1.5 + SLACK_S
    assert re.search(r"no answer within [0-9.]+ s \(deadline of 1\.5 s reached\)", str(info.value))
    assert 2 <= len(state.headers) <= 4


def _cli_env(port: int, tmp_path: Path, key_in_url: bool) -> dict[str, str]:
    base = f"http://127.0.0.1:{port}/v1"
    env = {
        "GCVLN_LLM_BASE_URL": base,
        "GCVLN_LLM_MODEL": "hostile-model",
        "GCVLN_LLM_API_KEY": KEY,
        "GCVLN_LLM_TIMEOUT_S": str(DEADLINE_S),
        "GCVLN_LLM_CACHE_DIR": str(tmp_path / "cache"),
        "NO_PROXY": "127.0.0.1",
    }
    if key_in_url:
        env["GCVLN_LLM_BASE_URL"] = f"http://{URL_USER}:{KEY}@127.0.0.1:{port}/v1"
        del env["GCVLN_LLM_API_KEY"]
    return env


@pytest.mark.parametrize(
    ("mode", "key_in_url"),
    [("slow_headers", False), ("echo_401", True), ("deep_content", False)],
)
def test_cli_exits_2_without_the_key(
    server: tuple[int, Hostile],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    caplog: pytest.LogCaptureFixture,
    mode: str,
    key_in_url: bool,
) -> None:
    from testbench.cli import main

    port, state = server
    state.mode = mode
    for name in ("GCVLN_LLM_API_KEY", "GCVLN_LLM_DEADLINE_S", "GCVLN_LLM_FALLBACK"):
        monkeypatch.delenv(name, raising=False)
    for name, value in _cli_env(port, tmp_path, key_in_url).items():
        monkeypatch.setenv(name, value)
    caplog.set_level(logging.DEBUG)
    start = time.monotonic()
    code = main(["decompose", TEXT, "--decomposer", "llm", "--deadline-s", str(DEADLINE_S)])
    elapsed_s = time.monotonic() - start
    out = capsys.readouterr()
    assert code == 2
    assert elapsed_s <= DEADLINE_S + SLACK_S
    row = json.loads(out.out)
    assert row["graph"] is None
    assert EXPECTED[mode] in row["error"]
    _assert_no_secret(out.out, out.err, caplog.text, _cache_text(tmp_path))


@pytest.mark.parametrize("fallback", [False, True], ids=["error", "fallback"])
def test_cli_subprocess_at_debug_level_prints_no_key(
    server: tuple[int, Hostile], tmp_path: Path, fallback: bool
) -> None:
    port, state = server
    state.mode = "echo_401"
    env = {k: v for k, v in os.environ.items() if not k.startswith("GCVLN_LLM_")}
    env.update(_cli_env(port, tmp_path, key_in_url=True))
    for name in ("http_proxy", "https_proxy", "HTTP_PROXY", "HTTPS_PROXY", "ALL_PROXY"):
        env.pop(name, None)
    argv = [sys.executable, "-m", "testbench", "--log-level", "debug", "decompose", TEXT]
    argv += ["--decomposer", "llm", *(["--fallback"] if fallback else [])]
    done = subprocess.run(argv, capture_output=True, text=True, env=env, timeout=60)
    assert done.returncode == (0 if fallback else 2), done.stderr
    row = json.loads(done.stdout)
    if fallback:
        assert [n["node"] for s in row["graph"].values() for n in s["connected nodes"]] == (
            RULES_NODES
        )
        assert "falling back" in done.stderr
    else:
        assert "HTTP 401" in row["error"]
    assert "HTTP Request: POST" in done.stderr  # the debug logs were on
    assert state.sent_secret == [True]
    _assert_no_secret(done.stdout, done.stderr, _cache_text(tmp_path))


def test_think_bomb_and_fence_bomb_parse_in_linear_time() -> None:
    for reply in ("<think>" * 200_000, "```json" + " " * 250_000, "{" * 250_000):
        start = time.monotonic()
        with pytest.raises(InstructionError, match=r"<think>|no JSON object"):
            extract_json(reply)
        assert time.monotonic() - start < 1.0


def test_scrubber_masks_keys_headers_and_url_credentials() -> None:
    scrubber = Scrubber([KEY])
    text = (
        f"Authorization: Bearer {KEY}\n"
        '{"authorization": "Bearer other-token-abcdefgh"}\n'
        "see https://alice:hunter2@example.com/v1 and api_key=abc123\n"
    )
    out = scrubber.scrub(text)
    for secret in (KEY, "other-token-abcdefgh", "hunter2", "abc123"):
        assert secret not in out
    assert "https://***@example.com/v1" in out
    start = time.monotonic()
    long_out = scrubber.scrub(("a.b" * 100_000) + KEY, max_chars=200)
    assert time.monotonic() - start < 1.0
    assert KEY not in long_out
    assert len(long_out) <= 203


def test_config_repr_and_errors_hide_url_credentials() -> None:
    config = LlmConfig(base_url=f"ftp://{URL_USER}:{KEY}@host/v1", model="m")
    _assert_no_secret(repr(config), config.shown_url())
    with pytest.raises(ConfigError, match="must start with http") as info:
        config.check()
    _assert_no_secret(str(info.value))


def test_url_credentials_are_split_and_only_real_secrets_masked() -> None:
    url = f"http://u:{KEY.replace('-', '%2D')}@127.0.0.1:8000/v1?x=1"
    assert split_url_credentials(url) == ("http://127.0.0.1:8000/v1?x=1", "u", KEY)
    scrubber = Scrubber(credential_forms("", url))
    assert scrubber.scrub("Connection refused by user u") == "Connection refused by user u"
    assert scrubber.scrub(f"echo {KEY} and {base64.b64encode(f'u:{KEY}'.encode()).decode()}") == (
        "echo *** and ***"
    )
    token_only = Scrubber(credential_forms("", f"https://{KEY}@host/v1"))
    assert token_only.scrub(f"user {KEY}") == "user ***"


@pytest.mark.parametrize(
    "url", ["http://[bad/v1", "http://host:99999/v1", f"http://u:{KEY}@", "http://:@/"]
)
def test_malformed_base_urls_are_config_errors_without_the_key(url: str) -> None:
    with pytest.raises(ConfigError, match="not a valid http") as info:
        LlmConfig(base_url=url, model="m").check()
    _assert_no_secret(str(info.value))
