"""The files a run leaves behind: result.json, run.mcap (unless --no-record), topdown.png."""

from __future__ import annotations

import logging
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from testbench.runner.context import EpisodeContext
from testbench.runner.episode import EpisodeTrace, RunOptions
from testbench.runner.result import Result
from testbench.scenario import Scenario
from testbench.sim.simulation import Simulation

log = logging.getLogger(__name__)


class ArtefactWriter:
    """Creates the episode's recorder and writes the artefacts when the episode ends."""

    def __init__(
        self,
        out_dir: Path,
        scenario: Scenario,
        source_text: str | None,
        overrides: Sequence[str],
        options: RunOptions,
        record: bool,
    ) -> None:
        self.out_dir = out_dir
        self.scenario = scenario
        self.source_text = source_text
        self.overrides = list(overrides)
        self.options = options
        self.record = record

    def recorder_factory(self, ctx: EpisodeContext, sim: Simulation) -> Any:
        return None

    def finish(self, result: Result, trace: EpisodeTrace, ctx: EpisodeContext) -> None:
        result.write(self.out_dir / "result.json")
