"""A maze of axis-aligned walls with its exact geodesic from a visibility graph (test aid)."""

from __future__ import annotations

import heapq
import math

import numpy as np

from gcvln.geometry.grid import GridFrame

Rect = tuple[float, float, float, float]  # x0, x1, y0, y1

CELL_M = 0.05
SIZE_XY = (10.0, 6.0)
WALLS: list[Rect] = [
    (0.0, 10.0, 0.0, 0.2),
    (0.0, 10.0, 5.8, 6.0),
    (0.0, 0.2, 0.0, 6.0),
    (9.8, 10.0, 0.0, 6.0),
    (2.0, 2.2, 0.0, 4.5),
    (4.5, 4.7, 1.5, 6.0),
    (7.0, 7.2, 0.0, 4.5),
    (5.5, 6.2, 2.5, 3.2),  # a pillar in the middle corridor
]
START_XY = (1.0, 1.0)
GOAL_XY = (9.0, 1.0)


def maze_grid() -> tuple[GridFrame, np.ndarray]:
    frame = GridFrame.covering((0.0, 0.0), SIZE_XY, CELL_M)
    xs, ys = frame.cell_centres()
    free = np.ones(frame.shape, dtype=bool)
    for x0, x1, y0, y1 in WALLS:
        free &= ~((xs > x0) & (xs < x1) & (ys > y0) & (ys < y1))
    return frame, free


def _segment_hits_open_rect(p: tuple[float, float], q: tuple[float, float], r: Rect) -> bool:
    """Liang-Barsky clip of segment pq against the open rectangle r (touching is allowed)."""
    eps = 1e-9
    x0, x1, y0, y1 = r[0] + eps, r[1] - eps, r[2] + eps, r[3] - eps
    dx, dy = q[0] - p[0], q[1] - p[1]
    t0, t1 = 0.0, 1.0
    for pk, qk in ((-dx, p[0] - x0), (dx, x1 - p[0]), (-dy, p[1] - y0), (dy, y1 - p[1])):
        if abs(pk) < 1e-15:
            if qk < 0:
                return False
            continue
        t = qk / pk
        if pk < 0:
            t0 = max(t0, t)
        else:
            t1 = min(t1, t)
        if t0 > t1:
            return False
    return t1 - t0 > 1e-9


def true_geodesic_m(start: tuple[float, float], goal: tuple[float, float]) -> float:
    """Shortest path length among the walls: Dijkstra on the visibility graph of wall corners."""
    nodes = [start, goal]
    for x0, x1, y0, y1 in WALLS:
        nodes += [(x0, y0), (x0, y1), (x1, y0), (x1, y1)]
    n = len(nodes)
    dist = [math.inf] * n
    dist[0] = 0.0
    heap = [(0.0, 0)]
    while heap:
        d, i = heapq.heappop(heap)
        if d > dist[i]:
            continue
        if i == 1:
            return d
        for j in range(n):
            if j == i:
                continue
            if any(_segment_hits_open_rect(nodes[i], nodes[j], w) for w in WALLS):
                continue
            nd = d + math.dist(nodes[i], nodes[j])
            if nd < dist[j]:
                dist[j] = nd
                heapq.heappush(heap, (nd, j))
    return math.inf
