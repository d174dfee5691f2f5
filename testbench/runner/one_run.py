"""One scenario run with its files: the episode, then result.json, run.mcap and the picture."""

from __future__ import annotations

import datetime as _dt
import logging
from collections.abc import Callable, Sequence
from pathlib import Path

from testbench.runner.control_loop import Progress
from testbench.runner.episode.run import RunConfig, run_episode
from testbench.runner.evaluation.result import Result
from testbench.runner.recording.live import LiveConfig
from testbench.scenario import Scenario

log = logging.getLogger(__name__)


def default_out_dir(name: str, prefix: str = "") -> Path:
    """runs/<prefix><name>-<local time to the microsecond>/, relative to the current folder."""
    stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S-%f")
    return Path("runs") / f"{prefix}{name}-{stamp}"


def run_scenario(
    scenario: Scenario,
    options: RunConfig | None = None,
    out_dir: Path | None = None,
    record: bool = True,
    progress: Callable[[Progress], None] | None = None,
    source_text: str | None = None,
    overrides: Sequence[str] = (),
    record_format: str = "mcap",
    live: LiveConfig | None = None,
) -> Result:
    """Run a loaded scenario; write result.json (and run.mcap, topdown.png) into out_dir.
    record_format "ros2" also converts run.mcap into a ROS 2 bag in out_dir/ros2/; `live`
    serves the episode over the Foxglove WebSocket protocol while it runs."""
    options = options or RunConfig()
    for warning in scenario.warnings:  # what validate warns about, said once before the run
        log.warning("%s", warning)
    out = out_dir or default_out_dir(scenario.name)
    out.mkdir(parents=True, exist_ok=True)
    from testbench.runner.artefacts import ArtefactWriter

    writer = ArtefactWriter(
        out,
        scenario,
        source_text,
        overrides,
        options,
        record,
        record_format=record_format,
        live=live,
    )
    try:
        result, trace, ctx = run_episode(
            scenario, options, progress=progress, recorder_factory=writer.recorder_factory
        )
        result.scenario_file = str(getattr(scenario, "_source_path", "") or "")
        result.out_dir = str(out)
        writer.finish(result, trace, ctx)
    finally:
        writer.close()
    return result


__all__ = ["default_out_dir", "run_scenario"]
