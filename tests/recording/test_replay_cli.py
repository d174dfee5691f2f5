"""`testbench replay`: a table, result.json and topdown.png; bad input is exit 2 with one line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from testbench.cli import main
from tests.recording.synthetic import SyntheticEpisode


def test_replay_writes_result_and_picture(
    short_recording: tuple[Path, SyntheticEpisode],
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    out = tmp_path / "out"
    assert main(["replay", str(short_recording[0]), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "spl" in printed and "collisions" in printed and "topdown.png" in printed
    result = json.loads((out / "result.json").read_text())
    assert result["collisions"] == 2 and result["scenario"] == "synthetic_hall"
    assert (out / "topdown.png").stat().st_size > 20_000


@pytest.mark.parametrize("content", [None, b"", b"plain text, no MCAP magic"])
def test_bad_input_is_exit_2_with_one_line(
    content: bytes | None, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "run.mcap"
    if content is not None:
        path.write_bytes(content)
    assert main(["replay", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(path) in err
