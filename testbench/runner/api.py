"""The Python API: run one scenario file (as `testbench run` does) or a suite of them."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from testbench.runner.episode.run import RunConfig
from testbench.runner.evaluation.result import Result
from testbench.runner.one_run import default_out_dir, run_scenario
from testbench.scenario import load_scenario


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
    testbench.runner.suite.run.run_suite."""
    from testbench.runner.suite.run import run_suite

    return run_suite([Path(p) for p in paths], **options)


__all__ = ["default_out_dir", "run", "run_scenario", "suite"]
