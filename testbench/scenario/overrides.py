"""`--set key=value` overrides: dotted paths into a scenario's raw document.

`agent.ablation=no_backtracking`, `agent.params.exclusion_radius_m=0.8`, `goal.radius=3`,
`faults.0.probability=0.2`. Values are parsed as YAML (so `3` is a number, `true` a boolean,
`[1, 2]` a list) by the reader of scenario files, with its bounds. Missing mappings on the way
are created; list indexes must exist.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from testbench.scenario.source import Path_, YamlSyntaxError, parse_yaml


class OverrideError(Exception):
    """A --set that cannot be applied; the message names it."""


@dataclass(frozen=True)
class Override:
    text: str
    path: Path_
    value: Any


def parse_override(text: str) -> Override:
    """'a.b.0.c=value' -> Override; OverrideError for a malformed one."""
    key, sep, raw = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise OverrideError(f"--set {text}: expected KEY=VALUE, e.g. goal.radius=3")
    parts = key.split(".")
    if any(not p for p in parts):
        raise OverrideError(f"--set {text}: '{key}' has an empty part")
    try:
        value = parse_yaml(raw).data if raw.strip() else None
    except YamlSyntaxError as exc:
        raise OverrideError(f"--set {text}: the value is not valid YAML ({exc.message})") from exc
    path: list[str | int] = [int(p) if p.isdigit() else p for p in parts]
    return Override(text, tuple(path), value)


def apply_overrides(data: Any, overrides: Sequence[Override]) -> Any:
    """A deep copy of `data` with every override applied in order."""
    out = copy.deepcopy(data) if data is not None else {}
    if not isinstance(out, dict):
        raise OverrideError("--set needs a scenario that is a mapping of keys")
    for ov in overrides:
        node: Any = out
        for depth, part in enumerate(ov.path):
            last = depth == len(ov.path) - 1
            where = ".".join(str(p) for p in ov.path[:depth]) or "the scenario"
            if isinstance(node, dict):
                key = str(part)
                if last:
                    node[key] = ov.value
                elif not isinstance(node.get(key), dict | list):
                    here = ".".join(map(str, ov.path[: depth + 1]))
                    if node.get(key) is not None:
                        raise OverrideError(
                            f"--set {ov.text}: '{here}' is a single value, it has no keys"
                        )
                    if isinstance(ov.path[depth + 1], int):
                        raise OverrideError(f"--set {ov.text}: '{here}' has no entries")
                    node[key] = {}
                if not last:
                    node = node[key]
            elif isinstance(node, list):
                if not isinstance(part, int):
                    raise OverrideError(f"--set {ov.text}: {where} is a list: use an index")
                if part >= len(node):
                    raise OverrideError(
                        f"--set {ov.text}: {where} has {len(node)} "
                        f"entr{'y' if len(node) == 1 else 'ies'} (indexes from 0)"
                    )
                if last:
                    node[part] = ov.value
                else:
                    node = node[part]
            else:
                raise OverrideError(f"--set {ov.text}: {where} is a single value, it has no keys")
    return out
