"""Acceptance on the real R2R/REVERIE corpus (../shared/data): error rate and FGR2R agreement."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from testbench.bench import figures_decompose
from tests.benchmark_scripts import load_benchmark


def _report_module() -> Any:
    return load_benchmark("decomposer_report")


@pytest.mark.slow
def test_corpus_error_rate_and_stage_agreement() -> None:
    module = _report_module()
    report = module.measure(module.DEFAULT_DATA)
    if report is None:
        pytest.skip(f"no corpus under {module.DEFAULT_DATA}")
    assert report["instructions"] > 10_000
    assert report["no_stage_rate"] < 0.02
    assert report["other_errors"] == 0
    assert report["fgr2r_stage_mad"] <= 1.0
    assert set(report["directions"]) == {"front", "left", "right", "back", "unknown"}
    assert {"through", "pass", "near", "weave", "left", "right"} <= set(report["relations"])


def test_report_skips_cleanly_without_data(tmp_path: Path) -> None:
    assert _report_module().measure(tmp_path / "absent") is None


def test_bench_figure_decompose_per_s() -> None:
    figures = figures_decompose.measure(quick=True)
    # the target is >= 500/s; a loose floor here, since CI machines are shared and noisy
    assert figures["decompose_per_s"] >= 100
    assert figures["decompose_sample_stages_mean"] >= 1.0
