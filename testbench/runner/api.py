"""The Python API: run one scenario file (as `testbench run` does) or a suite of them."""

from __future__ import annotations

import datetime as _dt
import logging
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from testbench.runner.episode import Progress, RunConfig, run_episode
from testbench.runner.live import LiveConfig
from testbench.runner.result import Result
from testbench.scenario import Scenario, load_scenario

log = logging.getLogger(__name__)


def default_out_dir(name: str, prefix: str = "") -> Path:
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


def run(path: str | Path, **overrides: Any) -> Result:
    """Run a scenario file. Keyword overrides are dotted scenario keys with `__` for dots
    (agent__ablation="no_backtracking") or the run options seed, base, out_dir, record,
    record_format ("mcap" or "ros2")."""
    seed = overrides.pop("seed", None)
    base = overrides.pop("base", "sim")
    out_dir = overrides.pop("out_dir", None)
    record = bool(overrides.pop("record", True))
    record_format = str(overrides.pop("record_format", "mcap"))
    sets = [f"{k.replace('__', '.')}={_yaml_scalar(v)}" for k, v in overrides.items()]
    scenario = load_scenario(path, sets)
    text = Path(path).read_text(encoding="utf-8")
    return run_scenario(
        scenario,
        RunConfig(seed=seed, base=base),
        Path(out_dir) if out_dir else None,
        record,
        source_text=text,
        overrides=sets,
        record_format=record_format,
    )


def _yaml_scalar(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def suite(paths: Sequence[str | Path], **options: Any) -> Any:
    """Run many scenarios in worker processes or on Ray (engine="ray"); see
    testbench.runner.suite.run_suite."""
    from testbench.runner.suite import run_suite

    return run_suite([Path(p) for p in paths], **options)
