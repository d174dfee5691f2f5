"""What an agent shows of itself, converted for recordings and pictures.

An agent may offer `map_view()` (occupancy, GridFrame), `objects_view()` and `plan_view()`
(gcvln's own types, odom frame); agents without them simply show nothing.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from gcvln.agent.views import occupancy_values
from gcvln.geometry.grid import GridFrame
from testbench.runner.recording.messages import (
    Backtrack,
    ConstraintRegion,
    ObjectMark,
    PlanSnapshot,
    PlanWaypoint,
)


def map_of(agent: Any) -> tuple[np.ndarray, GridFrame] | None:
    view = getattr(agent, "map_view", None)
    if view is None:
        return None
    got = view()
    if got is None:
        return None
    occupancy, frame = got
    if isinstance(occupancy, tuple):  # (occupied, free) boolean layers
        occupancy = occupancy_values(occupancy[0], occupancy[1])
    return np.asarray(occupancy, dtype=np.int8), frame


def objects_of(agent: Any) -> list[ObjectMark] | None:
    view = getattr(agent, "objects_view", None)
    if view is None:
        return None
    out = []
    for obj in view() or ():
        centre = tuple(float(v) for v in getattr(obj, "center_xyz", (0.0, 0.0, 0.0)))
        size = tuple(float(v) for v in getattr(obj, "size_xyz", (0.5, 0.5, 0.5)))
        out.append(
            ObjectMark(
                instance=str(getattr(obj, "instance", getattr(obj, "label", "object"))),
                label=str(getattr(obj, "label", "object")),
                center_xyz=(centre[0], centre[1], centre[2]),
                size_xyz=(size[0], size[1], size[2]),
                yaw_rad=float(getattr(obj, "yaw_rad", 0.0)),
                confidence=float(getattr(obj, "confidence", 1.0)),
            )
        )
    return out


def plan_of(agent: Any) -> PlanSnapshot | None:
    view = getattr(agent, "plan_view", None)
    if view is None:
        return None
    plan = view()
    if plan is None:
        return None
    if isinstance(plan, PlanSnapshot):
        return plan
    waypoints = tuple(
        PlanWaypoint(
            order=int(getattr(w, "order", i + 1)),
            xy=(float(w.xy[0]), float(w.xy[1])),
            node=str(getattr(w, "node", "")),
            level=int(getattr(w, "level", 0)),
            status=str(getattr(w, "status", "planned")),
        )
        for i, w in enumerate(getattr(plan, "waypoints", ()))
    )
    backtracks = tuple(
        Backtrack(
            (float(b.from_xy[0]), float(b.from_xy[1])),
            (float(b.to_xy[0]), float(b.to_xy[1])),
            int(getattr(b, "level", 0)),
        )
        for b in getattr(plan, "backtracks", ())
    )
    regions = tuple(
        ConstraintRegion(
            str(getattr(r, "node", "")),
            tuple((float(p[0]), float(p[1])) for p in r.polygon_xy),
            str(getattr(r, "kind", "")),
        )
        for r in getattr(plan, "regions", ())
    )
    return PlanSnapshot(waypoints, backtracks, regions)
