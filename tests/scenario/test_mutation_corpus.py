"""Over 500 hostile mutations of the library's files through `testbench validate`: each gives
exit 0, or exit 2 with `FILE:LINE: message` lines; none a traceback, none over 10 s or 1 GB.

Most run in this process (the CLI's main with argv) for speed; a handful, the ones that used to
hang or eat memory, run as real subprocesses under a 1 GB address-space limit and a timeout.
"""

from __future__ import annotations

import contextlib
import io
import re
import resource
import shutil
import subprocess
import sys
import time
import traceback
from collections import Counter
from functools import cache
from pathlib import Path

from testbench.cli import main
from tests.conftest import REPO_ROOT, SCENARIOS_DIR
from tests.scenario.mutations import OPERATIONS, Mutant, generate

LIBRARY = sorted(SCENARIOS_DIR.glob("*.yaml"))
PER_FILE_LIMIT_S = 10.0
MEMORY_LIMIT_BYTES = 1024**3
# A problem of the file names the line; only an unreadable file (over the size cap) has none.
NO_LINE_ALLOWED = re.compile(r": cannot read: the file is larger than")


@cache
def corpus() -> tuple[Mutant, ...]:
    return tuple(generate(LIBRARY, at_least=500))


def validate_in_process(path: Path) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(["validate", str(path)])
    return code, out.getvalue(), err.getvalue()


def shape_problems(path: Path, code: int, stdout: str, stderr: str) -> list[str]:
    """What is wrong with validate's answer for `path` (empty when it is well formed)."""
    if code == 0:
        return [] if stdout == f"{path}: ok\n" else [f"exit 0 but stdout {stdout!r}"]
    if code != 2:
        return [f"exit {code}: {stderr[-500:]!r}"]
    lines = stderr.splitlines()
    if not lines or "Traceback" in stderr:
        return [f"exit 2 without a message or with a traceback: {stderr[-500:]!r}"]
    line_mark = re.compile(re.escape(str(path)) + r":\d+: \S")
    return [
        f"not FILE:LINE: message: {line!r}"
        for line in lines
        if not line_mark.match(line) and not NO_LINE_ALLOWED.search(line)
    ]


def test_corpus_is_large_deterministic_and_covers_every_kind() -> None:
    mutants = corpus()
    assert len(mutants) >= 500
    again = generate(LIBRARY, at_least=500)
    assert [(m.name, m.content) for m in again] == [(m.name, m.content) for m in mutants]
    made_by = Counter(m.name.rsplit("-", 1)[1] for m in mutants)
    assert set(made_by) == {*OPERATIONS, "oversized"}
    assert min(made_by[name] for name in OPERATIONS) >= 10, made_by
    expects = Counter(m.expect for m in mutants)
    assert expects["bad"] >= 200 and expects["ok"] >= 30 and expects["any"] >= 100, expects


def test_every_mutant_validates_or_fails_with_file_line(tmp_path: Path) -> None:
    rss_before_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    failures: list[str] = []
    codes: Counter[int] = Counter()
    slowest = (0.0, "")
    # files the library refers to by relative path (world.map) stand beside the mutants too
    for folder in (p for p in SCENARIOS_DIR.iterdir() if p.is_dir()):
        shutil.copytree(folder, tmp_path / folder.name)
    for mutant in corpus():
        path = tmp_path / f"{mutant.name}.yaml"
        path.write_bytes(mutant.content)
        start = time.perf_counter()
        try:
            code, stdout, stderr = validate_in_process(path)
        except BaseException:  # a traceback is exactly what this test is for
            failures.append(f"{mutant.name}: raised\n{traceback.format_exc()}")
            continue
        elapsed_s = time.perf_counter() - start
        slowest = max(slowest, (elapsed_s, mutant.name))
        codes[code] += 1
        problems = shape_problems(path, code, stdout, stderr)
        if elapsed_s > PER_FILE_LIMIT_S:
            problems.append(f"took {elapsed_s:.1f} s")
        if mutant.expect == "bad" and code != 2:
            problems.append(f"expected exit 2, got {code}")
        if mutant.expect == "ok" and code != 0:
            problems.append(f"expected exit 0, got {code}: {stderr[:300]!r}")
        failures += [f"{mutant.name}: {p}" for p in problems]
    assert not failures, f"{len(failures)} failures:\n" + "\n".join(failures[:20])
    assert codes[0] > 0 and codes[2] > 0, codes
    grown_mb = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - rss_before_kb) / 1024
    assert grown_mb < MEMORY_LIMIT_BYTES / 1024**2, f"peak RSS grew by {grown_mb:.0f} MB"
    assert slowest[0] < PER_FILE_LIMIT_S, slowest


def _limit_memory() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT_BYTES, MEMORY_LIMIT_BYTES))


# The cases that used to hang, grow without bound or crash, each in its own process.
HOSTILE = {
    "billion_laughs": "l0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n"
    + "".join(f"l{k}: &l{k} [" + ", ".join([f"*l{k - 1}"] * 9) + "]\n" for k in range(1, 9)),
    "recursive_alias": "name: &a [*a]\n",
    "deep_nesting": "description: " + "[" * 5000 + "]" * 5000 + "\n",
    "object_far_away": "world:\n  objects:\n    - {class: chair, at: [1.0e12, 2]}\n",
    "huge_room": "world:\n  rooms:\n    - {min: [0, 0], max: [1000, 1000]}\n",
    "room_200m": "world:\n  rooms:\n    - {min: [0, 0], max: [200, 200]}\n",
    "wall_2000km": "world:\n  walls:\n    - {from: [0, 0], to: [2.0e6, 0]}\n",
}


def _hostile_file(tmp_path: Path, name: str) -> Path:
    """hall.yaml with one part replaced (the world, or a key appended)."""
    text = (SCENARIOS_DIR / "hall.yaml").read_text(encoding="utf-8")
    piece = HOSTILE[name]
    if piece.startswith("world:"):
        head, _, rest = text.partition("\nworld:\n")
        tail = rest[rest.index("\nrobot:") :]
        text = head + "\n" + piece + tail
    else:
        text += piece
    path = tmp_path / f"{name}.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_hostile_files_in_a_subprocess_under_1_gb(tmp_path: Path) -> None:
    """One process validates them all under a 1 GB address-space limit, in seconds."""
    paths = [_hostile_file(tmp_path, name) for name in sorted(HOSTILE)]
    big = tmp_path / "big.yaml"
    big.write_bytes(b"# " + b"x" * (50 * 1024 * 1024) + b"\n")
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(bytes(range(256)) * 8)
    start = time.perf_counter()
    out = subprocess.run(
        [sys.executable, "-m", "testbench", "validate", *map(str, paths), str(big), str(binary)],
        capture_output=True,
        text=True,
        cwd=REPO_ROOT,
        timeout=60,
        preexec_fn=_limit_memory,
    )
    elapsed_s = time.perf_counter() - start
    assert out.returncode == 2, out.stderr[-2000:]
    assert "Traceback" not in out.stderr and out.stdout == ""
    for path in paths:
        mine = "".join(
            f"{line}\n" for line in out.stderr.splitlines() if line.startswith(f"{path}:")
        )
        assert mine, f"no message for {path.name}"
        assert shape_problems(path, 2, "", mine) == []
    assert f"{big}: cannot read: the file is larger than 1 MiB" in out.stderr.splitlines()
    assert (
        f"{binary}:2: cannot read: byte 0x80 at column 118 is not UTF-8 text (save the file as "
        "UTF-8)" in out.stderr.splitlines()
    )
    assert elapsed_s < PER_FILE_LIMIT_S, f"{len(paths) + 2} files took {elapsed_s:.1f} s"
