"""Errors raised by the method, each with a message a user can act on."""


class GcvlnError(Exception):
    """Base of every error the method raises."""


class InstructionError(GcvlnError):
    """An instruction or instruction graph that cannot be used (no stage, bad schema, ...)."""


class ConfigError(GcvlnError):
    """An unknown or invalid hyperparameter."""


class DecomposerError(GcvlnError):
    """A decomposer failed (LLM unreachable, reply unusable after retries)."""


class PerceptionError(GcvlnError):
    """A detector or matcher failed (server down, model file unusable)."""
