"""`testbench generate`: bad input is exit 2 with one line, the splits, progress for large sets."""

from __future__ import annotations

from pathlib import Path

import pytest

from testbench.cli import main
from testbench.cli.commands import generate as command
from testbench.generate import SPLITS


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--n", "0"], "--n 0: between 1 and"),
        (["--seed", "-3"], "--seed -3: a seed is an integer >= 0"),
        (["--rooms", "1-4"], "--rooms '1-4': MIN-MAX with 2 <= MIN <= MAX <= 8"),
        (["--rooms", "5-3"], "--rooms '5-3'"),
        (["--rooms", "two"], "expected MIN-MAX"),
        (["--detector-preset", "perfect"], "--detector-preset 'perfect': not a detector preset"),
    ],
)
def test_bad_options_are_exit_2_with_a_reason(
    args: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["generate", str(tmp_path / "out"), *args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err
    assert not (tmp_path / "out").exists()


def test_argparse_errors_are_exit_2(tmp_path: Path) -> None:
    for args in (["--style", "poetic"], ["--split", "val"], ["--split", "dev", "--seed", "1"]):
        with pytest.raises(SystemExit) as exc:
            main(["generate", str(tmp_path), *args])
        assert exc.value.code == 2


def test_a_file_in_the_way_is_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "blocker"
    blocker.write_text("x")
    assert main(["generate", str(blocker), "--n", "1"]) == 2
    assert "is not a folder" in capsys.readouterr().err


def test_a_split_is_its_seed_and_a_smaller_n_is_its_first_scenarios(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    assert SPLITS["dev"].seed == 1 and SPLITS["test"].seed == 1000
    assert SPLITS["dev"].n == SPLITS["test"].n == 200
    monkeypatch.setattr(command, "PROGRESS_FROM_N", 2)
    assert main(["generate", str(tmp_path / "dev"), "--split", "dev", "--n", "2"]) == 0
    captured = capsys.readouterr()
    assert "wrote 2 scenarios (seed 1)" in captured.out
    assert captured.err.strip().splitlines()[-1].startswith("[2/2] gen_s1_0001:")
    assert main(["generate", str(tmp_path / "seed"), "--seed", "1", "--n", "2"]) == 0
    for name in ("gen_s1_0000.yaml", "gen_s1_0001.yaml"):
        assert (tmp_path / "dev" / name).read_bytes() == (tmp_path / "seed" / name).read_bytes()


def test_a_detector_preset_is_written_into_every_file(tmp_path: Path) -> None:
    out = tmp_path / "out"
    argv = ["generate", str(out), "--n", "2", "--seed", "3", "--detector-preset", "typical"]
    assert main(argv) == 0
    for path in sorted(out.glob("*.yaml")):
        assert "sensors:\n  detector: {preset: typical}\n" in path.read_text()
