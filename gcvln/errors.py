"""Errors raised by the method, each with a message a user can act on."""


class GcvlnError(Exception):
    """Base of every error the method raises."""


class InstructionError(GcvlnError):
    """An instruction or instruction graph that cannot be used (no stage, bad schema, ...)."""


class ConfigError(GcvlnError):
    """An unknown or invalid hyperparameter; `key` is where it sits in the parameters given
    (("navigator", "max_linear_speed_m_s") or ("exclusion_radius_m",)), () when unknown."""

    def __init__(self, message: str, key: tuple[str, ...] = ()) -> None:
        super().__init__(message)
        self.key = key


class DecomposerError(GcvlnError):
    """A decomposer failed (LLM unreachable, reply unusable after retries)."""


class PerceptionError(GcvlnError):
    """A detector or matcher failed (server down, model file unusable)."""
