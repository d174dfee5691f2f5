"""Instructions: the paper's stage graph, and the decomposers that produce it."""

from gcvln.instruction.base import MAX_INSTRUCTION_CHARS, Decomposer
from gcvln.instruction.factory import DECOMPOSER_KINDS, make_decomposer
from gcvln.instruction.graph import Direction, InstructionGraph, ObjectRef, Relation, Stage
from gcvln.instruction.rules import RuleDecomposer

__all__ = [
    "DECOMPOSER_KINDS",
    "MAX_INSTRUCTION_CHARS",
    "Decomposer",
    "Direction",
    "InstructionGraph",
    "ObjectRef",
    "Relation",
    "RuleDecomposer",
    "Stage",
    "make_decomposer",
]
