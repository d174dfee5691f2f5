"""The Decomposer protocol: an instruction's text in, a validated InstructionGraph out."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

from gcvln.instruction.graph import InstructionGraph

# Longest instruction accepted, in characters: real VLN instructions stay under ~1,000.
MAX_INSTRUCTION_CHARS = 2000


@runtime_checkable
class Decomposer(Protocol):
    """Turns one instruction into stages.

    decompose() raises InstructionError (with a reason) when the text has no usable
    stage, and DecomposerError when the decomposer itself fails (LLM unreachable, ...).
    """

    name: str

    def decompose(self, text: str) -> InstructionGraph: ...
