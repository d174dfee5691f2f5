"""A run's folder as a tar and back: bytes intact, nothing written outside the target."""

from __future__ import annotations

import io
import json
import tarfile
from pathlib import Path

import pytest

from testbench.errors import BadInputError
from testbench.runner.suite.folder_transfer import pack_folder, relabel_result, unpack_folder


def test_round_trip_keeps_every_file_and_byte(tmp_path: Path) -> None:
    src = tmp_path / "src"
    (src / "sub").mkdir(parents=True)
    blob = bytes(range(256)) * 1000
    (src / "run.mcap").write_bytes(blob)
    (src / "sub" / "note.txt").write_text("hello")
    dst = tmp_path / "dst" / "hall-seed7"
    unpack_folder(pack_folder(src), dst)
    assert (dst / "run.mcap").read_bytes() == blob
    assert (dst / "sub" / "note.txt").read_text() == "hello"


def test_members_outside_the_folder_are_refused(tmp_path: Path) -> None:
    buffer = io.BytesIO()
    with tarfile.open(fileobj=buffer, mode="w") as tar:
        info = tarfile.TarInfo("../escaped.txt")
        info.size = 1
        tar.addfile(info, io.BytesIO(b"x"))
    with pytest.raises(BadInputError, match="escaped"):
        unpack_folder(buffer.getvalue(), tmp_path / "dst")
    assert not (tmp_path / "escaped.txt").exists()


def test_relabel_sets_out_dir_in_result_json(tmp_path: Path) -> None:
    (tmp_path / "result.json").write_text(json.dumps({"out_dir": "/tmp/x", "ne": 1.5}))
    relabel_result(tmp_path, "runs/suite/hall-seed7")
    text = (tmp_path / "result.json").read_text()
    assert json.loads(text) == {"out_dir": "runs/suite/hall-seed7", "ne": 1.5}
    assert text.endswith("\n") and text.startswith("{\n  ")
