"""The CI scenario suite: the whole library through `testbench suite` with the GC-VLN agent.

Every scenario's `expect` must hold (known failures leave `expect` out and are listed in the
README). SR >= 0.9 and SPL >= 0.6 are asserted over the runs of every scenario whose goal is
meant to be reached, the known failures included (the deliberate give-up and fault scenarios
expect no success, so they do not count there).
"""

from __future__ import annotations

import json
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


@pytest.mark.slow
def test_library_suite_is_green(tmp_path: Path) -> None:
    junit = tmp_path / "out.xml"
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "testbench",
            "suite",
            str(SCENARIOS),
            "--workers",
            "2",
            "--junit",
            str(junit),
            "--out",
            str(tmp_path / "suite"),
            "--no-record",
        ],
        capture_output=True,
        text=True,
        timeout=1500,
    )
    summary = json.loads((tmp_path / "suite" / "summary.json").read_text())
    table = (tmp_path / "suite" / "summary.md").read_text()
    assert out.returncode == 0, table
    cases = ET.parse(junit).getroot().findall("testcase")
    assert len(cases) == len(list(SCENARIOS.glob("*.yaml")))
    asked = [r for r in summary["runs"] if (r.get("expect") or {}).get("success") is not False]
    sr = sum(1 for r in asked if r["success"]) / len(asked)
    spl = sum(float(r["spl"]) for r in asked) / len(asked)
    assert sr >= 0.9, table
    assert spl >= 0.6, table
