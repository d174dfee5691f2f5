"""Throughput: episodes per core-hour, the lean rendering and the baseline code it compares with."""

from __future__ import annotations

from typing import Any

import pytest

from testbench.bench.figures_throughput import (
    BASELINE_REF,
    BaselineWorker,
    baseline_code,
    compare,
    episodes_per_core_hour,
)
from testbench.runner.episode.run import RunConfig, run_episode
from testbench.scenario import load_scenario
from tests.conftest import SCENARIOS_DIR

HALL = SCENARIOS_DIR / "hall.yaml"
SHORT = "limits.time_s=3"


def test_core_hour_conversion() -> None:
    assert episodes_per_core_hour(3, 36.0) == pytest.approx(300.0)
    assert episodes_per_core_hour(3, 0.0) == 0.0


def _camera_after(kind: str, full_render: bool) -> Any:
    seen: dict[str, Any] = {}

    def keep_sim(ctx: Any, sim: Any, base: Any, agent: Any) -> None:
        seen["camera"] = sim.camera
        return None

    scenario = load_scenario(HALL, [SHORT, f"agent.kind={kind}"])
    run_episode(scenario, RunConfig(full_render=full_render), recorder_factory=keep_sim)
    return seen["camera"]


def test_frames_nobody_reads_are_not_rendered() -> None:
    assert _camera_after("reference", full_render=False).frames_rendered == 0
    camera = _camera_after("reference", full_render=True)
    assert camera.frames_rendered >= 10 and camera.color  # 5 Hz for 3 s, in colour


def test_colour_is_skipped_when_the_detector_reads_segmentation_only() -> None:
    camera = _camera_after("gcvln", full_render=False)
    assert camera.frames_rendered >= 10 and camera.color is False
    assert _camera_after("gcvln", full_render=True).color is True


@pytest.mark.slow
@pytest.mark.timeout(300)
def test_lean_rendering_gives_the_same_results_with_less_cpu() -> None:
    # the reference agent reads no frames: the lean path renders none
    figures = compare([HALL, SCENARIOS_DIR / "corridor.yaml"], ["agent.kind=reference", SHORT])
    assert figures["episodes"] == 2 and figures["equal"] is True
    assert 0.0 < figures["cpu_s"] < figures["cpu_s_full_render"]
    gcvln = compare([HALL], [SHORT])
    assert gcvln["equal"] is True


def test_a_missing_baseline_ref_is_a_clear_error() -> None:
    with pytest.raises(RuntimeError, match="no-such-ref"), baseline_code("no-such-ref"):
        pass


def test_the_baseline_code_runs_in_its_own_process_and_agrees() -> None:
    try:
        with baseline_code(BASELINE_REF) as code:
            assert (code / "testbench" / "bench").is_dir()
            worker = BaselineWorker(code)
            try:
                figures = compare([HALL], [SHORT, "agent.kind=reference"], baseline=worker)
            finally:
                worker.close()
    except RuntimeError as exc:  # not a git checkout (an installed copy): nothing to compare
        pytest.skip(str(exc))
    assert figures["equal"] is True
    assert figures["cpu_s_baseline"] > 0.0
