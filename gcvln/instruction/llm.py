"""The LLM decomposer: an OpenAI-compatible chat API, validated replies, retries, on-disk cache.

Configuration: LlmConfig fields, or the environment (GCVLN_LLM_BASE_URL, GCVLN_LLM_MODEL,
GCVLN_LLM_API_KEY, GCVLN_LLM_TIMEOUT_S, GCVLN_LLM_MAX_RETRIES, GCVLN_LLM_CACHE_DIR,
GCVLN_LLM_NO_CACHE, GCVLN_LLM_FALLBACK). The API key is sent as a bearer token and never
logged or shown in errors.
"""

from __future__ import annotations

import dataclasses
import logging
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from gcvln.errors import ConfigError, DecomposerError, InstructionError
from gcvln.instruction.base import MAX_INSTRUCTION_CHARS
from gcvln.instruction.cache import DEFAULT_CACHE_DIR, GraphCache
from gcvln.instruction.extract import extract_json
from gcvln.instruction.graph import InstructionGraph
from gcvln.instruction.prompt import PROMPT_VERSION, build_prompt, feedback_message

log = logging.getLogger(__name__)

INSTALL_HINT = "pip install 'gcvln-testbench[llm]'"
_ENV_PREFIX = "GCVLN_LLM_"


class MissingDependencyError(DecomposerError):
    """An optional extra is not installed; the message names the pip command."""


@dataclass(frozen=True)
class LlmConfig:
    """How to reach the chat API. base_url is the API root (e.g. http://host:8000/v1)."""

    base_url: str = ""
    model: str = ""
    api_key: str = field(default="", repr=False)
    timeout_s: float = 60.0
    max_retries: int = 2  # extra attempts after the first, on a bad reply or a server error
    retry_backoff_s: float = 0.5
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
        numeric = {"timeout_s": ("TIMEOUT_S", float), "max_retries": ("MAX_RETRIES", int)}
        for name, (suffix, kind) in numeric.items():
            raw = source.get(_ENV_PREFIX + suffix)
            if raw:
                try:
                    values[name] = kind(raw)
                except ValueError:
                    raise ConfigError(f"{_ENV_PREFIX}{suffix}={raw!r} is not a number") from None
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

    def check(self) -> None:
        """ConfigError naming what is missing or out of range."""
        if not self.base_url:
            raise ConfigError(
                "the LLM decomposer needs a base URL: set GCVLN_LLM_BASE_URL"
                " (e.g. http://localhost:8000/v1) or pass base_url"
            )
        if not self.base_url.startswith(("http://", "https://")):
            raise ConfigError(f"LLM base URL must start with http:// or https://: {self.base_url}")
        if not self.model:
            raise ConfigError("the LLM decomposer needs a model name: set GCVLN_LLM_MODEL")
        if not self.timeout_s > 0:
            raise ConfigError(f"LLM timeout_s must be positive, got {self.timeout_s}")
        if self.max_retries < 0 or self.max_retries > 10:
            raise ConfigError(f"LLM max_retries must be 0..10, got {self.max_retries}")


def _truthy(raw: str | None) -> bool:
    return bool(raw) and str(raw).strip().lower() in ("1", "true", "yes", "on")


class LlmDecomposer:
    """Decomposer backed by an OpenAI-compatible /chat/completions endpoint."""

    name = "llm"

    def __init__(self, config: LlmConfig) -> None:
        config.check()
        try:
            import httpx
        except ImportError:
            raise MissingDependencyError(
                f"the LLM decomposer needs httpx, which is not installed: {INSTALL_HINT}"
            ) from None
        self.config = config
        self._httpx = httpx
        self._cache = GraphCache(config.cache_dir) if config.use_cache else None
        self._url = config.base_url.rstrip("/") + "/chat/completions"
        headers = {"Content-Type": "application/json"}
        if config.api_key:
            headers["Authorization"] = f"Bearer {config.api_key}"
        self._client = httpx.Client(
            headers=headers, timeout=httpx.Timeout(config.timeout_s), trust_env=config.trust_env
        )

    def close(self) -> None:
        self._client.close()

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
            if not self.config.fallback_to_rules:
                raise
            from gcvln.instruction.rules import RuleDecomposer

            log.warning("LLM decomposer failed (%s); falling back to the rule decomposer", exc)
            return RuleDecomposer().decompose(text)
        if self._cache is not None:
            self._cache.put(key, text, self.config.model, graph)
        return graph

    def _ask(self, text: str) -> InstructionGraph:
        messages: list[dict[str, str]] = [{"role": "user", "content": build_prompt(text)}]
        attempts = 1 + self.config.max_retries
        last_reason = "no attempt made"
        last_instruction_error: InstructionError | None = None
        for attempt in range(1, attempts + 1):
            try:
                reply = self._post(messages)
            except _Retryable as exc:
                last_reason = str(exc)
                log.warning("LLM attempt %d/%d failed: %s", attempt, attempts, last_reason)
                if attempt < attempts:
                    time.sleep(self.config.retry_backoff_s * attempt)
                continue
            try:
                graph = InstructionGraph.from_json(extract_json(reply))
            except InstructionError as exc:
                last_reason = f"unusable reply: {exc}"
                last_instruction_error = exc
                log.warning("LLM attempt %d/%d: %s", attempt, attempts, last_reason)
                messages = [
                    *messages,
                    {"role": "assistant", "content": reply[-4000:]},
                    {"role": "user", "content": feedback_message(str(exc))},
                ]
                continue
            last_instruction_error = None
            return graph
        if last_instruction_error is not None and "no movement or destination" in str(
            last_instruction_error
        ):
            raise InstructionError(str(last_instruction_error))
        raise DecomposerError(
            f"LLM decomposer ({self.config.model} at {self.config.base_url}) gave no usable"
            f" graph after {attempts} attempt(s): {last_reason}"
        )

    def _post(self, messages: list[dict[str, str]]) -> str:
        httpx = self._httpx
        body = {
            "model": self.config.model,
            "messages": messages,
            "temperature": self.config.temperature,
            "max_tokens": self.config.max_tokens,
        }
        try:
            response = self._client.post(self._url, json=body)
        except httpx.TimeoutException:
            raise _Retryable(f"no answer within {self.config.timeout_s:g} s") from None
        except httpx.HTTPError as exc:
            raise _Retryable(f"cannot reach {self._url}: {type(exc).__name__}: {exc}") from None
        if response.status_code >= 500 or response.status_code == 429:
            raise _Retryable(f"HTTP {response.status_code} from {self._url}")
        if response.status_code >= 400:
            detail = response.text[:200].replace("\n", " ")
            raise DecomposerError(
                f"LLM API refused the request: HTTP {response.status_code} from {self._url}:"
                f" {detail} (check GCVLN_LLM_MODEL and GCVLN_LLM_API_KEY)"
            )
        try:
            content = response.json()["choices"][0]["message"]["content"]
        except (ValueError, KeyError, IndexError, TypeError):
            raise _Retryable("the API's answer is not an OpenAI-style chat completion") from None
        if not isinstance(content, str):
            raise _Retryable("the API's answer has no text content")
        return content


class _Retryable(Exception):
    """A transient failure (timeout, 5xx, malformed envelope): worth another attempt."""
