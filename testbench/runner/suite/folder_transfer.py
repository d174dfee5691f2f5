"""A run's folder as bytes (a tar) and back: how a remote worker hands its artefacts over."""

from __future__ import annotations

import io
import json
import tarfile
from pathlib import Path

from testbench.errors import BadInputError


def pack_folder(folder: Path) -> bytes:
    """The folder's files as an uncompressed tar (run.mcap is compressed already)."""
    buffer = io.BytesIO()
    with tarfile.open(fileobj=buffer, mode="w") as tar:
        for path in sorted(folder.rglob("*")):
            if path.is_file():
                tar.add(path, arcname=path.relative_to(folder).as_posix(), recursive=False)
    return buffer.getvalue()


def unpack_folder(data: bytes, folder: Path) -> None:
    """Write the files of a pack_folder tar into `folder`; refuses members that would land
    outside it (absolute paths, `..`, links)."""
    folder.mkdir(parents=True, exist_ok=True)
    root = folder.resolve()
    with tarfile.open(fileobj=io.BytesIO(data), mode="r") as tar:
        for member in tar.getmembers():
            target = (root / member.name).resolve()
            if not member.isfile() or not target.is_relative_to(root):
                raise BadInputError(f"refusing the packed file {member.name!r}")
            source = tar.extractfile(member)
            if source is None:
                continue
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(source.read())


def relabel_result(folder: Path, out_dir: str) -> None:
    """Make result.json in `folder` name `out_dir` (where the driver puts the folder), written
    as Result.write writes it."""
    path = folder / "result.json"
    if not path.exists():
        return
    data = json.loads(path.read_text())
    data["out_dir"] = out_dir
    path.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")
