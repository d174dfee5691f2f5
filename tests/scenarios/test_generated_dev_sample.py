"""Ten generated dev-split buildings through `testbench suite` with the GC-VLN agent.

The dev split (docs/generalization.md) is the generated set the agent's rules are chosen on;
its first ten scenarios here guard the generalization work: the SR threshold sits one
scenario below what the agent reached when the threshold was set, so a regression that loses
two of them fails the test suite. Every failed run must name its cause.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from testbench.generate import SPLITS, GenerateOptions, generate_scenario

SAMPLE = 10
# Successes among the first ten dev scenarios when the threshold was set (see the docstring).
REACHED = 7
MIN_SR = (REACHED - 1) / SAMPLE


@pytest.mark.slow
@pytest.mark.timeout(900)
def test_the_generated_dev_sample_holds_its_success_rate(tmp_path: Path) -> None:
    folder = tmp_path / "dev"
    folder.mkdir()
    for i in range(SAMPLE):
        g = generate_scenario(SPLITS["dev"].seed, i, GenerateOptions())
        (folder / f"{g.name}.yaml").write_text(g.text, encoding="utf-8")
    out = subprocess.run(
        [sys.executable, "-m", "testbench", "suite", str(folder), "--workers", "2",
         "--out", str(tmp_path / "suite"), "--no-record"],
        capture_output=True, text=True, timeout=880,
    )  # fmt: skip
    summary = json.loads((tmp_path / "suite" / "summary.json").read_text())
    table = (tmp_path / "suite" / "summary.md").read_text()
    runs = summary["runs"]
    assert len(runs) == SAMPLE, out.stderr[-2000:]
    sr = sum(1 for r in runs if r["success"]) / len(runs)
    assert sr >= MIN_SR, table
    for r in runs:
        if not r["success"]:
            assert (r.get("failure") or {}).get("cause"), f"{r['scenario']}: no failure cause"
