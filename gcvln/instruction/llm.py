"""The LLM decomposer: an OpenAI-compatible chat API, validated replies, retries, on-disk cache.

Configuration: LlmConfig fields, or the environment (GCVLN_LLM_BASE_URL, GCVLN_LLM_MODEL,
GCVLN_LLM_API_KEY, GCVLN_LLM_TIMEOUT_S, GCVLN_LLM_DEADLINE_S, GCVLN_LLM_MAX_RETRIES,
GCVLN_LLM_MAX_REPLY_BYTES, GCVLN_LLM_CACHE_DIR, GCVLN_LLM_NO_CACHE, GCVLN_LLM_FALLBACK).
The server is not trusted: each request has an overall deadline and a size cap, replies are
parsed within fixed limits, and every error and log message has the credentials scrubbed.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

from gcvln.errors import ConfigError, DecomposerError, InstructionError
from gcvln.instruction.base import MAX_INSTRUCTION_CHARS
from gcvln.instruction.cache import DEFAULT_CACHE_DIR, GraphCache
from gcvln.instruction.extract import extract_json
from gcvln.instruction.graph import InstructionGraph
from gcvln.instruction.prompt import PROMPT_VERSION, build_prompt, feedback_message
from gcvln.instruction.reply_limits import check_graph_limits, loads_bounded
from gcvln.instruction.scrub import (
    Scrubber,
    credential_forms,
    scrub_library_logs,
    split_url_credentials,
)

log = logging.getLogger(__name__)

INSTALL_HINT = "pip install 'gcvln-testbench[llm]'"
_ENV_PREFIX = "GCVLN_LLM_"
MAX_WAIT_S = 86_400.0  # longest timeout or deadline accepted
DEFAULT_MAX_REPLY_BYTES = 256 * 1024
_REPLY_BYTES_RANGE = (1024, 64 * 1024 * 1024)
_ERROR_DETAIL_CHARS = 200
_MIN_ECHO_CHECK_CHARS = 8  # a reply holding a credential this long or longer is refused


class MissingDependencyError(DecomposerError):
    """An optional extra is not installed; the message names the pip command."""


@dataclass(frozen=True, repr=False)
class LlmConfig:
    """How to reach the chat API. base_url is the API root (e.g. http://host:8000/v1).

    timeout_s bounds each request as a whole (connect, headers and body); deadline_s, when
    set, bounds a whole decompose() call (all attempts and back-offs).
    """

    base_url: str = ""
    model: str = ""
    api_key: str = field(default="", repr=False)
    timeout_s: float = 60.0
    deadline_s: float | None = None
    max_retries: int = 2  # extra attempts after the first, on a bad reply or a server error
    retry_backoff_s: float = 0.5
    max_reply_bytes: int = DEFAULT_MAX_REPLY_BYTES  # reading stops past this many bytes
    temperature: float = 0.0
    max_tokens: int = 4096
    cache_dir: Path = DEFAULT_CACHE_DIR
    use_cache: bool = True
    fallback_to_rules: bool = False
    trust_env: bool = True  # honour HTTP(S)_PROXY and friends from the environment

    @classmethod
    def from_env(cls, env: dict[str, str] | None = None, **overrides: Any) -> LlmConfig:
        """Fields from GCVLN_LLM_* variables, then keyword overrides (None means unset)."""
        source = os.environ if env is None else env
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(overrides) - names)
        if unknown:
            raise ConfigError(
                f"unknown LLM option(s) {', '.join(unknown)}; known: {', '.join(sorted(names))}"
            )
        values: dict[str, Any] = {}
        text_fields = {"base_url": "BASE_URL", "model": "MODEL", "api_key": "API_KEY"}
        for name, suffix in text_fields.items():
            if source.get(_ENV_PREFIX + suffix):
                values[name] = source[_ENV_PREFIX + suffix]
        numeric = {
            "timeout_s": ("TIMEOUT_S", float),
            "deadline_s": ("DEADLINE_S", float),
            "max_retries": ("MAX_RETRIES", int),
            "max_reply_bytes": ("MAX_REPLY_BYTES", int),
        }
        for name, (suffix, kind) in numeric.items():
            raw = source.get(_ENV_PREFIX + suffix)
            if raw:
                try:
                    values[name] = kind(raw)
                except ValueError:
                    raise ConfigError(
                        f"{_ENV_PREFIX}{suffix}={raw[:40]!r} is not a number"
                    ) from None
        if source.get(_ENV_PREFIX + "CACHE_DIR"):
            values["cache_dir"] = Path(source[_ENV_PREFIX + "CACHE_DIR"])
        if _truthy(source.get(_ENV_PREFIX + "NO_CACHE")):
            values["use_cache"] = False
        if _truthy(source.get(_ENV_PREFIX + "FALLBACK")):
            values["fallback_to_rules"] = True
        values.update({k: v for k, v in overrides.items() if v is not None})
        if "cache_dir" in values:
            values["cache_dir"] = Path(values["cache_dir"])
        return cls(**values)

    def scrubber(self) -> Scrubber:
        """The scrubber for this configuration's credentials (API key, URL user:password)."""
        return Scrubber(credential_forms(self.api_key, self.base_url))

    def shown_url(self) -> str:
        """base_url as messages show it: without user:password@."""
        return self.scrubber().scrub(split_url_credentials(self.base_url)[0])

    def __repr__(self) -> str:
        shown = []
        for f in dataclasses.fields(self):
            if f.name == "api_key":
                continue
            value = self.shown_url() if f.name == "base_url" else getattr(self, f.name)
            shown.append(f"{f.name}={value!r}")
        return f"LlmConfig({', '.join(shown)})"

    def check(self) -> None:
        """ConfigError naming what is missing or out of range."""
        if not self.base_url:
            raise ConfigError(
                "the LLM decomposer needs a base URL: set GCVLN_LLM_BASE_URL"
                " (e.g. http://localhost:8000/v1) or pass base_url"
            )
        if not self.base_url.startswith(("http://", "https://")):
            raise ConfigError(
                f"LLM base URL must start with http:// or https://: {self.shown_url()}"
            )
        try:
            parts = urlsplit(split_url_credentials(self.base_url)[0])
            valid = bool(parts.hostname) and (parts.port is None or parts.port > 0)
        except ValueError:  # a bad port or IPv6 address
            valid = False
        if not valid:
            raise ConfigError(f"LLM base URL is not a valid http(s) URL: {self.shown_url()}")
        if not self.model:
            raise ConfigError("the LLM decomposer needs a model name: set GCVLN_LLM_MODEL")
        for name in ("timeout_s", "deadline_s"):
            value = getattr(self, name)
            if value is not None and not (math.isfinite(value) and 0 < value <= MAX_WAIT_S):
                raise ConfigError(f"LLM {name} must be in (0, {MAX_WAIT_S:g}] s, got {value}")
        if self.max_retries < 0 or self.max_retries > 10:
            raise ConfigError(f"LLM max_retries must be 0..10, got {self.max_retries}")
        low, high = _REPLY_BYTES_RANGE
        if not low <= self.max_reply_bytes <= high:
            raise ConfigError(
                f"LLM max_reply_bytes must be {low}..{high}, got {self.max_reply_bytes}"
            )


def _truthy(raw: str | None) -> bool:
    return bool(raw) and str(raw).strip().lower() in ("1", "true", "yes", "on")


class LlmDecomposer:
    """Decomposer backed by an OpenAI-compatible /chat/completions endpoint."""

    name = "llm"

    def __init__(self, config: LlmConfig) -> None:
        config.check()
        try:
            import httpx  # noqa: F401  (only checking that the optional extra is there)
        except ImportError:
            raise MissingDependencyError(
                f"the LLM decomposer needs httpx, which is not installed: {INSTALL_HINT}"
            ) from None
        from gcvln.instruction.bounded_http import DeadlineHttpClient

        self.config = config
        self._scrubber = config.scrubber()
        scrub_library_logs(self._scrubber)
        self._echo_scrubber = Scrubber(
            s
            for s in credential_forms(config.api_key, config.base_url)
            if len(s) >= _MIN_ECHO_CHECK_CHARS
        )
        self._cache = GraphCache(config.cache_dir) if config.use_cache else None
        self._shown_url = config.shown_url().rstrip("/")
        bare_url, user, password = split_url_credentials(config.base_url)
        self._url = bare_url.rstrip("/") + "/chat/completions"
        headers = {"Content-Type": "application/json"}
        auth = None
        if config.api_key:
            headers["Authorization"] = f"Bearer {config.api_key}"
        elif user or password:  # credentials in the URL: sent as Basic auth, never logged
            auth = (user, password)
        self._http = DeadlineHttpClient(headers, auth=auth, trust_env=config.trust_env)

    def close(self) -> None:
        self._http.close()

    def __enter__(self) -> LlmDecomposer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def decompose(self, text: str) -> InstructionGraph:
        if not isinstance(text, str) or not text.strip():
            raise InstructionError("empty instruction")
        if len(text.strip()) > MAX_INSTRUCTION_CHARS:
            raise InstructionError(
                f"instruction too long: {len(text.strip())} characters"
                f" (limit {MAX_INSTRUCTION_CHARS})"
            )
        key = ""
        if self._cache is not None:
            key = self._cache.key(text, self.config.model, PROMPT_VERSION)
            cached = self._cache.get(key)
            if cached is not None:
                log.debug("decomposition cache hit %s", key[:12])
                return cached
        try:
            graph = self._ask(text)
        except (DecomposerError, InstructionError) as exc:
            # the one exit for errors: whatever they quote from the server is scrubbed here
            reason = self._scrubber.scrub(exc)
            if not self.config.fallback_to_rules:
                raise type(exc)(reason) from None
            from gcvln.instruction.rules import RuleDecomposer

            self._warn("LLM decomposer failed (%s); falling back to the rule decomposer", reason)
            return RuleDecomposer().decompose(text)
        if self._cache is not None:
            self._cache.put(key, self._scrubber.scrub(text), self.config.model, graph)
        return graph

    def _warn(self, message: str, *args: object) -> None:
        """log.warning with the credentials scrubbed from the formatted message."""
        log.warning("%s", self._scrubber.scrub(message % args))

    def _ask(self, text: str) -> InstructionGraph:
        messages: list[dict[str, str]] = [{"role": "user", "content": build_prompt(text)}]
        attempts = 1 + self.config.max_retries
        deadline_s = self.config.deadline_s
        deadline = time.monotonic() + deadline_s if deadline_s is not None else math.inf
        last_reason = "no attempt made"
        last_instruction_error: InstructionError | None = None
        made = 0
        for attempt in range(1, attempts + 1):
            remaining_s = deadline - time.monotonic()
            if remaining_s <= 0:
                last_reason += f" (deadline of {deadline_s:g} s reached)"
                break
            made = attempt
            try:
                reply = self._post(messages, min(self.config.timeout_s, remaining_s))
            except _Retryable as exc:
                last_reason = str(exc)
                self._warn("LLM attempt %d/%d failed: %s", attempt, attempts, last_reason)
                if attempt < attempts:
                    pause_s = self.config.retry_backoff_s * attempt
                    time.sleep(max(0.0, min(pause_s, deadline - time.monotonic())))
                continue
            try:
                graph = self._parse(reply)
            except InstructionError as exc:
                last_reason = f"unusable reply: {exc}"
                last_instruction_error = exc
                self._warn("LLM attempt %d/%d: %s", attempt, attempts, last_reason)
                messages = [
                    *messages,
                    {"role": "assistant", "content": self._scrubber.scrub(reply[-4000:])},
                    {"role": "user", "content": feedback_message(self._scrubber.scrub(exc))},
                ]
                continue
            last_instruction_error = None
            return graph
        if last_instruction_error is not None and "no movement or destination" in str(
            last_instruction_error
        ):
            raise InstructionError(str(last_instruction_error))
        raise DecomposerError(
            f"LLM decomposer ({self.config.model} at {self._shown_url}) gave no usable"
            f" graph after {made} attempt(s): {last_reason}"
        )

    def _parse(self, reply: str) -> InstructionGraph:
        """The reply's graph, within reply_limits; InstructionError for any misfit."""
        if self._echo_scrubber.contains_secret(reply):
            raise InstructionError("the reply contains the API credentials; it is not used")
        try:
            data = extract_json(reply)
            check_graph_limits(data)
            return InstructionGraph.from_json(data)
        except InstructionError:
            raise
        except (ValueError, TypeError, KeyError, IndexError, RecursionError) as exc:
            # a gap in the limits must still end as an unusable reply, not a crash
            raise InstructionError(f"unusable reply ({type(exc).__name__})") from None

    def _post(self, messages: list[dict[str, str]], budget_s: float) -> str:
        from gcvln.instruction.bounded_http import RequestFailed

        body = {
            "model": self.config.model,
            "messages": messages,
            "temperature": self.config.temperature,
            "max_tokens": self.config.max_tokens,
        }
        where = f"{self._shown_url}/chat/completions"
        limit = self.config.max_reply_bytes
        try:
            reply = self._http.post_json(self._url, body, budget_s=budget_s, max_bytes=limit)
        except RequestFailed as exc:
            if exc.timed_out:
                raise _Retryable(str(exc)) from None
            raise _Retryable(f"cannot reach {where}: {exc}") from None
        status = reply.status
        if status >= 500 or status == 429:
            raise _Retryable(f"HTTP {status} from {where}")
        if not 200 <= status < 300:
            detail = reply.body.decode("utf-8", errors="replace").replace("\n", " ")
            raise DecomposerError(
                f"LLM API refused the request: HTTP {status} from {where}:"
                f" {self._scrubber.scrub(detail, max_chars=_ERROR_DETAIL_CHARS)}"
                " (check GCVLN_LLM_MODEL and GCVLN_LLM_API_KEY)"
            )
        if not reply.complete:
            raise _Retryable(f"the API's answer is larger than {limit} bytes")
        try:
            envelope = loads_bounded(reply.body.decode("utf-8", errors="replace"))
            content = envelope["choices"][0]["message"]["content"]
        except (ValueError, KeyError, IndexError, TypeError):
            raise _Retryable("the API's answer is not an OpenAI-style chat completion") from None
        if not isinstance(content, str):
            raise _Retryable("the API's answer has no text content")
        return content


class _Retryable(Exception):
    """A transient failure (timeout, 5xx, malformed envelope): worth another attempt."""
