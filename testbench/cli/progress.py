"""Terminal output for runs: a live progress line and the result table."""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any, TextIO

from testbench.runner.control_loop import Progress
from testbench.runner.evaluation.result import Result

_IMPORTED_AT = time.perf_counter()


class ProgressLine:
    """One line rewritten in place on a terminal; a line every 10 simulated s otherwise."""

    def __init__(self, name: str, stream: TextIO) -> None:
        self.name = name
        self.stream = stream
        self.tty = stream.isatty()
        self._next_plain_s = 0.0
        self._shown = False

    def update(self, p: Progress) -> None:
        text = (
            f"{self.name}  t={p.sim_time_s:6.1f} s  driven {p.driven_m:5.1f} m  "
            f"to goal {p.goal_distance_m:5.1f} m  {p.status}"
        )
        if self.tty:
            self.stream.write("\r\x1b[2K" + text[:160])
            self.stream.flush()
            self._shown = True
        elif p.sim_time_s >= self._next_plain_s:
            self._next_plain_s = p.sim_time_s + 10.0
            self.stream.write(text + "\n")
            self.stream.flush()

    def close(self) -> None:
        if self.tty and self._shown:
            self.stream.write("\n")
            self.stream.flush()


def seconds_since_start() -> float:
    """Wall seconds since this process started (Linux: from /proc; elsewhere since this module
    was imported, which is early in every command)."""
    try:
        fields = Path("/proc/self/stat").read_text().rsplit(")", 1)[1].split()
        start_ticks = float(fields[19])  # field 22 of stat(5): start time after boot, in ticks
        uptime_s = float(Path("/proc/uptime").read_text().split()[0])
        return max(0.0, uptime_s - start_ticks / os.sysconf("SC_CLK_TCK"))
    except (OSError, ValueError, IndexError):
        return time.perf_counter() - _IMPORTED_AT


def describe_fault(fault: dict[str, Any]) -> str:
    """One scenario fault for a person: type, window and what it did."""
    what = fault["type"]
    sensor = fault.get("params", {}).get("sensor")
    if sensor:
        what += f" ({sensor})"
    if fault.get("end_s") is None:
        return f"{what} from {fault['start_s']:.1f} s: the run ended before it began"
    window = f"{fault['start_s']:.1f}-{fault['end_s']:.1f} s"
    effects = ", ".join(f"{n} {k.replace('_', ' ')}" for k, n in fault["effects"].items())
    return f"{what} {window}: {effects or 'no effect counted'}"


def print_result_table(result: Result, stream: TextIO) -> None:
    """The result as a table; the wall time row adds the command's own start-up (imports,
    loading, the ground truth) to the episode's wall time."""
    from rich.console import Console
    from rich.table import Table

    from testbench.runner.evaluation.failure import describe_failure

    title = f"{result.scenario} (seed {result.seed}, agent {result.agent}, base {result.base})"
    table = Table(title=title)
    table.add_column("metric")
    table.add_column("value", justify="right")
    rows = [
        ("success", "yes" if result.success else "no"),
        ("stop reason", result.stop_reason),
        ("navigation error", f"{result.ne:.2f} m"),
        ("oracle success", "yes" if result.osr else "no"),
        ("SPL", f"{result.spl:.3f}"),
        ("nDTW / SDTW", f"{result.ndtw:.3f} / {result.sdtw:.3f}"),
        (
            "path length",
            # the shortest path ends at the goal point, a run may stop anywhere within the radius
            f"{result.path_length:.2f} m"
            f" (shortest to the goal point {result.shortest_path_m:.2f} m)",
        ),
        ("collisions", str(result.collisions)),
        (
            "simulated / wall time",
            f"{result.sim_time_s:.1f} s / {result.wall_time_s:.1f} s"
            f" ({seconds_since_start():.1f} s with start-up)",
        ),
        (
            "planning median / p95",
            f"{result.planning_ms_median:.1f} / {result.planning_ms_p95:.1f} ms",
        ),
        ("expectation", "met" if result.expect_met else "; ".join(result.expect_failures)),
    ]
    if result.failure:
        rows.insert(2, ("failure", describe_failure(result.failure)))
    if result.fault:
        rows.insert(2, ("fault", result.fault))
    for fault in result.faults:
        rows.append(("injected fault", describe_fault(fault)))
    for key, value in rows:
        table.add_row(key, value)
    Console(file=stream, width=100).print(table)
    if result.out_dir:
        stream.write(f"artefacts: {result.out_dir}\n")
