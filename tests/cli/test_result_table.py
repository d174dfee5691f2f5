"""The result table a run prints: which base ran, what "shortest" measures, start-up time."""

from __future__ import annotations

import io
import re

from testbench.cli.progress import print_result_table, seconds_since_start
from testbench.runner.evaluation.result import Result


def _result(**extra: object) -> Result:
    fields: dict[str, object] = {
        "scenario": "hall",
        "seed": 7,
        "success": True,
        "ne": 0.6,
        "osr": True,
        "spl": 1.0,
        "ndtw": 0.85,
        "sdtw": 0.85,
        "path_length": 16.06,
        "collisions": 0,
        "stop_reason": "stopped",
        "sim_time_s": 54.6,
        "wall_time_s": 9.7,
        "planning_ms_median": 20.0,
        "planning_ms_p95": 40.0,
        "shortest_path_m": 16.34,
        "base": "serial",
    }
    fields.update(extra)
    return Result(**fields)  # type: ignore[arg-type]


def test_the_table_names_the_base_and_what_shortest_means() -> None:
    out = io.StringIO()
    print_result_table(_result(), out)
    text = out.getvalue()
    assert "hall (seed 7, agent gcvln, base serial)" in text
    assert "16.06 m (shortest to the goal point 16.34 m)" in text
    match = re.search(r"54\.6 s / 9\.7 s \((\d+\.\d) s with start-up\)", text)
    assert match is not None


def test_seconds_since_start_counts_from_the_process_start() -> None:
    first = seconds_since_start()
    assert 0.0 < first < 3600.0
    assert seconds_since_start() >= first
