"""What the agent and the runner hand the recorder: plain frozen data, also read back by replay.

Positions are metres in the frame named by each snapshot's frame_id (odom unless said).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import Any, Protocol

from testbench.runner.recording.topics import ODOM_FRAME


@dataclass(frozen=True)
class ObjectMark:
    """An object instance to draw: centre (x, y, z) and size (x, y, z) in metres, yaw in rad."""

    instance: str
    label: str
    center_xyz: tuple[float, float, float]
    size_xyz: tuple[float, float, float] = (0.5, 0.5, 0.5)
    yaw_rad: float = 0.0
    confidence: float = 1.0


@dataclass(frozen=True)
class PlanWaypoint:
    """A solved waypoint: `order` is its 1-based position in the tree's visiting order, `level`
    its depth in the navigation tree, `node` the graph node it solves; status is one of
    planned, current, reached, abandoned."""

    order: int
    xy: tuple[float, float]
    node: str = ""
    level: int = 0
    status: str = "planned"


@dataclass(frozen=True)
class Backtrack:
    """A backtrack in the navigation tree: the robot went back from from_xy to to_xy."""

    from_xy: tuple[float, float]
    to_xy: tuple[float, float]
    level: int = 0


@dataclass(frozen=True)
class ConstraintRegion:
    """The feasible region of one node's constraints, as a polygon (x, y) in metres."""

    node: str
    polygon_xy: tuple[tuple[float, float], ...]
    kind: str = ""


@dataclass(frozen=True)
class PlanSnapshot:
    """The agent's whole plan at one time (each snapshot replaces the previous one)."""

    waypoints: tuple[PlanWaypoint, ...] = ()
    backtracks: tuple[Backtrack, ...] = ()
    regions: tuple[ConstraintRegion, ...] = ()
    frame_id: str = ODOM_FRAME

    def to_json_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_json_dict(cls, data: Mapping[str, Any]) -> PlanSnapshot:
        def xy(value: Sequence[float]) -> tuple[float, float]:
            return (float(value[0]), float(value[1]))

        return cls(
            waypoints=tuple(
                PlanWaypoint(
                    order=int(w["order"]),
                    xy=xy(w["xy"]),
                    node=str(w.get("node", "")),
                    level=int(w.get("level", 0)),
                    status=str(w.get("status", "planned")),
                )
                for w in data.get("waypoints", ())
            ),
            backtracks=tuple(
                Backtrack(xy(b["from_xy"]), xy(b["to_xy"]), int(b.get("level", 0)))
                for b in data.get("backtracks", ())
            ),
            regions=tuple(
                ConstraintRegion(
                    str(r["node"]), tuple(xy(p) for p in r["polygon_xy"]), str(r.get("kind", ""))
                )
                for r in data.get("regions", ())
            ),
            frame_id=str(data.get("frame_id", ODOM_FRAME)),
        )


class BusFrame(Protocol):
    """A raw bus frame (testbench.hal.framelog.FrameRecord has this shape)."""

    @property
    def stamp_s(self) -> float: ...
    @property
    def direction(self) -> str: ...
    @property
    def id(self) -> int: ...
    @property
    def data(self) -> str: ...
