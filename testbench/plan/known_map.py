"""A scenario's fully known map as the node solver sees a map (`testbench plan`).

Everything is seen: the ground-truth occupancy is the occupancy grid (every cell known), every
object of the layout (door frames included) is a candidate with its true label and footprint,
and a room is where the agent would put it with every object in sight: the centre and grown
bounding box of its marker objects (gcvln.agent.rooms). World frame, metres.
"""

from __future__ import annotations

from collections.abc import Sequence

from gcvln.agent.rooms import RoomExtent, room_region
from gcvln.geometry.outline import Outline
from gcvln.mapping.occupancy import OccupancyGrid
from gcvln.ports import LabelMatcher
from gcvln.solver import ObjectCandidate
from testbench.world.ground_truth import GroundTruth
from testbench.world.layout import Layout


def object_candidates(layout: Layout) -> list[ObjectCandidate]:
    """Every object a detector could see (door frames included), with its true label."""
    return [
        ObjectCandidate(
            o.centre_xy,
            o.label,
            1.0,
            1,
            o.name,
            Outline(o.centre_xy, (0.5 * o.size_m[0], 0.5 * o.size_m[1]), o.yaw_rad),
        )
        for o in layout.all_objects
    ]


class KnownMapView:
    """The gcvln.agent.MapView of a known map: `fully_known`, so the solver explores along a
    stage's direction rather than toward frontiers."""

    fully_known = True

    def __init__(
        self,
        truth: GroundTruth,
        objects: Sequence[ObjectCandidate],
        matcher: LabelMatcher,
        room_margin_m: float,
    ) -> None:
        self.grid = OccupancyGrid.from_masks(truth.frame, truth.occupied)
        self.objects = list(objects)
        self.matcher = matcher
        self.room_margin_m = room_margin_m

    @property
    def labels(self) -> list[str]:
        """The labels of the objects in the world: the only ones a node can be seen as."""
        return sorted({o.label for o in self.objects})

    def object_candidates(self) -> list[ObjectCandidate]:
        return list(self.objects)

    def room_extent(self, name: str) -> RoomExtent | None:
        return room_region(name, self.objects, self.matcher.matches, self.room_margin_m)
