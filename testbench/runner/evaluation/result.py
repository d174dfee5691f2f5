"""The result of one episode: what `result.json` holds (all keys lower-case, SI units).

Contract keys (design.md): scenario, seed, success, ne, osr, spl, ndtw, sdtw, path_length,
collisions, stop_reason, sim_time_s, wall_time_s, planning_ms_median, planning_ms_p95, and
(second round) failure.
Timing fields differ between runs of the same seed; everything else is reproducible.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from testbench.runner.evaluation.metrics import EpisodeMetrics

TIMING_FIELDS = ("wall_time_s", "planning_ms_median", "planning_ms_p95", "sim_rtf")
STOP_REASONS = ("stopped", "search_bound", "time_limit", "distance_limit", "fault")


@dataclass
class Result(EpisodeMetrics):
    """One episode's outcome: its metrics (EpisodeMetrics' fields) and how it came about;
    `expect_failures` lists the scenario expectations that failed."""

    scenario: str
    seed: int
    stop_reason: str
    sim_time_s: float
    wall_time_s: float
    planning_ms_median: float
    planning_ms_p95: float
    agent: str = "gcvln"
    ablation: str = "none"
    base: str = "sim"
    shortest_path_m: float = 0.0
    goal_radius_m: float = 3.0
    final_xy: list[float] = field(default_factory=list)
    sim_rtf: float = 0.0
    fault: str | None = None
    expect_met: bool = True
    expect_failures: list[str] = field(default_factory=list)
    scenario_file: str = ""
    out_dir: str = ""
    # The simulated detector's TP/FN/FP per class against the ground truth (None without one).
    detector_stats: dict[str, Any] | None = None
    # One entry per scenario fault: type, start_s, end_s, params and the counts of its effects
    # (frames_dropped, frames_withheld, detections_removed, ...).
    faults: list[dict[str, Any]] = field(default_factory=list)
    # Why the run failed, {cause, stage, node} (evaluation.failure); None on success.
    failure: dict[str, Any] | None = None

    def to_json_dict(self) -> dict[str, Any]:
        return {k: _finite(v) for k, v in asdict(self).items()}

    def write(self, path: Path) -> None:
        path.write_text(json.dumps(self.to_json_dict(), indent=2, sort_keys=True) + "\n")

    @classmethod
    def from_json_dict(cls, data: dict[str, Any]) -> Result:
        known = {k: v for k, v in data.items() if k in cls.__dataclass_fields__}
        return cls(**known)


def _finite(value: Any) -> Any:
    """JSON has no inf/nan: an unreachable distance is written as null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
