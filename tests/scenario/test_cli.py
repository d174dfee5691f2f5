"""`testbench validate` and `testbench schema` as a user runs them (subprocess)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from testbench.world.assets import default_catalogue
from tests.conftest import REPO_ROOT, SCENARIOS_DIR


def run_testbench(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "testbench", *args],
        capture_output=True,
        text=True,
        cwd=REPO_ROOT,
        timeout=120,
    )


def problem_lines(stderr: str, directory: Path) -> list[str]:
    """The lines naming our files (libraries imported by other commands may print banners)."""
    return [line for line in stderr.splitlines() if line.startswith(str(directory))]


def test_every_starter_scenario_validates() -> None:
    files = sorted(str(p) for p in SCENARIOS_DIR.glob("*.yaml"))
    assert len(files) >= 4
    out = run_testbench("validate", *files)
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines() == [f"{f}: ok" for f in files]
    assert ": warning: " not in out.stderr  # every front faces the room


def test_bad_files_exit_2_with_file_line_and_no_traceback(tmp_path: Path, valid_text: str) -> None:
    good = tmp_path / "good.yaml"
    good.write_text(valid_text)
    syntax = tmp_path / "syntax.yaml"
    syntax.write_text(valid_text.replace("  at: [16, 5.5]\n  radius", "  at: [16, 5.5]\n   radius"))
    unknown = tmp_path / "unknown.yaml"
    unknown.write_text(valid_text.replace("color: [0.6", "colour: [0.6"))
    walled = tmp_path / "walled.yaml"
    walled.write_text(
        valid_text.replace(
            "    - {name: lounge, min: [12, 0], max: [18, 8]}",
            "    - {name: lounge, min: [12, 0], max: [18, 8]}\n"
            "    - {name: closet, min: [18, 0], max: [21, 3]}",
        ).replace("  at: [16, 5.5]", "  at: [19.5, 1.5]")
    )
    out = run_testbench("validate", str(good), str(syntax), str(unknown), str(walled))
    assert out.returncode == 2
    assert "Traceback" not in out.stderr
    assert out.stdout.splitlines() == [f"{good}: ok"]
    errors = problem_lines(out.stderr, tmp_path)
    assert errors[0].startswith(f"{syntax}:24: YAML syntax error")
    assert errors[1] == (
        f"{unknown}:15: unknown key 'colour' in world.objects.2 (did you mean 'color'?)"
    )
    assert errors[2].startswith(f"{walled}:24: the goal [19.5, 1.5] is unreachable")


def test_bad_set_on_the_command_line(tmp_path: Path, valid_text: str) -> None:
    good = tmp_path / "good.yaml"
    good.write_text(valid_text)
    out = run_testbench("validate", str(good), "--set", "goal.radius=abc")
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert problem_lines(out.stderr, tmp_path) == [
        f"{good}: --set goal.radius=abc: goal.radius: expected a number, got 'abc'"
    ]


def test_schema_is_json_schema_of_the_format() -> None:
    out = run_testbench("schema")
    assert out.returncode == 0
    schema = json.loads(out.stdout)
    assert schema["$schema"].endswith("2020-12/schema")
    assert set(schema["required"]) == {"format", "name", "robot", "instruction", "goal"}
    assert schema["properties"]["format"]["const"] == "testbench/v1"
    defs = schema["$defs"]
    assert defs["WorldObject"]["properties"]["class"]["enum"] == list(default_catalogue().names)
    assert defs["Goal"]["properties"]["radius"]["default"] == 3.0
    assert defs["Wall"]["properties"]["from"]["description"]
    assert all(d.get("additionalProperties") is False for d in defs.values() if "properties" in d)
