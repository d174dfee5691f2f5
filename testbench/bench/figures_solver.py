"""Solver figures: one P1 solve for one waypoint, raster vs SLSQP, with map look-ups.

Each timed solve: 1 to 4 constraints on one waypoint (type 1; type 2; type 1 + type 3;
type 2 + type 3 + type 5 + type 5 with the pass half-plane), all k solutions, and
reachability looked up on a 5 cm occupancy grid (free and connected to the start cell) of a
synthetic 16 m x 16 m floor with walls and furniture. Origins and headings are drawn at
random inside the free space. Both solvers solve the same problems in the same run.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from scipy import ndimage

from gcvln.config import AgentConfig
from gcvln.geometry.grid import GridFrame
from gcvln.graph import BoundConstraint, Constraint, ConstraintType, EdgeRole
from gcvln.solver import RasterSolver, SlsqpSolver, WaypointSolver, waypoint_problem

CELL_M = 0.05
TARGET_MEDIAN_MS = 5.0
TARGET_P95_MS = 20.0


def _floor() -> tuple[GridFrame, np.ndarray]:
    frame = GridFrame((-8.0, -8.0), CELL_M, (320, 320))
    occupied = np.zeros(frame.shape, dtype=bool)
    occupied[:4, :] = occupied[-4:, :] = occupied[:, :4] = occupied[:, -4:] = True
    occupied[150:156, :140] = True  # an interior wall with a gap
    occupied[150:156, 180:] = True
    occupied[40:80, 200:240] = True  # furniture
    occupied[220:250, 60:120] = True
    free = ~ndimage.binary_dilation(occupied, iterations=4)  # 0.2 m footprint
    labels, _ = ndimage.label(free)
    start = frame.to_cell([0.0, -3.0])
    reachable = labels == labels[start[0], start[1]]
    return frame, reachable


def _predicate(frame: GridFrame, reachable: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
    def lookup(points: np.ndarray) -> np.ndarray:
        return frame.sample(reachable, points, False)

    return lookup


def _spec(ctype: ConstraintType, parents: tuple[str, ...], **kw: Any) -> Constraint:
    return Constraint(ctype, "v", parents, 1, EdgeRole.WAYPOINT, **kw)


def _problems(count: int, seed: int) -> list[tuple[list[BoundConstraint], tuple[float, float]]]:
    frame, reachable = _floor()
    free_cells = np.argwhere(reachable)
    rng = np.random.default_rng(seed)
    out = []
    for i in range(count):
        origin = frame.to_xy(free_cells[rng.integers(len(free_cells))])
        ox, oy = float(origin[0]), float(origin[1])
        ref = float(rng.uniform(-math.pi, math.pi))
        obj = (ox + 2.5 * math.cos(ref), oy + 2.5 * math.sin(ref))
        side = (obj[0] + math.cos(ref + 1.2), obj[1] + math.sin(ref + 1.2))
        coords = {"w": (ox, oy), "o": obj, "s": side}
        kind = i % 4
        specs: list[Constraint]
        if kind == 0:
            specs = [_spec(ConstraintType.ANGLE, ("w",), heading_offset_deg=90.0)]
        elif kind == 1:
            specs = [
                _spec(
                    ConstraintType.ANGLE_DISTANCE,
                    ("w",),
                    heading_offset_deg=0.0,
                    distance_m=3.0,
                    distance_tolerance_m=1.5,
                )
            ]
        elif kind == 2:
            specs = [
                _spec(ConstraintType.ANGLE, ("w",), heading_offset_deg=0.0),
                _spec(ConstraintType.THROUGH, ("w", "o")),
            ]
        else:
            specs = [
                _spec(
                    ConstraintType.ANGLE_DISTANCE,
                    ("w",),
                    heading_offset_deg=0.0,
                    distance_m=4.0,
                    distance_tolerance_m=2.0,
                ),
                _spec(ConstraintType.THROUGH, ("w", "o")),
                _spec(ConstraintType.DISTANCE, ("s",)),
                _spec(ConstraintType.DISTANCE, ("o", "w"), heading_offset_deg=0.0, halfplane=True),
            ]
        out.append(([s.bind(coords, ref) for s in specs], (ox, oy)))
    return out


def _time(
    solver: WaypointSolver,
    problems: list[tuple[list[BoundConstraint], tuple[float, float]]],
    lookup: Callable[[np.ndarray], np.ndarray],
    config: AgentConfig,
) -> tuple[list[float], list[float], int]:
    times_ms, best, solved = [], [], 0
    for cons, origin in problems:
        problem = waypoint_problem(cons, origin, config, lookup)
        t0 = time.perf_counter()
        sols = solver.solve(problem)
        times_ms.append((time.perf_counter() - t0) * 1000.0)
        best.append(sols[0].objective if sols else math.nan)
        solved += bool(sols)
    return times_ms, best, solved


def _p95(values: list[float]) -> float:
    return float(np.percentile(values, 95))


def measure(quick: bool) -> dict[str, Any]:
    config = AgentConfig()
    frame, reachable = _floor()
    lookup = _predicate(frame, reachable)
    problems = _problems(24 if quick else 120, seed=7)
    solvers: dict[str, WaypointSolver] = {
        "raster": RasterSolver(config.solver.coarse_factor),
        "raster_exhaustive": RasterSolver(coarse_factor=1),
        "slsqp": SlsqpSolver(),
    }
    one_seed = AgentConfig().with_params(solver_seeds=1)
    figures: dict[str, Any] = {}
    results = {}
    for name, solver in solvers.items():
        _time(solver, problems[:4], lookup, config)  # warm-up: imports, caches
        times, best, solved = _time(solver, problems, lookup, config)
        results[name] = best
        figures[f"solver_{name}_ms_median"] = round(statistics.median(times), 3)
        figures[f"solver_{name}_ms_p95"] = round(_p95(times), 3)
        figures[f"solver_{name}_solved_fraction"] = round(solved / len(problems), 3)
    # SLSQP's floor: one local solve per round instead of config.solver.seeds.
    times, best, _ = _time(SlsqpSolver(), problems, lookup, one_seed)
    figures["solver_slsqp_1seed_ms_median"] = round(statistics.median(times), 3)
    figures["solver_slsqp_1seed_ms_p95"] = round(_p95(times), 3)
    results["slsqp_1seed"] = best
    figures["solver_slsqp_seeds"] = config.solver.seeds
    # How much objective the coarse-to-fine raster and SLSQP give up against the exhaustive
    # lattice search (positive: worse), mean over problems all three solved.
    ref = np.array(results["raster_exhaustive"])
    for name in ("raster", "slsqp", "slsqp_1seed"):
        got = np.array(results[name])
        ok = np.isfinite(ref) & np.isfinite(got)
        gap = (ref[ok] - got[ok]) / np.maximum(1.0, np.abs(ref[ok]))
        figures[f"solver_{name}_objective_gap_mean"] = (
            round(float(gap.mean()), 5) if ok.any() else None
        )
    default = config.solver.method
    figures["solver_default"] = default
    figures["solver_ms_median"] = figures[f"solver_{default}_ms_median"]
    figures["solver_ms_p95"] = figures[f"solver_{default}_ms_p95"]
    figures["solver_problems"] = len(problems)
    figures["solver_target_met"] = bool(
        figures["solver_ms_median"] <= TARGET_MEDIAN_MS
        and figures["solver_ms_p95"] <= TARGET_P95_MS
    )
    return figures
