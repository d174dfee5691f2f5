"""Open space around a point: the clearance field and the objective term that prefers it.

`ClearanceField` is the distance (m) from each cell of a map-frame grid to the nearest known
obstacle cell; called on (N, 2) map-frame points it returns their clearance (0 outside the grid:
no evidence of open space there). `OpenSpaceTerm` adds rate * min(clearance, cap) to P1's
objective (never negative, so the feasible set is unchanged): the last waypoint's shaping in
gcvln.solver.shaping.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy import ndimage

from gcvln.geometry.grid import GridFrame
from gcvln.graph.terms import Box
from gcvln.types import FloatArray


def central_difference(
    evaluate: Callable[[FloatArray], FloatArray], point: npt.ArrayLike, step_m: float
) -> FloatArray:
    """The gradient of a term given by its (N, 2) -> (N,) `evaluate` at `point`, by central
    differences of step_m along x and y (for terms sampled from a raster field)."""
    p = np.asarray(point, dtype=float).reshape(2)
    h = step_m
    v = evaluate(p[None, :] + np.array([(h, 0.0), (-h, 0.0), (0.0, h), (0.0, -h)]))
    return np.array([(v[0] - v[1]) / (2 * h), (v[2] - v[3]) / (2 * h)])


@dataclass(frozen=True, eq=False)
class ClearanceField:
    """Distance to the nearest obstacle cell, per cell of `frame` (metres)."""

    frame: GridFrame
    distance_m: FloatArray

    @classmethod
    def from_obstacles(cls, frame: GridFrame, obstacles: npt.NDArray[np.bool_]) -> ClearanceField:
        """From a (rows, cols) obstacle mask on `frame` (True: occupied)."""
        if obstacles.size == 0 or not obstacles.any():
            return cls(frame, np.full(obstacles.shape, np.inf))
        field = ndimage.distance_transform_edt(~obstacles) * frame.cell_m
        return cls(frame, np.asarray(field, dtype=float))

    def __call__(self, points: npt.ArrayLike) -> FloatArray:
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        if p.shape[0] == 0 or self.distance_m.size == 0:
            return np.zeros(p.shape[0])
        return np.asarray(self.frame.sample(self.distance_m, p, 0.0), dtype=float)


@dataclass(frozen=True)
class OpenSpaceTerm:
    """rate * min(clearance(v), cap): >= 0 everywhere, larger in open space."""

    clearance: ClearanceField
    rate_per_m: float
    cap_m: float
    kind: str = "open_space"

    def evaluate(self, points: npt.ArrayLike) -> FloatArray:
        c = np.minimum(self.clearance(points), self.cap_m)
        return np.asarray(self.rate_per_m * c, dtype=float)

    def gradient(self, point: npt.ArrayLike) -> FloatArray:
        # Over one map cell: the field is piecewise constant per cell.
        return central_difference(self.evaluate, point, self.clearance.frame.cell_m)

    def bounds(self) -> Box | None:
        return None

    def slack(self, points: npt.ArrayLike, radius_m: float) -> FloatArray:
        # Clearance is 1-Lipschitz (one cell of rasterisation slack added).
        n = np.asarray(points, dtype=float).reshape(-1, 2).shape[0]
        step = radius_m + self.clearance.frame.cell_m
        return np.full(n, self.rate_per_m * min(step, self.cap_m))


__all__ = ["ClearanceField", "OpenSpaceTerm", "central_difference"]
