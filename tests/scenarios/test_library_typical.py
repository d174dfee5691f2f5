"""Three library scenarios through `testbench suite` under the `typical` detector preset.

What it holds: the preset reaches the whole stack (the runs report detector statistics with
misses, as a real open-vocabulary detector has) and every run ends on its own terms (no error
row). Success under `typical` is measured and reported (docs/perception-model.md), not asserted
here: three runs are too few for a rate.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
NAMES = ("hall", "corridor", "living_room_weave")


@pytest.mark.slow
def test_three_library_scenarios_run_under_the_typical_detector(tmp_path: Path) -> None:
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "testbench",
            "suite",
            *(str(SCENARIOS / f"{name}.yaml") for name in NAMES),
            "--workers",
            "2",
            "--out",
            str(tmp_path / "suite"),
            "--no-record",
            "--set",
            "sensors.detector.preset=typical",
        ],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert out.returncode in (0, 1), out.stderr[-2000:]
    summary = json.loads((tmp_path / "suite" / "summary.json").read_text())
    runs = summary["runs"]
    assert sorted(r["scenario"] for r in runs) == sorted(NAMES)
    for run in runs:
        assert not run.get("error"), run.get("error")
        stats = run["detector_stats"]
        assert stats["preset"] == "typical"
        per_class = stats["per_class"].values()
        found = sum(c["tp"] for c in per_class)
        missed = sum(c["fn"] for c in per_class)
        assert found > 0, run["scenario"]
        assert missed > 0, run["scenario"]  # the ideal detector never misses a visible object
