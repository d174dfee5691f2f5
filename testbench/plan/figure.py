"""plan.png: the constraint-solving picture of `testbench plan` (after the paper's figure).

Walls and obstacles from the ground-truth grid, labelled objects, the feasible region of each
constraint on the chosen path's waypoints (shaded, one colour per constraint type), every
tree branch numbered in tree order (the tree node id), dead ends crossed out, backtracks as
dashed arrows, the chosen path bold, start and goal. World frame, metres; Agg backend.
"""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, FancyArrowPatch, Patch, Polygon

from gcvln.tree import BranchKind, Status
from testbench.plan.planner import PlanResult
from testbench.world.ground_truth import GroundTruth
from testbench.world.layout import Layout

TYPE_COLOURS = {
    1: "#1f77b4",
    2: "#17becf",
    3: "#2ca02c",
    4: "#bbbbbb",
    5: "#9467bd",
    6: "#ff7f0e",
}
REGION_CELL_M = 0.05


def draw_plan(
    result: PlanResult,
    layout: Layout,
    truth: GroundTruth,
    instruction: str,
    start_yaw_rad: float,
    out_path: Path | str,
    dpi: int = 120,
) -> Path:
    x0, x1, y0, y1 = truth.frame.extent_xy
    width, height = x1 - x0, y1 - y0
    scale = 10.0 / max(width, height)
    fig = Figure(figsize=(max(6.0, width * scale + 2.5), max(5.0, height * scale + 1.6)))
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0.05, 0.08, 0.7, 0.78))
    ax.set_aspect("equal")
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")

    inflated = np.where(truth.occupied, 2, np.where(truth.blocked, 1, 0))
    ax.imshow(
        inflated,
        origin="lower",
        extent=(x0, x1, y0, y1),
        cmap=_grey_map(),
        vmin=0,
        vmax=2,
        interpolation="nearest",
        zorder=0,
    )
    _draw_regions(ax, result, (x0, x1, y0, y1))
    for room in layout.rooms:
        ax.text(
            room.min_xy[0] + 0.25,
            room.max_xy[1] - 0.25,
            room.name,
            fontsize=8,
            style="italic",
            color="#555555",
            ha="left",
            va="top",
            zorder=2,
        )
    for obj in layout.all_objects:
        ax.add_patch(
            Polygon(
                obj.footprint,
                closed=True,
                facecolor=obj.color_rgb,
                edgecolor="black",
                linewidth=0.5,
                alpha=0.85,
                zorder=2,
            )
        )
        ax.annotate(
            obj.label,
            obj.centre_xy,
            fontsize=7,
            ha="center",
            va="center",
            zorder=6,
            bbox={"boxstyle": "round,pad=0.15", "fc": "white", "alpha": 0.7, "lw": 0},
        )
    _draw_tree(ax, result)
    gx, gy = result.goal_xy
    ax.add_patch(
        Circle(
            (gx, gy),
            result.goal_radius_m,
            fill=False,
            ls="--",
            lw=1.2,
            edgecolor="#d62728",
            zorder=4,
        )
    )
    ax.plot([gx], [gy], marker="*", color="#d62728", markersize=14, zorder=7)
    sx, sy = result.tree.root.xy
    ax.add_patch(
        FancyArrowPatch(
            (sx, sy),
            (sx + 0.8 * math.cos(start_yaw_rad), sy + 0.8 * math.sin(start_yaw_rad)),
            arrowstyle="-|>",
            mutation_scale=14,
            color="black",
            zorder=8,
        )
    )
    verdict = "success" if result.success else "failure"
    distance = (
        f"{result.goal_distance_m:.2f} m ({result.goal_distance_kind})"
        if math.isfinite(result.goal_distance_m)
        else "unreachable"
    )
    ax.set_title(
        f"plan {result.scenario}: {verdict}, goal distance {distance}, "
        f"stop {result.done.reason}, {result.tree.expansions} expansions",
        fontsize=10,
    )
    fig.text(0.05, 0.02, textwrap.fill(instruction.strip(), 130), fontsize=7, va="bottom")
    _legend(fig)
    out = Path(out_path)
    fig.savefig(out, dpi=dpi, bbox_inches="tight")
    return out


def _grey_map() -> ListedColormap:
    return ListedColormap(["#ffffff", "#e6e6e6", "#3b3b3b"])


def _draw_regions(ax: Axes, result: PlanResult, extent: tuple[float, float, float, float]) -> None:
    """The feasible set of each constraint of the chosen path's waypoint solves."""
    path_ids = {n.id for n in result.tree.path(result.done.node)}
    x0, x1, y0, y1 = extent
    xs = np.arange(x0, x1, REGION_CELL_M) + REGION_CELL_M / 2
    ys = np.arange(y0, y1, REGION_CELL_M) + REGION_CELL_M / 2
    gx, gy = np.meshgrid(xs, ys)
    pts = np.stack([gx.ravel(), gy.ravel()], axis=1)
    for record in result.solves:
        if record.from_tree_id not in path_ids or not record.node.startswith("w"):
            continue
        parent = record.origin_xy
        for c in record.constraints:
            if not c.terms:
                continue
            ok = np.hypot(pts[:, 0] - parent[0], pts[:, 1] - parent[1]) <= (
                result.tree.config.solver.r_max_m
            )
            ok[ok] = c.satisfied(pts[ok])
            mask = ok.reshape(gx.shape).astype(float)
            if not mask.any():
                continue
            colour = TYPE_COLOURS.get(int(c.spec.ctype), "#888888")
            ax.contourf(gx, gy, mask, levels=[0.5, 1.5], colors=[colour], alpha=0.16, zorder=1)
            ax.contour(gx, gy, mask, levels=[0.5], colors=[colour], linewidths=0.6, zorder=1)


def _draw_tree(ax: Axes, result: PlanResult) -> None:
    tree = result.tree
    nodes = {n.id: n for n in tree.nodes}
    chosen = {n.id for n in tree.path(result.done.node)}
    for n in nodes.values():
        if n.parent is None:
            continue
        p = nodes[n.parent]
        status = tree.status(n)
        on_path = n.id in chosen
        colour = (
            "#1f5fd6"
            if on_path
            else (
                "#999999" if status is Status.UNEXPLORED or status is Status.DROPPED else "#555555"
            )
        )
        ax.plot(
            [p.xy[0], n.xy[0]],
            [p.xy[1], n.xy[1]],
            color=colour,
            lw=2.2 if on_path else 0.8,
            ls="-" if status is not Status.DROPPED else ":",
            zorder=3,
        )
        marker = "o" if n.is_waypoint else "s"
        if n.kind is BranchKind.EXPLORATION:
            marker = "^"
        face = "#ff8c00" if n.is_waypoint else "#ffffff"
        if status in (Status.UNEXPLORED, Status.DROPPED):
            face = "#dddddd"
        if n.is_waypoint or n.kind is BranchKind.EXPLORATION:
            ax.plot(
                [n.xy[0]],
                [n.xy[1]],
                marker=marker,
                markersize=11,
                markerfacecolor=face,
                markeredgecolor="black",
                zorder=5,
            )
        else:
            ax.plot(
                [n.xy[0] + 0.0],
                [n.xy[1]],
                marker=marker,
                markersize=14,
                ls="",
                markerfacecolor="none",
                markeredgecolor="#1f5fd6" if on_path else "black",
                mew=1.5,
                zorder=5,
            )
        # Object solutions sit on the object's label: number them just beside it.
        at, offset = (n.xy, (0, 0)) if n.is_waypoint else (n.xy, (9, 9))
        ax.annotate(
            str(n.id),
            at,
            xytext=offset,
            textcoords="offset points",
            fontsize=6.5,
            ha="center",
            va="center",
            zorder=6,
        )
        if status in (Status.DEAD_END, Status.FAILED):
            ax.plot(
                [n.xy[0]], [n.xy[1]], marker="x", markersize=15, color="#c2185b", mew=2, zorder=6
            )
    for event in tree.events:
        if event.kind != "backtrack" or event.tree_id is None:
            continue
        src = nodes[event.detail["from_id"]].xy
        dst = tuple(event.detail["xy"])
        ax.add_patch(
            FancyArrowPatch(
                src,
                dst,
                connectionstyle="arc3,rad=0.3",
                arrowstyle="-|>",
                mutation_scale=12,
                ls="--",
                color="#c2185b",
                lw=1.2,
                zorder=7,
            )
        )


def _legend(fig: Figure) -> None:
    handles: list[Artist] = [
        Patch(facecolor=TYPE_COLOURS[t], alpha=0.35, label=f"type {t} feasible")
        for t in (1, 2, 3, 5, 6)
    ]
    handles += [
        Line2D(
            [],
            [],
            marker="o",
            ls="",
            markerfacecolor="#ff8c00",
            markeredgecolor="black",
            label="waypoint solution (tree id)",
        ),
        Line2D(
            [],
            [],
            marker="s",
            ls="",
            markerfacecolor="white",
            markeredgecolor="black",
            label="object solution",
        ),
        Line2D(
            [],
            [],
            marker="o",
            ls="",
            markerfacecolor="#dddddd",
            markeredgecolor="black",
            label="unexplored / dropped branch",
        ),
        Line2D([], [], marker="x", ls="", color="#c2185b", mew=2, label="dead end"),
        Line2D([], [], color="#c2185b", ls="--", label="backtrack"),
        Line2D([], [], color="#1f5fd6", lw=2.2, label="chosen path"),
        Line2D([], [], color="#d62728", ls="--", label="goal radius"),
    ]
    fig.legend(handles=handles, loc="center right", fontsize=7, frameon=False)
