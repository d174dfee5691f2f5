"""A debug top-down picture of an agent: its map, object instances, tree waypoints and path.

Odom frame. `save_debug_picture(agent, path, trail_xy)` draws whatever of map_view(),
objects_view() and plan_view() the agent offers (matplotlib, headless Agg backend).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

_STATUS_COLOURS = {
    "visited": "tab:green",
    "unexplored": "tab:orange",
    "dead_end": "tab:red",
    "failed": "black",
    "dropped": "tab:gray",
}


def save_debug_picture(
    agent: Any, path: str | Path, trail_xy: Sequence[tuple[float, float]] = (), dpi: int = 110
) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 6))
    got = agent.map_view() if hasattr(agent, "map_view") else None
    if got is not None:
        occ, frame = got
        img = np.full((*occ.shape, 3), 0.75)
        img[occ == 0] = 1.0
        img[occ == 100] = 0.1
        x0, x1, y0, y1 = frame.extent_xy
        ax.imshow(img, origin="lower", extent=(x0, x1, y0, y1), interpolation="nearest")
    plan = agent.plan_view() if hasattr(agent, "plan_view") else None
    if plan is not None:
        for region in plan.regions:
            poly = np.asarray(region.polygon_xy + region.polygon_xy[:1])
            ax.plot(poly[:, 0], poly[:, 1], lw=0.8, alpha=0.6, label=f"{region.node} {region.kind}")
        for w in plan.waypoints:
            marker = "x" if w.kind == "exploration" else "o"
            ax.plot(*w.xy, marker, color=_STATUS_COLOURS.get(w.status, "blue"), ms=7)
            ax.annotate(w.node, w.xy, fontsize=7, xytext=(3, 3), textcoords="offset points")
        for b in plan.backtracks:
            ax.annotate("", b.to_xy, b.from_xy, arrowprops={"arrowstyle": "->", "color": "red"})
    for obj in agent.objects_view() if hasattr(agent, "objects_view") else ():
        cx, cy, _ = obj.center_xyz
        sx, sy, _ = obj.size_xyz
        ax.add_patch(
            plt.Rectangle((cx - sx / 2, cy - sy / 2), sx, sy, fill=False, ec="tab:blue", lw=1)
        )
        ax.annotate(obj.label, (cx, cy), fontsize=7, color="tab:blue")
    if len(trail_xy):
        t = np.asarray(trail_xy, dtype=float)
        ax.plot(t[:, 0], t[:, 1], "-", color="tab:purple", lw=1.2)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, odom)")
    ax.set_ylabel("y (m, odom)")
    if plan is not None and plan.regions:
        ax.legend(fontsize=6, loc="upper left")
    out = Path(path)
    fig.savefig(out, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return out
