"""A georeferenced 2D grid: cell (row, col) <-> planar point (x, y) in metres.

Row index grows with y, column index with x; `origin_xy` is the outer corner of cell (0, 0).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from gcvln.types import FloatArray


@dataclass(frozen=True)
class GridFrame:
    """Where a grid of `shape` (rows, cols) with square cells of `cell_m` sits in the plane."""

    origin_xy: tuple[float, float]
    cell_m: float
    shape: tuple[int, int]

    @classmethod
    def covering(
        cls,
        min_xy: tuple[float, float],
        max_xy: tuple[float, float],
        cell_m: float,
        pad_m: float = 0.0,
    ) -> GridFrame:
        """The smallest grid covering the box [min_xy, max_xy] grown by pad_m."""
        x0, y0 = min_xy[0] - pad_m, min_xy[1] - pad_m
        x1, y1 = max_xy[0] + pad_m, max_xy[1] + pad_m
        cols = int(np.ceil((x1 - x0) / cell_m - 1e-9))
        rows = int(np.ceil((y1 - y0) / cell_m - 1e-9))
        return cls((x0, y0), cell_m, (max(rows, 1), max(cols, 1)))

    def to_cell(self, xy: npt.ArrayLike) -> npt.NDArray[np.int64]:
        """Points (..., 2) in metres -> integer cells (..., 2) as (row, col); may lie outside."""
        p = np.asarray(xy, dtype=float)
        col = np.floor((p[..., 0] - self.origin_xy[0]) / self.cell_m).astype(np.int64)
        row = np.floor((p[..., 1] - self.origin_xy[1]) / self.cell_m).astype(np.int64)
        return np.stack([row, col], axis=-1)

    def to_xy(self, cells: npt.ArrayLike) -> FloatArray:
        """Cells (..., 2) as (row, col) -> their centres (..., 2) as (x, y) in metres."""
        c = np.asarray(cells, dtype=float)
        x = self.origin_xy[0] + (c[..., 1] + 0.5) * self.cell_m
        y = self.origin_xy[1] + (c[..., 0] + 0.5) * self.cell_m
        return np.stack([x, y], axis=-1)

    def inside(self, cells: npt.ArrayLike) -> npt.NDArray[np.bool_]:
        c = np.asarray(cells)
        return (
            (c[..., 0] >= 0)
            & (c[..., 0] < self.shape[0])
            & (c[..., 1] >= 0)
            & (c[..., 1] < self.shape[1])
        )

    def sample(self, values: npt.NDArray[Any], xy: npt.ArrayLike, fill: Any) -> npt.NDArray[Any]:
        """`values` (an array of `shape`) at the cells holding points (N, 2) in metres; `fill`
        for points off the grid."""
        p = np.asarray(xy, dtype=float).reshape(-1, 2)
        out = np.full(p.shape[0], fill, dtype=values.dtype)
        cells = self.to_cell(p)
        inside = self.inside(cells)
        c = cells[inside]
        out[inside] = values[c[:, 0], c[:, 1]]
        return out

    @property
    def extent_xy(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) in metres, for plotting."""
        x0, y0 = self.origin_xy
        return (x0, x0 + self.shape[1] * self.cell_m, y0, y0 + self.shape[0] * self.cell_m)

    def cell_centres(self) -> tuple[FloatArray, FloatArray]:
        """Arrays X, Y of shape `shape` with each cell centre's coordinates."""
        xs = self.origin_xy[0] + (np.arange(self.shape[1]) + 0.5) * self.cell_m
        ys = self.origin_xy[1] + (np.arange(self.shape[0]) + 0.5) * self.cell_m
        return np.meshgrid(xs, ys)
