"""The top-down picture of an episode (topdown.png): world, paths, plan, start, goal and outcome.

Map frame (x east, y north), metres, equal axes. Rendered with matplotlib's Agg backend, so it
works headless; nothing here reads a global figure state.
"""

from __future__ import annotations

import math
import textwrap
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
import numpy.typing as npt
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, FancyArrowPatch, Patch, Polygon, Rectangle

from gcvln.types import Pose2D
from testbench.report.style import COLORS, lighten
from testbench.world.assets import Shape

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from testbench.world.layout import Layout, PlacedObject

XY = tuple[float, float]


class _Waypoint(Protocol):
    @property
    def order(self) -> int: ...
    @property
    def xy(self) -> XY: ...
    @property
    def node(self) -> str: ...
    @property
    def status(self) -> str: ...


class _Backtrack(Protocol):
    @property
    def from_xy(self) -> XY: ...
    @property
    def to_xy(self) -> XY: ...


class _Region(Protocol):
    @property
    def node(self) -> str: ...
    @property
    def polygon_xy(self) -> tuple[XY, ...]: ...


class PlanPicture(Protocol):
    """The plan a picture draws (the runner's PlanSnapshot is one; the report, a layer below
    the runner, does not import it): waypoints in visiting order, backtracks, regions."""

    @property
    def waypoints(self) -> Sequence[_Waypoint]: ...
    @property
    def backtracks(self) -> Sequence[_Backtrack]: ...
    @property
    def regions(self) -> Sequence[_Region]: ...


@dataclass(frozen=True)
class Outcome:
    """The headline figures for the title; ne in metres (None: unreachable/unknown)."""

    success: bool
    ne: float | None
    spl: float
    stop_reason: str = ""
    osr: bool | None = None
    ndtw: float | None = None
    path_length: float | None = None
    collisions: int | None = None

    @classmethod
    def of(cls, figures: Mapping[str, Any]) -> Outcome:
        """From a result's figures by their result.json keys (others ignored); a non-finite
        ne is None."""
        names = {f.name for f in fields(cls)}
        kept = {k: v for k, v in figures.items() if k in names}
        ne = kept.get("ne")
        if ne is not None and not math.isfinite(ne):
            kept["ne"] = None
        return cls(**kept)


@dataclass(frozen=True)
class TopdownData:
    """Everything the picture shows; any part may be missing (None or empty)."""

    scenario: str
    agent: str = ""
    layout: Layout | None = None
    start: Pose2D | None = None
    goal_xy: XY | None = None
    goal_radius_m: float = 3.0
    reference_xy: npt.NDArray[np.float64] | None = None
    path_xy: npt.NDArray[np.float64] | None = None
    plan: PlanPicture | None = None
    collisions_xy: Sequence[XY] = ()  # where each collision began (base_link, world frame)
    collision_names: Sequence[str] = ()  # what each one hit, same order ("" unknown)
    outcome: Outcome | None = None
    instruction: str = ""
    robot_radius_m: float = 0.37


def draw_topdown(data: TopdownData, out_path: Path | str, *, dpi: int = 110) -> Path:
    """Render the picture to out_path (PNG) and return the path."""
    out = Path(out_path)
    x0, x1, y0, y1 = _extent(data)
    width_m, height_m = x1 - x0, y1 - y0
    scale = min(11.0 / width_m, 8.0 / height_m)  # inches per metre, bounded figure
    fig_w = max(width_m * scale / 0.92, 6.0)
    fig_h = max(height_m * scale, 3.0) + 2.1  # title, two text lines, legend
    fig = Figure(figsize=(fig_w, fig_h), dpi=dpi, facecolor="white")
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0.06, 1.15 / fig_h, 0.92, 1 - 2.1 / fig_h))
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="box")
    ax.set_facecolor(COLORS["outside"])
    ax.grid(True, color="#d8d8d8", linewidth=0.5, zorder=0)
    ax.set_axisbelow(True)
    ax.set_xlabel("x [m] (east)")
    ax.set_ylabel("y [m] (north)")
    ax.tick_params(labelsize=8)
    _set_metre_ticks(ax, width_m, height_m)

    if data.layout is not None:
        _draw_layout(ax, data.layout)
    if data.plan is not None:
        _draw_regions(ax, data.plan)
    _draw_goal(ax, data)
    if data.reference_xy is not None and len(data.reference_xy) > 1:
        ref = np.asarray(data.reference_xy)
        ax.plot(
            ref[:, 0],
            ref[:, 1],
            color=COLORS["reference"],
            lw=2.4,
            ls=(0, (5, 3)),
            alpha=0.85,
            zorder=4,
            solid_capstyle="round",
        )
    if data.path_xy is not None and len(data.path_xy) > 0:
        _draw_path(ax, np.asarray(data.path_xy), data)
    if data.plan is not None:
        _draw_plan(ax, data.plan)
    _draw_collisions(ax, data)
    if data.start is not None:
        _draw_start(ax, data.start, data.robot_radius_m)

    _title(fig, data, fig_h)
    _legend(fig, data)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=dpi, facecolor="white")
    return out


# ---------------------------------------------------------------------------------------------


def _extent(data: TopdownData) -> tuple[float, float, float, float]:
    points: list[npt.NDArray[np.float64]] = []
    if data.layout is not None:
        points.append(np.array([data.layout.bounds_min_xy, data.layout.bounds_max_xy]))
    for arr in (data.path_xy, data.reference_xy):
        if arr is not None and len(arr):
            points.append(np.asarray(arr, dtype=float).reshape(-1, 2))
    if data.goal_xy is not None:
        g = np.asarray(data.goal_xy, dtype=float)
        r = data.goal_radius_m
        points.append(np.array([g - r, g + r]))
    if data.start is not None:
        points.append(np.array([[data.start.x, data.start.y]]))
    if data.plan is not None and data.layout is None:
        # with a building, its walls bound the picture: constraint regions reach past them
        # (they are unbounded sets cut by the solver's range) and are clipped at the axes
        pts = [w.xy for w in data.plan.waypoints] + [
            p for r in data.plan.regions for p in r.polygon_xy
        ]
        if pts:
            points.append(np.array(pts, dtype=float))
    elif data.plan is not None and data.plan.waypoints:
        points.append(np.array([w.xy for w in data.plan.waypoints], dtype=float))
    if not points:
        return (-1.0, 1.0, -1.0, 1.0)
    allp = np.concatenate(points)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    pad = max(0.5, 0.04 * float(max(hi - lo)))
    lo, hi = lo - pad, hi + pad
    if hi[0] - lo[0] < 2.0:
        lo[0], hi[0] = (lo[0] + hi[0]) / 2 - 1, (lo[0] + hi[0]) / 2 + 1
    if hi[1] - lo[1] < 2.0:
        lo[1], hi[1] = (lo[1] + hi[1]) / 2 - 1, (lo[1] + hi[1]) / 2 + 1
    return (float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1]))


def _set_metre_ticks(ax: Axes, width_m: float, height_m: float) -> None:
    step = 1.0 if max(width_m, height_m) <= 25 else 5.0
    lo_x, hi_x = ax.get_xlim()
    lo_y, hi_y = ax.get_ylim()
    ax.set_xticks(np.arange(math.ceil(lo_x / step) * step, hi_x + 1e-9, step))
    ax.set_yticks(np.arange(math.ceil(lo_y / step) * step, hi_y + 1e-9, step))


def _draw_layout(ax: Axes, layout: Layout) -> None:
    floor = lighten(layout.floor_color_rgb, 0.8)
    for room in layout.rooms:
        (rx0, ry0), (rx1, ry1) = room.min_xy, room.max_xy
        ax.add_patch(
            Rectangle((rx0, ry0), rx1 - rx0, ry1 - ry0, facecolor=floor, edgecolor="none", zorder=1)
        )
        ax.text(
            rx0 + 0.15,
            ry1 - 0.15,
            room.name,
            ha="left",
            va="top",
            fontsize=9,
            style="italic",
            color="#8a8a8a",
            zorder=2,
        )
    if not layout.rooms:
        (bx0, by0), (bx1, by1) = layout.bounds_min_xy, layout.bounds_max_xy
        ax.add_patch(
            Rectangle((bx0, by0), bx1 - bx0, by1 - by0, facecolor=floor, edgecolor="none", zorder=1)
        )
    for wall in layout.walls:
        if wall.base_z_m > 0.5:  # a header above a doorway: the opening stays open
            continue
        ax.add_patch(
            Polygon(
                wall.footprint,
                closed=True,
                facecolor=COLORS["wall"],
                edgecolor=COLORS["wall"],
                lw=0.5,
                zorder=3,
            )
        )
    for door in layout.doorways:
        (ax_, ay_), (bx_, by_) = door.jambs_xy
        ax.plot(
            [ax_, bx_],
            [ay_, by_],
            color=COLORS["door"],
            lw=3.0,
            alpha=0.55,
            solid_capstyle="butt",
            zorder=3,
        )
        for jx, jy in door.jambs_xy:
            ax.plot([jx], [jy], marker="s", ms=4, color=COLORS["door_frame"], zorder=3)
        if door.leaf is not None:
            ax.add_patch(
                Polygon(
                    door.leaf.footprint,
                    closed=True,
                    facecolor=COLORS["door_frame"],
                    edgecolor="none",
                    zorder=3,
                )
            )
    for obj in layout.objects:
        face = tuple(float(c) for c in obj.color_rgb)
        ax.add_patch(
            Polygon(
                obj.footprint,
                closed=True,
                facecolor=(*face, 0.55),
                edgecolor=lighten(face, -0.45),
                lw=1.2,
                ls="-" if obj.blocks_motion else ":",
                zorder=3,
            )
        )
        _draw_front(ax, obj)
        # Auto-named instances (sofa_1) already say their class; custom ids get both.
        label = obj.name if obj.name.startswith(obj.class_name) else f"{obj.class_name}\n{obj.name}"
        ax.text(
            obj.centre_xy[0],
            obj.centre_xy[1],
            label,
            ha="center",
            va="center",
            fontsize=7.5,
            color="#202020",
            zorder=11,
            bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.7},
        )


# shapes whose facing says nothing (round, a doorway, a table usable from any side)
_NO_FRONT = frozenset({Shape.CYLINDER, Shape.DOOR_FRAME, Shape.TABLE_WITH_LEGS})


def _draw_collisions(ax: Axes, data: TopdownData) -> None:
    names = list(data.collision_names)
    for i, (cx, cy) in enumerate(data.collisions_xy):
        ax.plot([cx], [cy], marker="x", ms=10, mew=2.6, color=COLORS["collision"], zorder=15)
        name = names[i] if i < len(names) else ""
        if name:
            ax.annotate(
                f"hit {name}",
                (cx, cy),
                xytext=(7, -11),
                textcoords="offset points",
                fontsize=7,
                color=COLORS["collision"],
                zorder=15,
                bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.75},
            )


def _draw_front(ax: Axes, obj: PlacedObject) -> None:
    """A short tick from the middle of the object's front edge (local +y, yaw + 90 degrees)."""
    if obj.shape in _NO_FRONT or (obj.shape is Shape.FLAT and obj.base_z_m < 0.05):
        return
    nx, ny = -math.sin(obj.yaw_rad), math.cos(obj.yaw_rad)
    half_depth = obj.size_m[1] / 2.0
    x0, y0 = obj.centre_xy[0] + nx * half_depth, obj.centre_xy[1] + ny * half_depth
    tick = min(0.3, max(0.15, 0.5 * half_depth))
    ax.add_patch(
        FancyArrowPatch(
            (x0, y0),
            (x0 + nx * tick, y0 + ny * tick),
            arrowstyle="-|>",
            mutation_scale=8,
            color=lighten(tuple(float(c) for c in obj.color_rgb), -0.5),
            lw=1.2,
            zorder=4,
        )
    )


def _draw_goal(ax: Axes, data: TopdownData) -> None:
    if data.goal_xy is None:
        return
    gx, gy = data.goal_xy
    ax.add_patch(
        Circle(
            (gx, gy),
            data.goal_radius_m,
            facecolor=(*COLORS["goal_rgb"], 0.12),
            edgecolor=COLORS["goal"],
            lw=1.5,
            ls="--",
            zorder=4,
        )
    )
    ax.plot([gx], [gy], marker="*", ms=16, color=COLORS["goal"], mec="white", mew=1.0, zorder=13)


def _draw_path(ax: Axes, path: npt.NDArray[np.float64], data: TopdownData) -> None:
    ax.plot(
        path[:, 0],
        path[:, 1],
        color=COLORS["driven"],
        lw=2.6,
        zorder=6,
        solid_capstyle="round",
        solid_joinstyle="round",
    )
    # Direction ticks every few metres so a reader sees which way the robot went.
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    cumulative = np.concatenate([[0.0], np.cumsum(seg)])
    total = float(cumulative[-1])
    if total > 1.0:
        spacing = max(1.5, total / 12)
        for s in np.arange(spacing, total - 0.5, spacing):
            i = int(np.searchsorted(cumulative, s))
            i = min(max(i, 1), len(path) - 1)
            a, b = path[i - 1], path[i]
            if np.linalg.norm(b - a) < 1e-9:
                continue
            ax.add_patch(
                FancyArrowPatch(
                    tuple(a),
                    tuple(a + (b - a) / np.linalg.norm(b - a) * 0.01),
                    arrowstyle="-|>",
                    mutation_scale=13,
                    color=COLORS["driven"],
                    lw=0,
                    zorder=6,
                )
            )
    fx, fy = path[-1]
    success = data.outcome.success if data.outcome is not None else None
    color = {True: COLORS["success"], False: COLORS["failure"], None: COLORS["driven"]}[success]
    ax.add_patch(
        Circle(
            (fx, fy),
            data.robot_radius_m,
            facecolor=color,
            edgecolor="white",
            lw=1.5,
            alpha=0.9,
            zorder=12,
        )
    )
    reason = data.outcome.stop_reason if data.outcome is not None else ""
    ax.annotate(
        f"end: {reason}" if reason else "end",
        (fx, fy),
        xytext=(-12, -18),  # below-left: waypoint names sit above-right of their marker
        textcoords="offset points",
        ha="right",
        fontsize=8.5,
        color=color,
        weight="bold",
        zorder=12,
        bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": color, "alpha": 0.85},
    )


def _draw_start(ax: Axes, start: Pose2D, radius_m: float) -> None:
    ax.add_patch(
        Circle(
            (start.x, start.y),
            radius_m,
            facecolor="white",
            edgecolor=COLORS["start"],
            lw=2.0,
            zorder=12,
        )
    )
    dx, dy = math.cos(start.yaw) * radius_m * 1.6, math.sin(start.yaw) * radius_m * 1.6
    ax.add_patch(
        FancyArrowPatch(
            (start.x, start.y),
            (start.x + dx, start.y + dy),
            arrowstyle="-|>",
            mutation_scale=14,
            color=COLORS["start"],
            lw=2.0,
            zorder=12,
        )
    )
    ax.annotate(
        "start",
        (start.x, start.y),
        xytext=(-6, 12),
        textcoords="offset points",
        fontsize=8.5,
        color=COLORS["start"],
        weight="bold",
        ha="right",
        zorder=12,
    )


def _draw_regions(ax: Axes, plan: PlanPicture) -> None:
    for region in plan.regions:
        if len(region.polygon_xy) < 3:
            continue
        ax.add_patch(
            Polygon(
                region.polygon_xy,
                closed=True,
                facecolor=(*COLORS["region_rgb"], 0.13),
                edgecolor=COLORS["region"],
                lw=1.0,
                ls="-.",
                zorder=2,
            )
        )
        cx, cy = np.mean(np.asarray(region.polygon_xy), axis=0)
        ax.text(
            cx,
            cy,
            region.node,
            fontsize=7,
            color=COLORS["region"],
            ha="center",
            va="center",
            alpha=0.9,
            zorder=2,
        )


def _draw_plan(ax: Axes, plan: PlanPicture) -> None:
    ordered = sorted(plan.waypoints, key=lambda w: w.order)
    if len(ordered) > 1:
        xy = np.array([w.xy for w in ordered])
        ax.plot(xy[:, 0], xy[:, 1], color=COLORS["waypoint"], lw=1.0, ls=":", alpha=0.8, zorder=7)
    for w in ordered:
        face, edge, text = {
            "reached": (COLORS["waypoint"], "white", "white"),
            "current": ("#ffd21f", "#8a6d00", "black"),
            "abandoned": ("white", "#8c8c8c", "#6b6b6b"),
        }.get(w.status, ("white", COLORS["waypoint"], COLORS["waypoint"]))
        ax.plot([w.xy[0]], [w.xy[1]], marker="o", ms=15, mfc=face, mec=edge, mew=1.8, zorder=13)
        ax.text(
            w.xy[0],
            w.xy[1],
            str(w.order),
            ha="center",
            va="center",
            fontsize=8,
            weight="bold",
            color=text,
            zorder=14,
        )
        if w.node:
            ax.annotate(
                w.node,
                (w.xy[0], w.xy[1]),
                xytext=(9, 7),
                textcoords="offset points",
                fontsize=7,
                color="#6b4a00",
                zorder=14,
            )
    for b in plan.backtracks:
        ax.add_patch(
            FancyArrowPatch(
                b.from_xy,
                b.to_xy,
                arrowstyle="-|>",
                mutation_scale=16,
                connectionstyle="arc3,rad=0.25",
                color=COLORS["backtrack"],
                lw=1.8,
                ls="--",
                shrinkA=8,
                shrinkB=8,
                zorder=8,
            )
        )


def _title(fig: Figure, data: TopdownData, fig_h: float) -> None:
    head = data.scenario + (f"  ·  agent {data.agent}" if data.agent else "")
    fig.text(0.06, 1 - 0.2 / fig_h, head, fontsize=13, weight="bold", va="top")
    if data.outcome is not None:
        o = data.outcome
        verdict, color = (
            ("SUCCESS", COLORS["success"]) if o.success else ("FAILURE", COLORS["failure"])
        )
        parts = [f"NE {o.ne:.2f} m" if o.ne is not None else "NE n/a", f"SPL {o.spl:.2f}"]
        if o.osr is not None:
            parts.append(f"OSR {int(o.osr)}")
        if o.ndtw is not None:
            parts.append(f"nDTW {o.ndtw:.2f}")
        if o.path_length is not None:
            parts.append(f"path {o.path_length:.1f} m")
        if o.collisions is not None:
            parts.append(f"{o.collisions} collision{'s' if o.collisions != 1 else ''}")
        if o.stop_reason:
            parts.append(f"stop: {o.stop_reason}")
        fig.text(
            0.98,
            1 - 0.2 / fig_h,
            verdict,
            fontsize=13,
            weight="bold",
            color=color,
            ha="right",
            va="top",
        )
        fig.text(0.06, 1 - 0.5 / fig_h, "   ".join(parts), fontsize=9.5, va="top", color="#202020")
    if data.instruction:
        width = int(fig.get_figwidth() * 15)
        text = textwrap.shorten(" ".join(data.instruction.split()), width, placeholder=" ...")
        fig.text(
            0.06,
            1 - 0.74 / fig_h,
            f"“{text}”",
            fontsize=8.5,
            style="italic",
            color="#505050",
            va="top",
        )


def _legend(fig: Figure, data: TopdownData) -> None:
    handles: list[Line2D | Patch] = []
    if data.path_xy is not None and len(data.path_xy):
        handles.append(
            Line2D([], [], color=COLORS["driven"], lw=2.6, label="driven (ground truth)")
        )
    if data.reference_xy is not None and len(data.reference_xy) > 1:
        handles.append(
            Line2D(
                [], [], color=COLORS["reference"], lw=2.4, ls=(0, (5, 3)), label="reference path"
            )
        )
    if data.goal_xy is not None:
        handles.append(
            Patch(
                facecolor=(*COLORS["goal_rgb"], 0.12),
                edgecolor=COLORS["goal"],
                ls="--",
                label=f"goal, radius {data.goal_radius_m:g} m",
            )
        )
    if data.plan is not None and data.plan.waypoints:
        handles.append(
            Line2D(
                [],
                [],
                marker="o",
                ms=10,
                mfc=COLORS["waypoint"],
                mec="white",
                ls="none",
                label="waypoint (tree order)",
            )
        )
    if data.plan is not None and data.plan.backtracks:
        handles.append(
            Line2D([], [], color=COLORS["backtrack"], lw=1.8, ls="--", label="backtrack")
        )
    if data.plan is not None and data.plan.regions:
        handles.append(
            Patch(
                facecolor=(*COLORS["region_rgb"], 0.13),
                edgecolor=COLORS["region"],
                ls="-.",
                label="constraint region",
            )
        )
    if data.collisions_xy:
        handles.append(
            Line2D(
                [],
                [],
                marker="x",
                ms=8,
                mew=2,
                color=COLORS["collision"],
                ls="none",
                label="collision",
            )
        )
    if handles:
        fig.legend(
            handles=handles,
            loc="lower center",
            ncol=min(len(handles), 4),
            fontsize=8.5,
            frameon=False,
            bbox_to_anchor=(0.5, 0.005),
        )
