"""The LLM decomposer against a real HTTP server on 127.0.0.1 that answers as scripted."""

from __future__ import annotations

import json
import logging
import sys
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

import pytest

from gcvln.errors import ConfigError, DecomposerError, InstructionError
from gcvln.instruction import Direction, Relation, make_decomposer
from gcvln.instruction.llm import LlmConfig, LlmDecomposer, MissingDependencyError

API_KEY = "sk-test-secret-1234"
GOOD = {
    "stage 1": {
        "waypoint position": "front",
        "connected nodes": [{"node": "door", "object position": "through"}],
    },
    "stage 2": {
        "waypoint position": "left",
        "turn": 45,
        "connected nodes": [{"node": "chair", "object position": "near", "ordinal": 2}],
    },
}
GOOD_TEXT = json.dumps(GOOD)


@dataclass
class Script:
    """What the server answers, one entry per request (the last one repeats)."""

    replies: list[tuple[str, Any]] = field(default_factory=list)
    requests: list[dict[str, Any]] = field(default_factory=list)
    headers: list[dict[str, str]] = field(default_factory=list)
    release: threading.Event = field(default_factory=threading.Event)


def _handler(script: Script) -> type[BaseHTTPRequestHandler]:
    class Handler(BaseHTTPRequestHandler):
        def log_message(self, *args: object) -> None:  # keep test output clean
            pass

        def do_POST(self) -> None:
            length = int(self.headers.get("Content-Length", "0"))
            script.requests.append(json.loads(self.rfile.read(length)))
            script.headers.append(dict(self.headers))
            index = min(len(script.requests), len(script.replies)) - 1
            kind, payload = script.replies[index]
            if kind == "hang":
                script.release.wait(5.0)
                return
            if kind == "status":
                self._send(int(payload), b'{"error": "scripted failure"}')
                return
            body = {"choices": [{"message": {"role": "assistant", "content": payload}}]}
            self._send(200, json.dumps(body).encode())

        def _send(self, status: int, body: bytes) -> None:
            try:
                self.send_response(status)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(body)))
                self.end_headers()
                self.wfile.write(body)
            except (BrokenPipeError, ConnectionResetError):
                pass

    return Handler


@pytest.fixture
def server() -> Iterator[tuple[str, Script]]:
    script = Script()
    httpd = ThreadingHTTPServer(("127.0.0.1", 0), _handler(script))
    httpd.daemon_threads = True
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{httpd.server_address[1]}/v1", script
    finally:
        script.release.set()
        httpd.shutdown()
        httpd.server_close()


def _decomposer(url: str, tmp_path: Path, **overrides: Any) -> LlmDecomposer:
    options: dict[str, Any] = {
        "base_url": url,
        "model": "test-model",
        "api_key": API_KEY,
        "timeout_s": 2.0,
        "max_retries": 2,
        "retry_backoff_s": 0.0,
        "cache_dir": tmp_path / "cache",
        "trust_env": False,
    }
    options.update(overrides)
    return LlmDecomposer(LlmConfig(**options))


def test_valid_json_reply(server: tuple[str, Script], tmp_path: Path) -> None:
    url, script = server
    script.replies = [("reply", GOOD_TEXT)]
    g = _decomposer(url, tmp_path).decompose("Go through the door, then stop at the chair.")
    assert [s.direction for s in g.stages] == [Direction.FRONT, Direction.LEFT]
    assert g.stages[1].turn_deg == 45.0
    assert g.stages[1].nodes[0].ordinal == 2
    assert script.headers[0]["Authorization"] == f"Bearer {API_KEY}"
    prompt = script.requests[0]["messages"][0]["content"]
    assert "Go through the door, then stop at the chair." in prompt
    for key in ('"distance"', '"turn"', '"ordinal"', '"room"', "waypoint position"):
        assert key in prompt
    assert script.requests[0]["model"] == "test-model"


@pytest.mark.parametrize(
    "reply",
    [
        f"```json\n{GOOD_TEXT}\n```",
        f"<think>First the door, then the chair {{maybe}}.</think>\n\n{GOOD_TEXT}",
    ],
)
def test_fenced_and_think_prefixed_replies(
    server: tuple[str, Script], tmp_path: Path, reply: str
) -> None:
    url, script = server
    script.replies = [("reply", reply)]
    g = _decomposer(url, tmp_path).decompose("Go through the door.")
    assert g.stages[0].nodes[0].relation is Relation.THROUGH
    assert len(script.requests) == 1


def test_invalid_json_is_retried_with_the_error_fed_back(
    server: tuple[str, Script], tmp_path: Path
) -> None:
    url, script = server
    script.replies = [("reply", '{"stage 1": {"waypoint position": front}}'), ("reply", GOOD_TEXT)]
    g = _decomposer(url, tmp_path).decompose("Go through the door.")
    assert len(g.stages) == 2
    assert len(script.requests) == 2
    retry = script.requests[1]["messages"]
    assert retry[1]["role"] == "assistant"
    assert "invalid JSON" in retry[2]["content"]


def test_schema_violation_fails_after_bounded_retries(
    server: tuple[str, Script], tmp_path: Path
) -> None:
    url, script = server
    bad = {"stage 1": {"waypoint position": "sideways", "connected nodes": []}}
    script.replies = [("reply", json.dumps(bad))]
    with pytest.raises(DecomposerError, match="sideways"):
        _decomposer(url, tmp_path, max_retries=2).decompose("Go sideways.")
    assert len(script.requests) == 3
    assert "sideways" in script.requests[2]["messages"][-1]["content"]


def test_http_500_is_retried(server: tuple[str, Script], tmp_path: Path) -> None:
    url, script = server
    script.replies = [("status", 500), ("reply", GOOD_TEXT)]
    g = _decomposer(url, tmp_path).decompose("Go through the door.")
    assert len(g.stages) == 2
    assert len(script.requests) == 2


def test_http_500_every_time_is_a_decomposer_error(
    server: tuple[str, Script], tmp_path: Path
) -> None:
    url, script = server
    script.replies = [("status", 500)]
    with pytest.raises(DecomposerError, match="HTTP 500"):
        _decomposer(url, tmp_path, max_retries=1).decompose("Go through the door.")
    assert len(script.requests) == 2


def test_http_401_is_not_retried_and_hides_the_key(
    server: tuple[str, Script], tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    url, script = server
    script.replies = [("status", 401)]
    caplog.set_level(logging.DEBUG)
    with pytest.raises(DecomposerError, match="HTTP 401") as info:
        _decomposer(url, tmp_path).decompose("Go through the door.")
    assert len(script.requests) == 1
    assert API_KEY not in str(info.value)
    assert API_KEY not in caplog.text


def test_a_hanging_server_times_out(server: tuple[str, Script], tmp_path: Path) -> None:
    url, script = server
    script.replies = [("hang", None)]
    start = time.monotonic()
    with pytest.raises(DecomposerError, match=r"no answer within 0\.2 s"):
        _decomposer(url, tmp_path, timeout_s=0.2, max_retries=1).decompose("Go.")
    assert time.monotonic() - start < 2.0
    assert len(script.requests) == 2


def test_cache_makes_reruns_free(server: tuple[str, Script], tmp_path: Path) -> None:
    url, script = server
    script.replies = [("reply", GOOD_TEXT)]
    first = _decomposer(url, tmp_path).decompose("Go through the door.")
    again = _decomposer(url, tmp_path).decompose("Go  through the door.")
    assert again == first
    assert len(script.requests) == 1
    _decomposer(url, tmp_path, model="other-model").decompose("Go through the door.")
    assert len(script.requests) == 2
    _decomposer(url, tmp_path, use_cache=False).decompose("Go through the door.")
    assert len(script.requests) == 3
    assert list((tmp_path / "cache").rglob("*.json"))


def test_empty_graph_reply_is_a_no_stage_error(server: tuple[str, Script], tmp_path: Path) -> None:
    url, script = server
    script.replies = [("reply", "{}")]
    with pytest.raises(InstructionError, match="no movement or destination found"):
        _decomposer(url, tmp_path, max_retries=0).decompose("Hello there.")


def test_fallback_to_rules_is_logged(
    server: tuple[str, Script], tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    url, script = server
    script.replies = [("status", 500)]
    caplog.set_level(logging.WARNING)
    g = _decomposer(url, tmp_path, max_retries=0, fallback_to_rules=True).decompose(
        "Walk past the sofa and stop at the lamp."
    )
    assert [n.name for s in g.stages for n in s.nodes] == ["sofa", "lamp"]
    assert "falling back to the rule decomposer" in caplog.text


def test_unreachable_server(tmp_path: Path) -> None:
    with pytest.raises(DecomposerError, match="cannot reach"):
        _decomposer("http://127.0.0.1:9/v1", tmp_path, max_retries=0).decompose("Go.")


def test_config_from_environment_and_key_not_in_repr() -> None:
    env = {
        "GCVLN_LLM_BASE_URL": "http://127.0.0.1:1/v1",
        "GCVLN_LLM_MODEL": "m",
        "GCVLN_LLM_API_KEY": API_KEY,
        "GCVLN_LLM_TIMEOUT_S": "7.5",
        "GCVLN_LLM_FALLBACK": "1",
    }
    config = LlmConfig.from_env(env, max_retries=4)
    assert (config.base_url, config.model, config.api_key) == (
        "http://127.0.0.1:1/v1",
        "m",
        API_KEY,
    )
    assert config.timeout_s == 7.5
    assert config.fallback_to_rules
    assert config.max_retries == 4
    assert API_KEY not in repr(config)


def test_missing_configuration_is_a_config_error(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in ("GCVLN_LLM_BASE_URL", "GCVLN_LLM_MODEL"):
        monkeypatch.delenv(name, raising=False)
    with pytest.raises(ConfigError, match="GCVLN_LLM_BASE_URL"):
        make_decomposer("llm")
    with pytest.raises(ConfigError, match="unknown LLM option"):
        make_decomposer("llm", colour="blue")
    with pytest.raises(ConfigError, match="unknown decomposer"):
        make_decomposer("oracle")


def test_missing_httpx_names_the_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "httpx", None)
    with pytest.raises(MissingDependencyError, match=r"pip install 'gcvln-testbench\[llm\]'"):
        LlmDecomposer(LlmConfig(base_url="http://127.0.0.1:1/v1", model="m"))


def test_cli_uses_the_llm_from_the_environment(
    server: tuple[str, Script],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    from testbench.cli import main

    url, script = server
    script.replies = [("reply", f"<think>easy</think>```json\n{GOOD_TEXT}\n```")]
    monkeypatch.setenv("GCVLN_LLM_BASE_URL", url)
    monkeypatch.setenv("GCVLN_LLM_MODEL", "cli-model")
    monkeypatch.setenv("GCVLN_LLM_API_KEY", API_KEY)
    monkeypatch.setenv("GCVLN_LLM_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setenv("NO_PROXY", "127.0.0.1")
    code = main(["decompose", "Go through the door.", "--decomposer", "llm"])
    out = capsys.readouterr()
    assert code == 0
    assert json.loads(out.out)["graph"] == GOOD
    assert API_KEY not in out.out + out.err
    assert script.requests[0]["model"] == "cli-model"
