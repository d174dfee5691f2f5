"""One seed gives the same bytes; another seed another set; scenario k does not depend on n."""

from __future__ import annotations

from pathlib import Path

from testbench.cli import main
from testbench.generate import GenerateOptions, generate_scenario, generate_set


def _files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.glob("*.yaml"))}


def test_two_runs_of_the_command_with_one_seed_write_identical_files(tmp_path: Path) -> None:
    for out in ("a", "b"):
        assert main(["generate", str(tmp_path / out), "--n", "3", "--seed", "42"]) == 0
    a, b = _files(tmp_path / "a"), _files(tmp_path / "b")
    assert list(a) == ["gen_s42_0000.yaml", "gen_s42_0001.yaml", "gen_s42_0002.yaml"]
    assert a == b


def test_another_seed_gives_other_scenarios() -> None:
    options = GenerateOptions()
    one = {generate_scenario(42, i, options).text for i in range(2)}
    other = {generate_scenario(43, i, options).text for i in range(2)}
    assert not one & other
    bodies_one = {t.split("format:", 1)[1] for t in one}
    bodies_other = {t.split("format:", 1)[1] for t in other}
    assert not bodies_one & bodies_other


def test_scenario_k_is_the_same_in_a_larger_set(tmp_path: Path) -> None:
    small = generate_set(tmp_path / "small", 2, 9, GenerateOptions())
    large = generate_set(tmp_path / "large", 3, 9, GenerateOptions())
    assert [p.read_bytes() for p in small] == [p.read_bytes() for p in large[:2]]


def test_options_change_the_scenarios_and_are_in_the_header() -> None:
    a = generate_scenario(42, 0, GenerateOptions(style="stepwise"))
    b = generate_scenario(42, 0, GenerateOptions(style="goal", rooms_min=3, rooms_max=3))
    assert a.text != b.text
    assert "style stepwise" in a.text.splitlines()[1]
    assert "rooms 3-3, style goal" in b.text.splitlines()[1]
