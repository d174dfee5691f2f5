"""The `testbench` entry point: usage errors name the subcommand, a closed pipe ends quietly."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from testbench.cli import EXIT_BROKEN_PIPE, main


def test_an_unknown_option_shows_the_subcommands_usage(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["run", "scenarios/hall.yaml", "--bogus"])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("usage: testbench run ")
    assert "testbench run: error: unrecognized arguments: --bogus" in err


def test_an_unknown_option_before_a_command_is_the_top_levels(
    capsys: pytest.CaptureFixture[str],
) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["--bogus"])
    assert stop.value.code == 2
    assert "testbench: error: unrecognized arguments: --bogus" in capsys.readouterr().err


def test_schema_into_a_pipe_closed_early_ends_without_a_traceback() -> None:
    read_end, write_end = os.pipe()
    os.close(read_end)  # the reader is gone before anything is written: `| head` that exited
    try:
        done = subprocess.run(
            [sys.executable, "-m", "testbench", "schema"],
            stdout=write_end,
            stderr=subprocess.PIPE,
            timeout=60,
            check=False,
        )
    finally:
        os.close(write_end)
    stderr = done.stderr.decode()
    assert done.returncode == EXIT_BROKEN_PIPE
    assert "Traceback" not in stderr
    assert "BrokenPipeError" not in stderr
