"""An object's footprint as a rectangle (map frame, metres), and fitting one to map points.

Distances are taken to the rectangle with its short ends rounded (see Outline.distance).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from gcvln.types import FloatArray


def _offsets(points: npt.ArrayLike, centre: tuple[float, float]) -> tuple[FloatArray, FloatArray]:
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    return p[:, 0] - centre[0], p[:, 1] - centre[1]


# How much of the long axis' middle segment the rounding keeps (0: a disc of the short
# half-size around the centre, 1: a stadium touching the long sides end to end). One half
# keeps the middle of a long side the nearest place without making its corners as near.
ROUNDED_FRACTION = 0.5


@dataclass(frozen=True)
class Outline:
    """An object's footprint as a rectangle: centre (map frame, m), half-sizes along its own
    axes (m) and the yaw of its first axis (rad, counter-clockwise from map +x)."""

    centre: tuple[float, float]
    half_size_m: tuple[float, float]
    yaw_rad: float = 0.0

    @classmethod
    def from_box(cls, x_min: float, x_max: float, y_min: float, y_max: float) -> Outline:
        """The axis-aligned rectangle of a box (map frame, m)."""
        return cls(
            (0.5 * (x_min + x_max), 0.5 * (y_min + y_max)),
            (0.5 * (x_max - x_min), 0.5 * (y_max - y_min)),
        )

    def _frame(self, points: npt.ArrayLike) -> tuple[FloatArray, FloatArray, float, float]:
        """Points in the outline's axes with the long axis first: (u, w, long, short half)."""
        dx, dy = _offsets(points, self.centre)
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        u, w = c * dx + s * dy, -s * dx + c * dy
        hx, hy = self.half_size_m
        return (u, w, hx, hy) if hx >= hy else (w, u, hy, hx)

    def distance(self, points: npt.ArrayLike) -> FloatArray:
        """(N,) distance of each point to the outline with its short ends rounded: the points
        within the short half-size of the middle ROUNDED_FRACTION of the long axis' inner
        segment (a stadium), 0 inside. In front of the middle of a long side it is the distance
        to that side; toward the corners it grows faster, so the middle of a side is the
        nearest place to stand ("next to the sofa")."""
        u, w, long_m, short_m = self._frame(points)
        half_segment = (long_m - short_m) * ROUNDED_FRACTION
        along = np.maximum(np.abs(u) - half_segment, 0.0)
        return np.asarray(np.maximum(np.hypot(along, w) - short_m, 0.0), dtype=float)

    def rectangle_distance(self, points: npt.ArrayLike) -> FloatArray:
        """(N,) distance of each point to the rectangle itself (corners square), 0 inside."""
        u, w, long_m, short_m = self._frame(points)
        du = np.maximum(np.abs(u) - long_m, 0.0)
        dw = np.maximum(np.abs(w) - short_m, 0.0)
        return np.asarray(np.hypot(du, dw), dtype=float)

    def nearest(self, point: npt.ArrayLike) -> FloatArray:
        """The rounded outline's point nearest to `point` (2,) (the point itself inside)."""
        p = np.asarray(point, dtype=float).reshape(2)
        u, w, long_m, short_m = self._frame(p)
        half_segment = (long_m - short_m) * ROUNDED_FRACTION
        on_u = float(np.clip(u[0], -half_segment, half_segment))
        gap = np.array([u[0] - on_u, w[0]])
        r = float(np.hypot(*gap))
        if r <= short_m:
            return p
        local = np.array([on_u, 0.0]) + gap * (short_m / r)
        hx, hy = self.half_size_m
        lu, lw = (local[0], local[1]) if hx >= hy else (local[1], local[0])
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        return np.array([self.centre[0] + c * lu - s * lw, self.centre[1] + s * lu + c * lw])

    @property
    def radius_m(self) -> float:
        """The circumscribed circle's radius."""
        return float(math.hypot(*self.half_size_m))

    def to_json(self) -> dict[str, object]:
        return {
            "centre": [round(self.centre[0], 4), round(self.centre[1], 4)],
            "half_size_m": [round(self.half_size_m[0], 4), round(self.half_size_m[1], 4)],
            "yaw_rad": round(self.yaw_rad, 4),
        }


def fit_outline(points_xy: npt.ArrayLike, margin_m: float = 0.0) -> Outline | None:
    """The rectangle along the points' principal axes that holds every point (grown by
    margin_m on each side, e.g. half a map cell); None for no points."""
    p = np.asarray(points_xy, dtype=float).reshape(-1, 2)
    if p.shape[0] == 0:
        return None
    mean = p.mean(axis=0)
    yaw = 0.0
    if p.shape[0] >= 3:
        cov = np.cov((p - mean).T)
        values, vectors = np.linalg.eigh(cov)
        major = vectors[:, int(np.argmax(values))]
        yaw = math.atan2(float(major[1]), float(major[0]))
    c, s = math.cos(yaw), math.sin(yaw)
    u = c * (p[:, 0] - mean[0]) + s * (p[:, 1] - mean[1])
    w = -s * (p[:, 0] - mean[0]) + c * (p[:, 1] - mean[1])
    mid_u, mid_w = 0.5 * (u.max() + u.min()), 0.5 * (w.max() + w.min())
    centre = (float(mean[0] + c * mid_u - s * mid_w), float(mean[1] + s * mid_u + c * mid_w))
    half = (
        float(0.5 * (u.max() - u.min()) + margin_m),
        float(0.5 * (w.max() - w.min()) + margin_m),
    )
    return Outline(centre, half, yaw)
