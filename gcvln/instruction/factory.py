"""make_decomposer(): the one place that turns a decomposer name (+ config) into a Decomposer."""

from __future__ import annotations

from typing import Any

from gcvln.errors import ConfigError
from gcvln.instruction.base import Decomposer

DECOMPOSER_KINDS = ("rules", "llm")


def make_decomposer(kind: str = "rules", **config: Any) -> Decomposer:
    """A decomposer by name: "rules" (offline, default) or "llm" (OpenAI-compatible chat API).

    For "llm", keyword arguments are LlmConfig fields (base_url, model, api_key, timeout_s,
    max_retries, cache_dir, use_cache, fallback_to_rules ...); unset fields come from the
    GCVLN_LLM_* environment variables (see gcvln.instruction.llm.LlmConfig.from_env).
    """
    name = kind.strip().lower()
    if name == "rules":
        from gcvln.instruction.rules import RuleDecomposer

        if config:
            raise ConfigError(f"the rules decomposer takes no options, got {sorted(config)}")
        return RuleDecomposer()
    if name == "llm":
        from gcvln.instruction.llm import LlmConfig, LlmDecomposer

        return LlmDecomposer(LlmConfig.from_env(**config))
    raise ConfigError(f"unknown decomposer '{kind}': choose one of {', '.join(DECOMPOSER_KINDS)}")
