"""Perception: detector implementations and label matching behind the ports in gcvln.ports."""

from __future__ import annotations

from gcvln.config import AgentConfig
from gcvln.errors import ConfigError
from gcvln.perception.labels import LexicalMatcher
from gcvln.ports import LabelMatcher

__all__ = ["LexicalMatcher", "make_label_matcher"]


def make_label_matcher(config: AgentConfig) -> LabelMatcher:
    """The matcher named by config.perception.label_matcher: lexical | embedding | hybrid."""
    name = config.perception.label_matcher
    if name == "lexical":
        return LexicalMatcher()
    if name in ("embedding", "hybrid"):
        from gcvln.perception.embedding import EmbeddingMatcher

        return EmbeddingMatcher(lexical=name == "hybrid")
    raise ConfigError(f"label_matcher '{name}' is not one of lexical, embedding, hybrid")
