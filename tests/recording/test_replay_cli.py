"""`testbench replay`: a table, result.json and topdown.png; bad input is exit 2 with one line."""

from __future__ import annotations

import json
import shutil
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


def test_replay_without_out_writes_beside_the_run_and_keeps_its_files(
    short_recording: tuple[Path, SyntheticEpisode],
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    recording = run_dir / "run.mcap"
    shutil.copyfile(short_recording[0], recording)
    own_result, own_picture = b'{"the": "run\'s own"}\n', b"not a png"
    (run_dir / "result.json").write_bytes(own_result)
    (run_dir / "topdown.png").write_bytes(own_picture)
    assert main(["replay", str(recording)]) == 0
    assert str(run_dir / "replay" / "result.json") in capsys.readouterr().out
    assert (run_dir / "result.json").read_bytes() == own_result
    assert (run_dir / "topdown.png").read_bytes() == own_picture
    result = json.loads((run_dir / "replay" / "result.json").read_text())
    assert result["collisions"] == 2 and result["scenario"] == "synthetic_hall"
    assert (run_dir / "replay" / "topdown.png").stat().st_size > 20_000
    assert sorted(p.name for p in run_dir.iterdir()) == [
        "replay",
        "result.json",
        "run.mcap",
        "topdown.png",
    ]


def test_replay_help_names_the_default_folder(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_info:
        main(["replay", "--help"])
    assert exit_info.value.code == 0
    assert "replay/ in the recording's folder" in " ".join(capsys.readouterr().out.split())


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
