"""Small builders shared by the core tests."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from gcvln.agent import EventLog, NodeSolver
from gcvln.agent.rooms import RoomExtent, room_region
from gcvln.config import AgentConfig
from gcvln.geometry.grid import GridFrame
from gcvln.graph import GraphConstraint
from gcvln.instruction.graph import InstructionGraph
from gcvln.mapping.occupancy import OccupancyGrid
from gcvln.perception.labels import LexicalMatcher
from gcvln.solver import ObjectCandidate


def stage(direction: str, *nodes: tuple[str, str], **extra: Any) -> dict[str, Any]:
    out: dict[str, Any] = {
        "waypoint position": direction,
        "connected nodes": [{"node": n, "object position": r} for n, r in nodes],
    }
    out.update(extra)
    return out


def graph(*stages: dict[str, Any]) -> InstructionGraph:
    return InstructionGraph.from_json({f"stage {i}": s for i, s in enumerate(stages, start=1)})


class GridView:
    """A gcvln.agent.MapView over fixed occupancy (every cell known) and fixed candidates."""

    def __init__(
        self,
        frame: GridFrame,
        occupied: np.ndarray,
        objects: Sequence[ObjectCandidate] = (),
        fully_known: bool = True,
    ) -> None:
        self.grid = OccupancyGrid.from_masks(frame, occupied)
        self.objects = list(objects)
        self.fully_known = fully_known

    def object_candidates(self) -> list[ObjectCandidate]:
        return list(self.objects)

    def room_extent(self, name: str) -> RoomExtent | None:
        return room_region(name, self.objects, lambda a, b: a == b, 2.5)


def node_solver(
    k: GraphConstraint, config: AgentConfig, view: GridView, radius_m: float = 0.3
) -> NodeSolver:
    """The agent's node solver over `view` (exact label matching, robot radius radius_m)."""
    return NodeSolver(k, config, LexicalMatcher(), view, radius_m, EventLog())
