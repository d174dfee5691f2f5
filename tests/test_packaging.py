"""Packaging facts a fresh set-up depends on: metadata the build backend takes without warning."""

from __future__ import annotations

from pathlib import Path

import tomllib

ROOT = Path(__file__).resolve().parents[1]


def test_license_is_an_spdx_expression_not_a_deprecated_table() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["license"] == "MIT"


def test_setup_says_what_it_installs_before_each_quiet_step() -> None:
    lines = (ROOT / "scripts" / "setup.sh").read_text().splitlines()
    installs = [i for i, line in enumerate(lines) if "pip install -q" in line]
    assert installs
    for i in installs:
        before = [line for line in lines[max(0, i - 3) : i] if line.startswith("echo ")]
        assert before, f"setup.sh line {i + 1} installs quietly with no message before it"
