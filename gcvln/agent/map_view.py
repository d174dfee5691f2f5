"""What the node solver reads from a map, and the agent's own map seen that way.

A `MapView` offers the occupancy grid (occupied, known-free and unknown cells: P1's reachable
domain, the clearance fields and the frontiers come from it), the object candidates on the map,
and where a named room is. The agent's view is its perception (odom frame); `testbench plan`
gives a fully known map of a scenario (world frame). Metres.
"""

from __future__ import annotations

from typing import Protocol

from gcvln.agent.perception import Perception
from gcvln.agent.rooms import RoomExtent, room_region
from gcvln.geometry.outline import Outline, fit_outline
from gcvln.mapping.objects import ObjectInstance
from gcvln.mapping.occupancy import OccupancyGrid
from gcvln.solver.objects import ObjectCandidate


class MapView(Protocol):
    """The map a node is solved on."""

    @property
    def grid(self) -> OccupancyGrid:
        """Occupied, free and unknown cells; the solver may grow it (ensure_covers)."""
        ...

    @property
    def fully_known(self) -> bool:
        """True when the map has no unknown space to explore (a known map): the solver then
        proposes exploration points along the stage's direction instead of frontiers."""
        ...

    def object_candidates(self) -> list[ObjectCandidate]:
        """Every object on the map that an object node may be solved as."""
        ...

    def room_extent(self, name: str) -> RoomExtent | None:
        """Where the room `name` is, None while the map cannot tell."""
        ...


def instance_outline(instance: ObjectInstance) -> Outline | None:
    """An instance's footprint rectangle, grown by half a voxel (voxel centres to edges)."""
    return fit_outline(instance.footprint_xy, 0.5 * instance.voxel_m)


def instance_candidate(instance: ObjectInstance) -> ObjectCandidate:
    """A fused instance as an object candidate: its footprint's centre and outline."""
    return ObjectCandidate(
        (float(instance.footprint_centre_xy[0]), float(instance.footprint_centre_xy[1])),
        instance.label,
        float(instance.confidence),
        int(instance.sightings),
        instance.instance_id,
        instance_outline(instance),
    )


class PerceptionMapView:
    """The agent's BEV map: confirmed instances are the candidates, rooms are inferred from
    the marker objects seen (gcvln.agent.rooms)."""

    fully_known = False

    def __init__(self, perception: Perception, room_margin_m: float) -> None:
        self.perception = perception
        self.room_margin_m = room_margin_m

    @property
    def grid(self) -> OccupancyGrid:
        return self.perception.map.grid

    def object_candidates(self) -> list[ObjectCandidate]:
        return [instance_candidate(i) for i in self.perception.confirmed()]

    def room_extent(self, name: str) -> RoomExtent | None:
        return room_region(
            name, self.object_candidates(), self.perception.matcher.matches, self.room_margin_m
        )
