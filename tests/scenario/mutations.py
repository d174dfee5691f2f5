"""Hostile scenario files, made deterministically (seeded) from the library's own files.

Every operation takes one library file and breaks it one way: bytes (control characters,
undecodable or random bytes, truncation, a file over the size cap), YAML (alias bombs,
recursive aliases, deep nesting, tags, set keys, duplicate keys and documents) or values
(deleted keys, swapped types, huge, tiny, negative and non-finite numbers, long strings,
coordinates far away, oversized worlds, objects outside the rooms, camera settings, faults and
agent parameters out of their domains). Each mutant says what `validate` must answer: "bad"
(exit 2), "ok" (exit 0) or "any" (either, but never anything else).
"""

from __future__ import annotations

import copy
import dataclasses
import math
import random
import re
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import yaml

from gcvln.config import AgentConfig

Expect = Literal["ok", "bad", "any"]
Data = dict[str, Any]
KeyPath = tuple[str | int, ...]


@dataclass(frozen=True)
class Mutant:
    """One mutated file: its name (source file, round, operation), bytes and expected answer."""

    name: str
    content: bytes
    expect: Expect


# An operation gets (rng, the file's text, its parsed data) and returns (text or bytes, expect).
Operation = Callable[[random.Random, str, Data], tuple[str | bytes, Expect]]


# ---------------------------------------------------------------------------------------------
# helpers


_Dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
_Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def _dump(data: Any) -> str:
    return yaml.dump(data, Dumper=_Dumper, sort_keys=False, allow_unicode=True, width=120)


def _paths(node: Any, prefix: KeyPath = ()) -> Iterator[tuple[KeyPath, Any]]:
    """Every (path, value) below the root, containers and leaves alike."""
    items = node.items() if isinstance(node, dict) else enumerate(node)
    for key, value in items:
        path = (*prefix, key)
        yield path, value
        if isinstance(value, dict | list) and value:
            yield from _paths(value, path)


def _set(data: Any, path: KeyPath, value: Any) -> None:
    node = data
    for part in path[:-1]:
        node = node[part]
    node[path[-1]] = value


def _delete(data: Any, path: KeyPath) -> None:
    node = data
    for part in path[:-1]:
        node = node[part]
    del node[path[-1]]


def _insert_at(rng: random.Random, text: str, piece: str) -> str:
    at = rng.randrange(len(text) + 1)
    return text[:at] + piece + text[at:]


def _numbers(data: Data) -> list[KeyPath]:
    return [p for p, v in _paths(data) if isinstance(v, int | float) and not isinstance(v, bool)]


_NUMBER_TOKEN = re.compile(r"(?<![\w.\-])-?\d+(?:\.\d+)?(?![\w.])")
_KEY_LINE = re.compile(r"^\s*(?:- )?\{?[A-Za-z_]+:", re.MULTILINE)


# ---------------------------------------------------------------------------------------------
# bytes and text


def control_character(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    return _insert_at(rng, text, rng.choice("\x00\x07\x1b\x7f\x08\x0c\x9b\ufffe")), "bad"


def undecodable_bytes(rng: random.Random, text: str, data: Data) -> tuple[bytes, Expect]:
    raw = text.encode("utf-8")
    at = rng.randrange(len(raw) + 1)
    bad = rng.choice([b"\xff", b"\xc3\x28", b"\xe2\x82", b"\xfe\xff", b"\x80abc"])
    return raw[:at] + bad + raw[at:], "bad"


def random_bytes(rng: random.Random, text: str, data: Data) -> tuple[bytes, Expect]:
    raw = text.encode("utf-8")
    at = rng.randrange(len(raw) + 1)
    return raw[:at] + rng.randbytes(rng.randint(1, 64)) + raw[at:], "any"


def binary_garbage(rng: random.Random, text: str, data: Data) -> tuple[bytes, Expect]:
    return b"\x89PNG\r\n\x1a\n\xff" + rng.randbytes(rng.randint(16, 2048)), "bad"


def random_unicode(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    pool = "é€中文🙂\u200b\u202e\u00a0\u2028\u0085\ud7ff\ue000\U0010fffd:{}[]&*!|>'\"#%@`,?-"
    piece = "".join(rng.choice(pool) for _ in range(rng.randint(1, 12)))
    return _insert_at(rng, text, piece), "any"


def truncate(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    return text[: rng.randrange(len(text))], "any"


def delete_line(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    lines = text.splitlines(keepends=True)
    del lines[rng.randrange(len(lines))]
    return "".join(lines), "any"


def duplicate_line(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    lines = text.splitlines(keepends=True)
    i = rng.randrange(len(lines))
    lines.insert(i, lines[i])
    return "".join(lines), "any"


def shift_indent(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    lines = text.splitlines(keepends=True)
    i = rng.randrange(len(lines))
    lines[i] = " " * rng.randint(1, 3) + lines[i] if rng.random() < 0.5 else lines[i].lstrip()
    return "".join(lines), "any"


def crlf_and_bom(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    """Windows line ends, a byte-order mark, or both: the same scenario."""
    kind = rng.choice(["crlf", "bom", "both"])
    out = text.replace("\n", "\r\n") if kind != "bom" else text
    return ("\ufeff" + out if kind != "crlf" else out), "ok"


def oversized(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    return text + "# " + "x" * (1024 * 1024 + rng.randint(1, 4096)) + "\n", "bad"


def _in_comment(text: str, at: int) -> bool:
    """Whether position `at` lies after a `#` on its line (a YAML comment, in these files)."""
    line_start = text.rfind("\n", 0, at) + 1
    return "#" in text[line_start:at]


def huge_integer_text(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    numbers = [m for m in _NUMBER_TOKEN.finditer(text) if not _in_comment(text, m.start())]
    m = rng.choice(numbers)
    digits = "9" * rng.choice([400, 5000, 20000])
    return text[: m.start()] + digits + text[m.end() :], "bad"


def exponent_numbers(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    """YAML 1.2 numbers: `limits` written with exponents and no dot are numbers, not text."""
    out = {k: v for k, v in data.items() if k != "limits"}
    return _dump(out) + "limits: {time_s: 1.2e2, distance_m: 1e2}\n", "ok"


def empty_or_not_a_mapping(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    return rng.choice(["", "\n\n", "# nothing\n", "---\n", "[1, 2, 3]\n", "just text\n"]), "bad"


# ---------------------------------------------------------------------------------------------
# YAML structure


def billion_laughs(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    levels, width = rng.choice([(9, 9), (6, 12), (20, 2)])
    lines = ["l0: &l0 [" + ", ".join(["lol"] * width) + "]"]
    for k in range(1, levels):
        lines.append(f"l{k}: &l{k} [" + ", ".join([f"*l{k - 1}"] * width) + "]")
    return text + "\n".join(lines) + "\n", "bad"


def recursive_alias(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    piece = rng.choice(["name: &a [*a]", "extra: &a {b: *a}", "goal: &g {at: *g}"])
    return text + piece + "\n", "bad"


def deep_nesting(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    depth = rng.choice([30, 500, 5000])
    if rng.random() < 0.5:
        piece = "description: " + "[" * depth + "]" * depth + "\n"
    else:
        piece = "".join("  " * i + f"k{i}:\n" for i in range(depth if depth < 1000 else 300))
    return text + piece, "bad"


def set_or_list_key(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    piece = rng.choice(["? !!set {a: null}\n: 1\n", "? [a, b]\n: 1\n", "{x: 1}: 2\n"])
    return text + piece, "bad"


def tagged_value(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    tag = rng.choice(
        ["!!set", "!!omap", "!!binary", "!!python/object:os.system", "!custom", "!!timestamp"]
    )
    targets = [m.end() for m in re.finditer(r":\s", text)]
    at = rng.choice(targets)
    return text[:at] + tag + " " + text[at:], "any"


def duplicate_key(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    key = rng.choice([k for k in data if not isinstance(data[k], dict | list)])
    return text + f"{key}: {yaml.safe_dump(data[key]).splitlines()[0]}\n", "bad"


def second_document(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    return text + "---\nname: another\n", "bad"


def merge_key(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    """The goal written with an anchor and a `<<` merge whose `at` its own `at` overrides:
    the same data, so the same answer (and no duplicate-key error)."""
    out = {k: v for k, v in data.items() if k != "goal"}
    goal = data["goal"]
    at = yaml.safe_dump(goal["at"], default_flow_style=True).strip()
    rest = "".join(f", {k}: {v}" for k, v in goal.items() if k != "at")
    return _dump(out) + f"goal: &goal {{<<: {{at: [0, 0]{rest}}}, at: {at}}}\n", "ok"


def alias_to_unknown_key(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    """An anchor read again through an alias under a key the format does not know."""
    out = text.replace("\nrobot:", "\nrobot: &robot", 1)
    return out + "copy_of_robot: *robot\n", "bad"


def format_version(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    out = dict(data)
    out["format"] = rng.choice(["testbench/v2", "testbench/v0", 1, None, ["testbench/v1"]])
    return _dump(out), "bad"


# ---------------------------------------------------------------------------------------------
# values


_SWAPS: list[Any] = [[], {}, "text", True, None, 0, -1, 1.5, [1, 2], {"a": 1}, [[1]], ""]


def delete_key(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    out = copy.deepcopy(data)
    _delete(out, rng.choice([p for p, _ in _paths(out) if isinstance(p[-1], str)]))
    return _dump(out), "any"


def swap_type(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    out = copy.deepcopy(data)
    _set(out, rng.choice([p for p, _ in _paths(out)]), copy.deepcopy(rng.choice(_SWAPS)))
    return _dump(out), "any"


def extreme_number(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    out = copy.deepcopy(data)
    value = rng.choice(
        [1e12, -1e12, 1e300, -1e300, 0, -0.0, -5, 1e-300, 10**20, float("nan"), float("inf")]
    )
    _set(out, rng.choice(_numbers(out)), value)
    finite = isinstance(value, int) or math.isfinite(value)
    return _dump(out), "any" if finite else "bad"


def unknown_key(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    out = copy.deepcopy(data)
    mappings = [()] + [p for p, v in _paths(out) if isinstance(v, dict)]
    where = rng.choice(mappings)
    node: Any = out
    for part in where:
        node = node[part]
    node[rng.choice(["colour", "radiuss", "zz_unknown", "Name", "x-y"])] = 1
    return _dump(out), "bad"


def long_string(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    out = copy.deepcopy(data)
    key, n = rng.choice(
        [("name", 101), ("name", 300), ("instruction", 2001), ("instruction", 100_000)]
    )
    out[key] = "a" * n if key == "name" else ("go " * n)[: n - 1] + "."
    return _dump(out), "bad"


def long_description(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    out = copy.deepcopy(data)
    out["description"] = "x" * rng.choice([300, 5000, 200_000])
    return _dump(out), "ok"


def far_coordinates(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    out = copy.deepcopy(data)
    world = out["world"]
    point = rng.choice([[1.0e12, 2], [2, -1.0e12], [1.0e6, 4], [1001, 0], [4, 2.0e6]])
    choices: list[KeyPath] = [("world", "rooms", i, "max") for i in range(len(world["rooms"]))]
    choices += [("world", "objects", i, "at") for i in range(len(world.get("objects", [])))]
    choices += [("world", "walls", i, "to") for i in range(len(world.get("walls", [])))]
    choices += [("robot", "start", "at"), ("goal", "at")]
    _set(out, rng.choice(choices), point)
    return _dump(out), "bad"


def oversized_world(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    out = copy.deepcopy(data)
    room = out["world"]["rooms"][0]
    x0, y0 = room["min"]
    dx, dy = rng.choice([(150, 150), (200, 200), (999, 4), (600, 2)])
    room["max"] = [x0 + dx, y0 + dy]
    return _dump(out), "bad"


def object_outside(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    out = copy.deepcopy(data)
    world = out["world"]
    if not world.get("objects") or not world.get("rooms"):
        return _dump(out), "ok"
    far_x = max(r["max"][0] for r in world["rooms"]) + rng.uniform(1, 50)
    rng.choice(world["objects"])["at"] = [far_x, world["rooms"][0]["min"][1]]
    return _dump(out), "bad"


def bad_camera(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    out = copy.deepcopy(data)
    key, value = rng.choice(
        [
            ("rate_hz", 7),
            ("rate_hz", 1e9),
            ("rate_hz", 1e-9),
            ("rate_hz", 0),
            ("width", 20000),
            ("width", 0),
            ("height", 12500),
            ("height", -1),
            ("width", 2),
        ]
    )
    out.setdefault("sensors", {}).setdefault("camera", {})[key] = value
    return _dump(out), "bad"


def bad_fault(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    out = copy.deepcopy(data)
    fault = rng.choice(
        [
            {"type": "detector_false_positive", "rate_per_frame": 1e9, "label": "chair"},
            {"type": "depth_noise", "sigma_at_2m": 1e300},
            {"type": "odometry_drift", "per_m": 1e300},
            {"type": "command_latency", "latency_s": 1e12},
            {"type": "push", "force": [1e300, 0, 0]},
            {"type": "camera_dropout", "probability": float("nan")},
            {"type": "depth_noise", "sigma_at_2m": -1},
        ]
    )
    out.setdefault("faults", []).append(fault)
    return _dump(out), "bad"


def agent_parameter(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    out = copy.deepcopy(data)
    fields = {f.name: f.type for f in dataclasses.fields(AgentConfig)}
    name = rng.choice(sorted(fields))
    value = rng.choice([[1], {"a": 1}, -5, float("nan"), float("inf"), "text", 1e12, True, None])
    out.setdefault("agent", {}).setdefault("params", {})[name] = value
    return _dump(out), "any"


def bad_pose_or_limits(rng: random.Random, text: str, data: Data) -> tuple[str, Expect]:
    out = copy.deepcopy(data)
    key, value = rng.choice(
        [
            (("sensors", "pose", "drift_per_m"), 1e300),
            (("limits", "time_s"), 1e300),
            (("limits", "distance_m"), 1e12),
            (("world", "wall_height"), 1e30),
        ]
    )
    node = out
    for part in key[:-1]:
        node = node.setdefault(part, {})
    node[key[-1]] = value
    return _dump(out), "bad"


OPERATIONS: dict[str, Operation] = {
    f.__name__: f  # type: ignore[misc]
    for f in (
        control_character,
        undecodable_bytes,
        random_bytes,
        binary_garbage,
        random_unicode,
        truncate,
        delete_line,
        duplicate_line,
        shift_indent,
        crlf_and_bom,
        huge_integer_text,
        exponent_numbers,
        empty_or_not_a_mapping,
        billion_laughs,
        recursive_alias,
        deep_nesting,
        set_or_list_key,
        tagged_value,
        duplicate_key,
        second_document,
        merge_key,
        alias_to_unknown_key,
        format_version,
        delete_key,
        swap_type,
        extreme_number,
        unknown_key,
        long_string,
        long_description,
        far_coordinates,
        oversized_world,
        object_outside,
        bad_camera,
        bad_fault,
        agent_parameter,
        bad_pose_or_limits,
    )
}


def generate(library: Sequence[Path], at_least: int = 500, seed: int = 20240601) -> list[Mutant]:
    """At least `at_least` mutants, the same for the same files and seed.

    Each file gets an equal share of the operations, taken in turn (file k starts where file
    k - 1 stopped), so every operation meets many files; the oversized file is made once.
    """
    parsed = [(p.stem, p.read_text(encoding="utf-8")) for p in sorted(library)]
    rng = random.Random(seed)
    operations = list(OPERATIONS.items())
    share = max(1, -(-(at_least - 1) // len(parsed)))  # ceil((at_least - 1) / files)
    stem, text = parsed[0]
    out = [Mutant(f"{stem}-oversized", _bytes(oversized(rng, text, {})[0]), "bad")]
    for k, (stem, text) in enumerate(parsed):
        for j in range(share):
            name, op = operations[(k * share + j) % len(operations)]
            content, expect = op(rng, text, yaml.load(text, Loader=_Loader))
            out.append(Mutant(f"{stem}-{j:02d}-{name}", _bytes(content), expect))
    return out


def _bytes(content: str | bytes) -> bytes:
    return content if isinstance(content, bytes) else content.encode("utf-8")
