"""Instructions: the paper's stage graph, and the decomposers that produce it."""

from gcvln.instruction.graph import Direction, InstructionGraph, ObjectRef, Relation, Stage

__all__ = ["Direction", "InstructionGraph", "ObjectRef", "Relation", "Stage"]
