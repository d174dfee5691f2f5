"""The scenario reader: the library reads as yaml.safe_load reads it, and hostile text (control
characters, bad bytes, alias bombs, recursion, deep nesting, odd keys and tags, huge integers)
is refused at its line, quickly, with libyaml's parser and with the pure-Python one."""

from __future__ import annotations

import time
from pathlib import Path

import pytest
import yaml

from testbench.scenario import source
from testbench.scenario.overrides import OverrideError, parse_override
from testbench.scenario.source import (
    MAX_FILE_BYTES,
    SourceReadError,
    YamlSyntaxError,
    make_loader,
    parse_yaml,
    read_source_text,
)
from tests.conftest import SCENARIOS_DIR

LOADERS = {"libyaml": getattr(yaml, "CSafeLoader", None), "python": yaml.SafeLoader}


@pytest.fixture(params=sorted(LOADERS))
def loader(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> str:
    base = LOADERS[request.param]
    if base is None:
        pytest.skip("PyYAML was built without libyaml")
    monkeypatch.setattr(source, "_Loader", make_loader(base))
    return str(request.param)


def laughs(levels: int, width: int) -> str:
    lines = ["a0: &a0 [" + ", ".join(["lol"] * width) + "]"]
    for k in range(1, levels):
        lines.append(f"a{k}: &a{k} [" + ", ".join([f"*a{k - 1}"] * width) + "]")
    return "\n".join(lines) + "\n"


# text -> (line, message pattern)
REFUSED: dict[str, tuple[str, int, str]] = {
    "bell": ("name: a\ninstruction: go\x07\n", 2, r"U\+0007 at column 16 is not allowed"),
    "nul": ("\x00name: a\n", 1, r"U\+0000 at column 1"),
    "escape_after_crlf": ("a: 1\r\nb: 2\r\n\x1b\r\n", 3, r"U\+001B"),
    "noncharacter": ("a: \ufffe\n", 1, r"U\+FFFE"),
    "recursive_list": ("x: 1\nname: &a [*a]\n", 2, r"alias \*a is used inside &a itself"),
    "recursive_map": ("a: &m\n  b: *m\n", 2, r"alias \*m is used inside &m itself"),
    "deep_flow": ("a: " + "[" * 500 + "]" * 500 + "\n", 1, r"nested more than 20 levels"),
    "deep_block": ("".join("  " * i + "k:\n" for i in range(200)), 20, r"nested more than 20"),
    "deep_through_aliases": (
        "a0: &a0 [x]\n" + "".join(f"a{k}: &a{k} [*a{k - 1}]\n" for k in range(1, 30)),
        19,  # a18 holds 19 lists, the root mapping makes 20, the scalar inside 21
        r"nested more than 20 levels",
    ),
    "billion_laughs": (laughs(9, 9), 6, r"more than 100000 values"),  # a5: 9^6 values
    "many_aliases": ("a: &a 1\nb: [" + ", ".join(["*a"] * 1001) + "]\n", 2, r"more than 1000"),
    "set_as_key": ("? !!set {a: null}\n: 1\n", 1, r"tag !!set on a mapping is not supported"),
    "list_as_key": ("[a, b]: 1\n", 1, r"a key must be a plain word"),
    "tagged_set_key": ("format: x\n!!set name: x\n", 2, r"not a tagged value"),
    "omap": ("x: 1\nfaults: !!omap [{a: 1}]\n", 2, r"tag !!omap on a list"),
    "python_tag": ("a: !!python/object:os.system x\n", 1, r"could not determine a constructor"),
    "bad_timestamp_tag": ("a: !!timestamp soon\n", 1, r"cannot read the value 'soon'"),
    "bad_date": ("a: 2001-13-45\n", 1, r"cannot read the value '2001-13-45'"),
    "huge_integer": ("seed: " + "9" * 5000 + "\n", 1, r"integer of 5000 characters"),
    "two_documents": ("a: 1\n---\nb: 2\n", 2, r"a single document"),
    "undefined_alias": ("a: 1\nb: *nope\n", 2, r"undefined alias 'nope'"),
    "anchor_twice": ("a: &x 1\nb: &x 2\n", 2, r"anchor &x is given twice \(first on line 1\)"),
    "syntax": ("a: [1, 2\nb: 3\n", 2, r"YAML syntax error"),
}


@pytest.mark.parametrize("name", sorted(REFUSED))
def test_hostile_text_is_refused_at_its_line(name: str, loader: str) -> None:
    text, line, pattern = REFUSED[name]
    start = time.perf_counter()
    with pytest.raises(YamlSyntaxError, match=pattern) as err:
        parse_yaml(text)
    assert err.value.line == line
    assert time.perf_counter() - start < 1.0


@pytest.mark.parametrize("path", sorted(SCENARIOS_DIR.glob("*.yaml")), ids=lambda p: p.stem)
def test_library_reads_as_safe_load_reads_it(path: Path, loader: str) -> None:
    text = path.read_text(encoding="utf-8")
    assert parse_yaml(text).data == yaml.safe_load(text)


def test_numbers_with_an_exponent_and_no_dot_are_numbers(loader: str) -> None:
    text = "a: 1e308\nb: 1e3\nc: -2E-4\nd: 1.5e3\ne: 1e999\nf: 1_000\ng: 1e3x\nh: '1e3'\n"
    data = parse_yaml(text).data
    assert data == {
        "a": 1e308,
        "b": 1000.0,
        "c": -0.0002,
        "d": 1500.0,
        "e": float("inf"),
        "f": 1000,
        "g": "1e3x",
        "h": "1e3",
    }


def test_merges_override_silently_but_own_duplicates_are_reported(loader: str) -> None:
    text = "base: &b {x: 1, y: 2}\nm: {<<: *b, y: 3}\nn: *b\no:\n  <<: *b\n  x: 4\n  x: 5\n"
    parsed = parse_yaml(text)
    assert parsed.data["m"] == {"x": 1, "y": 3} and parsed.data["n"] == {"x": 1, "y": 2}
    assert [(i.line, i.message) for i in parsed.duplicates] == [
        (7, "duplicate key 'x' (first given on line 6)")
    ]


def test_lines_of_keys_and_items() -> None:
    parsed = parse_yaml("a:\n  b: [1,\n     2]\nc:\n  - x\n  - y: 1\n")
    assert parsed.lines[("a", "b")] == 2 and parsed.lines[("a", "b", 1)] == 3
    assert parsed.lines[("c", 1)] == 6 and parsed.lines[("c", 1, "y")] == 6


def test_an_undecodable_byte_is_reported_at_its_line_and_column(tmp_path: Path) -> None:
    path = tmp_path / "latin1.yaml"
    path.write_bytes("name: a\ndescription: caf\xe9\n".encode("latin-1"))
    with pytest.raises(SourceReadError) as err:
        read_source_text(path)
    assert err.value.line == 2
    assert err.value.message == (
        "cannot read: byte 0xe9 at column 17 is not UTF-8 text (save the file as UTF-8)"
    )


def test_files_over_the_size_cap_are_not_read(tmp_path: Path) -> None:
    path = tmp_path / "big.yaml"
    path.write_bytes(b"#" * (MAX_FILE_BYTES + 1))
    with pytest.raises(SourceReadError, match=r"larger than 1 MiB"):
        read_source_text(path)
    path.write_bytes(b"#" * MAX_FILE_BYTES)
    assert len(read_source_text(path)) == MAX_FILE_BYTES
    start = time.perf_counter()
    with pytest.raises(SourceReadError, match=r"larger than 1 MiB"):
        read_source_text("/dev/zero")  # endless: only the cap is read
    assert time.perf_counter() - start < 1.0
    with pytest.raises(YamlSyntaxError, match=r"larger than 1 MiB"):
        parse_yaml("#" * (MAX_FILE_BYTES + 1))


def test_unreadable_paths_are_reported() -> None:
    with pytest.raises(SourceReadError, match=r"cannot read: No such file or directory"):
        read_source_text("/nonexistent/scenario.yaml")
    with pytest.raises(SourceReadError, match=r"cannot read: Is a directory"):
        read_source_text(SCENARIOS_DIR)


def test_set_values_use_the_same_reader() -> None:
    assert parse_override("limits.time_s=1e2").value == 100.0
    with pytest.raises(OverrideError, match=r"--set description=&a \[\*a\]: .*recursive"):
        parse_override("description=&a [*a]")
    with pytest.raises(OverrideError, match=r"not valid YAML .*integer of 400 characters"):
        parse_override("seed=" + "9" * 400)
