"""Small builders shared by the core tests."""

from __future__ import annotations

from typing import Any

from gcvln.instruction.graph import InstructionGraph


def stage(direction: str, *nodes: tuple[str, str], **extra: Any) -> dict[str, Any]:
    out: dict[str, Any] = {
        "waypoint position": direction,
        "connected nodes": [{"node": n, "object position": r} for n, r in nodes],
    }
    out.update(extra)
    return out


def graph(*stages: dict[str, Any]) -> InstructionGraph:
    return InstructionGraph.from_json({f"stage {i}": s for i, s in enumerate(stages, start=1)})
