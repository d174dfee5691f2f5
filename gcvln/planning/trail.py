"""The ground the robot's centre has driven over, kept passable for planning.

Odom frame, metres. The planner inflates every occupied cell by the footprint radius. After the
robot has squeezed past a door leaf or touched a chair, the inflated obstacles around it can
close into a pocket that holds its own cell and nothing else, and every goal then ends
"unreachable" where it stands. The robot fitted where its centre has been, so those cells (and
their 4-neighbours, which keep a diagonal step 4-connected) are not blocked, even where the map
now holds them occupied: under odometry drift a wall seen again from the far side of a door is
drawn across the doorway the robot drove through, and that copy would seal the way back.
"""

from __future__ import annotations

import math

import numpy as np

from gcvln.geometry.grid import GridFrame
from gcvln.planning.fmm import BoolArray

_PLUS = np.array([(0, 0), (1, 0), (-1, 0), (0, 1), (0, -1)], dtype=np.int64)


class DrivenTrail:
    """Centre positions the robot has stood on, at most `spacing_m` apart."""

    def __init__(self, spacing_m: float = 0.025) -> None:
        self.spacing_m = spacing_m
        self._xy: list[tuple[float, float]] = []

    def __len__(self) -> int:
        return len(self._xy)

    def add(self, xy: tuple[float, float]) -> None:
        """Record the centre at `xy` (odom, m), filling a gap longer than the spacing."""
        if not self._xy:
            self._xy.append(xy)
            return
        last = self._xy[-1]
        gap = math.dist(last, xy)
        if gap < self.spacing_m:
            return
        steps = math.ceil(gap / self.spacing_m)
        for k in range(1, steps + 1):
            t = k / steps
            self._xy.append((last[0] + t * (xy[0] - last[0]), last[1] + t * (xy[1] - last[1])))

    def open_cells(self, blocked: BoolArray, frame: GridFrame) -> BoolArray:
        """`blocked` with the trail's cells and their 4-neighbours opened."""
        if not self._xy:
            return blocked
        cells = frame.to_cell(np.asarray(self._xy, dtype=float)).astype(np.int64)
        cells = (cells[:, None, :] + _PLUS[None, :, :]).reshape(-1, 2)
        cells = cells[frame.inside(cells)]
        out = blocked.copy()
        out[cells[:, 0], cells[:, 1]] = False
        return out
