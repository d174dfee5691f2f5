"""Mapping and planning figures, on synthetic inputs built here (no simulator, no ../shared).

map_update_ms_WxH: median wall time to fold one RGB-D frame into the map: back-projection,
occupancy, free-space carving, and fusion of 3 object detections, in an analytic 8 m x 6 m room
with furniture (steady state, after 10 warm-up frames of a 360-degree scan).
fmm_ms_20m_5cm: median time of one FmmPlanner.plan (distance field and path extraction) across a
20 m x 20 m, 5 cm grid (400 x 400 cells) with seeded random boxes and walls, corner to corner;
fmm_full_field_ms_20m_5cm: the same with the coarse-to-fine corridor off (the whole field);
fmm_path_over_geodesic: planned path length / full-field geodesic on that grid.
*_cpu_ms_*: the same medians in this process's CPU time, which other work on a shared machine
disturbs far less than the wall times.
Targets: map update <= 10 ms at 320x200, FMM <= 50 ms. Figures are wall times on a shared
machine: expect noise when other work runs.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from gcvln.geometry.grid import GridFrame
from gcvln.mapping import BevMap, MapConfig
from gcvln.mapping.synthetic import Box, camera_pose, render
from gcvln.planning import FmmPlanner, geodesic_distance
from gcvln.types import CameraIntrinsics, Detection, RgbdFrame

ROOM = [
    Box((-4.2, -3.2, 0.0), (4.2, -3.0, 2.5), 1),
    Box((-4.2, 3.0, 0.0), (4.2, 3.2, 2.5), 1),
    Box((-4.2, -3.2, 0.0), (-4.0, 3.2, 2.5), 1),
    Box((4.0, -3.2, 0.0), (4.2, 3.2, 2.5), 1),
    Box((1.5, 0.8, 0.0), (2.5, 2.4, 0.8), 10),  # sofa
    Box((-2.0, -2.5, 0.0), (-1.2, -1.7, 0.75), 11),  # table
    Box((2.5, -2.8, 0.0), (3.5, -2.3, 1.8), 12),  # cabinet
    Box((-3.5, 1.5, 0.0), (-3.0, 2.0, 1.0), 13),  # plant
]
LABELS = {10: "sofa", 11: "table", 12: "cabinet", 13: "plant"}


def _box(mask: np.ndarray) -> tuple[float, float, float, float]:
    rows = np.flatnonzero(mask.any(axis=1))
    cols = np.flatnonzero(mask.any(axis=0))
    return (float(cols[0]), float(rows[0]), float(cols[-1] + 1), float(rows[-1] + 1))


def _frames(width: int, height: int, n: int) -> list[tuple[RgbdFrame, list[Detection]]]:
    intr = CameraIntrinsics.from_hfov(width, height, 90.0)
    out = []
    for k in range(n):
        yaw = 2 * math.pi * k / n
        f = render(ROOM, camera_pose(0.2, 0.1, 0.88, yaw), intr, stamp_s=float(k))
        assert f.segmentation is not None
        ids, counts = np.unique(f.segmentation[f.segmentation >= 0], return_counts=True)
        # Boxes as every detector here reports them (the simulated one, Grounded-SAM-2's).
        dets = [
            Detection(LABELS[int(i)], 0.9, f.segmentation == i, None, _box(f.segmentation == i))
            for i, c in zip(ids, counts, strict=True)
            if int(i) in LABELS and c > 50
        ]
        # Exactly 3 detections per frame: pad with a patch of wall labelled "picture".
        while len(dets) < 3:
            mask = np.zeros((height, width), dtype=bool)
            mask[height // 8 : height // 4, width // 3 : width // 2] = True
            dets.append(Detection("picture", 0.6, mask, None, _box(mask)))
        out.append((f, dets[:3]))
    return out


def _timed(fn: Callable[[], object]) -> tuple[float, float]:
    """(wall ms, CPU ms) of one call."""
    w0, c0 = time.perf_counter(), time.process_time()
    fn()
    return (time.perf_counter() - w0) * 1e3, (time.process_time() - c0) * 1e3


def map_update_times_ms(width: int, height: int, repeats: int) -> tuple[float, float]:
    """Median (wall ms, CPU ms) of one frame folded into the map."""
    frames = _frames(width, height, 16)
    m = BevMap(MapConfig())
    for f, d in frames[:10]:
        m.update(f, d)
    wall, cpu = [], []
    for r in range(repeats):
        f, d = frames[r % len(frames)]
        w, c = _timed(lambda f=f, d=d: m.update(f, d))  # type: ignore[misc]
        wall.append(w)
        cpu.append(c)
    return statistics.median(wall), statistics.median(cpu)


def map_update_ms(width: int, height: int, repeats: int) -> float:
    return map_update_times_ms(width, height, repeats)[0]


def _planning_grid(seed: int = 7) -> tuple[GridFrame, np.ndarray]:
    frame = GridFrame((0.0, 0.0), 0.05, (400, 400))
    rng = np.random.default_rng(seed)
    blocked = np.zeros(frame.shape, dtype=bool)
    for _ in range(40):
        r, c = rng.integers(20, 380, size=2)
        h, w = rng.integers(4, 30, size=2)
        blocked[r : r + h, c : c + w] = True
    blocked[100:104, 0:300] = True  # long walls forcing detours
    blocked[250:254, 100:400] = True
    blocked[:8, :] = blocked[-8:, :] = True
    blocked[:, :8] = blocked[:, -8:] = True
    blocked[10:30, 10:30] = False
    blocked[370:390, 370:390] = False
    return frame, blocked


def fmm_figures(repeats: int) -> dict[str, float]:
    frame, blocked = _planning_grid()
    start, goal = (1.0, 1.0), (19.0, 19.0)
    fast, full = FmmPlanner(), FmmPlanner(corridor_m=None)
    plan = fast.plan(frame, blocked, None, start, goal)
    assert plan is not None
    t_fast, t_full, c_fast = [], [], []
    for _ in range(repeats):
        w, c = _timed(lambda: fast.plan(frame, blocked, None, start, goal))
        t_fast.append(w)
        c_fast.append(c)
        t_full.append(_timed(lambda: full.plan(frame, blocked, None, start, goal))[0])
    geo = geodesic_distance(~blocked, frame, start, goal)
    return {
        "fmm_ms_20m_5cm": round(statistics.median(t_fast), 2),
        "fmm_cpu_ms_20m_5cm": round(statistics.median(c_fast), 2),
        "fmm_full_field_ms_20m_5cm": round(statistics.median(t_full), 2),
        "fmm_path_over_geodesic": round(plan.length_m / geo, 4),
    }


def measure(quick: bool) -> dict[str, Any]:
    reps = 10 if quick else 40
    out: dict[str, Any] = {}
    for (w, h), n in (((320, 200), reps), ((640, 400), max(reps // 2, 5))):
        wall, cpu = map_update_times_ms(w, h, n)
        out[f"map_update_ms_{w}x{h}"] = round(wall, 2)
        out[f"map_update_cpu_ms_{w}x{h}"] = round(cpu, 2)
    out.update(fmm_figures(5 if quick else 15))
    return out


if __name__ == "__main__":
    import json

    print(json.dumps(measure(quick=False), sort_keys=True))
