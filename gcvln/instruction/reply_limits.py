"""Caps on untrusted JSON (an LLM server's answer): nesting depth, number length, graph size.

loads_bounded() parses without recursion errors or giant integers; check_graph_limits()
rejects stage objects too large to be an instruction's graph before they are validated.
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping
from typing import Any

from gcvln.errors import InstructionError

MAX_JSON_DEPTH = 32  # a stage graph is 4 deep, a chat completion envelope about 6
MAX_NUMBER_CHARS = 32  # longest number literal accepted ("1e400" parses, to inf, and is refused)
MAX_STAGES = 32
MAX_NODES_PER_STAGE = 32
MAX_STRING_CHARS = 200  # longest key or string value in a stage graph
MAX_KEY_CHARS = 40  # "stage 12", "waypoint position", ...

_STRUCTURAL = re.compile(r'[\[\]{}"\\]')


class JsonLimitError(ValueError):
    """JSON that is too deep or holds a number literal too long to be a real answer."""


def loads_bounded(text: str, max_depth: int = MAX_JSON_DEPTH) -> Any:
    """json.loads with a nesting cap and short numbers only; JsonLimitError or
    json.JSONDecodeError (both ValueError) otherwise. NaN and Infinity are refused."""
    depth = max_nesting_depth(text, stop_above=max_depth)
    if depth > max_depth:
        raise JsonLimitError(f"JSON nested deeper than {max_depth} levels")
    return json.loads(
        text, parse_int=_parse_int, parse_float=_parse_float, parse_constant=_refuse_constant
    )


def max_nesting_depth(text: str, stop_above: int) -> int:
    """Deepest [ / { nesting outside JSON strings; one linear scan, stopping once past
    stop_above."""
    depth = deepest = 0
    in_string = False
    escaped_at = -1
    for match in _STRUCTURAL.finditer(text):
        index = match.start()
        if index == escaped_at:
            continue
        char = match.group()
        if in_string:
            if char == "\\":
                escaped_at = index + 1
            elif char == '"':
                in_string = False
            continue
        if char == '"':
            in_string = True
        elif char in "[{":
            depth += 1
            if depth > deepest:
                deepest = depth
                if deepest > stop_above:
                    break
        elif char in "]}" and depth > 0:
            depth -= 1
    return deepest


def _parse_int(literal: str) -> int:
    if len(literal) > MAX_NUMBER_CHARS:
        raise JsonLimitError(f"a number of {len(literal)} digits (limit {MAX_NUMBER_CHARS})")
    return int(literal)


def _parse_float(literal: str) -> float:
    if len(literal) > MAX_NUMBER_CHARS:
        raise JsonLimitError(f"a number of {len(literal)} characters (limit {MAX_NUMBER_CHARS})")
    return float(literal)


def _refuse_constant(literal: str) -> Any:
    raise JsonLimitError(f"{literal} is not a number JSON allows")


def check_graph_limits(data: Mapping[str, Any]) -> None:
    """InstructionError when a stage object has too many stages or nodes, or long strings.

    Only sizes are checked here (before validation, so its messages stay short);
    InstructionGraph.from_json checks the schema."""
    if len(data) > MAX_STAGES:
        raise InstructionError(f"the reply has {len(data)} stages (limit {MAX_STAGES})")
    for key, stage in data.items():
        _check_key(key, "a stage key")
        if not isinstance(stage, Mapping):
            continue
        for field_name, value in stage.items():
            _check_key(field_name, f"a key of {key}")
            if isinstance(value, list) and len(value) > MAX_NODES_PER_STAGE:
                raise InstructionError(
                    f"{key}: {len(value)} connected nodes (limit {MAX_NODES_PER_STAGE})"
                )
            _check_strings(value, f"{key}.{field_name}")


def _check_key(key: object, what: str) -> None:
    if isinstance(key, str) and len(key) > MAX_KEY_CHARS:
        raise InstructionError(
            f"{what} is {len(key)} characters long (limit {MAX_KEY_CHARS}): {key[:20]!r}..."
        )


def _check_strings(value: Any, where: str) -> None:
    """Every string inside value (keys too) at most MAX_STRING_CHARS; depth is already capped."""
    if isinstance(value, str):
        if len(value) > MAX_STRING_CHARS:
            raise InstructionError(
                f"{where}: a string of {len(value)} characters (limit {MAX_STRING_CHARS})"
            )
    elif isinstance(value, Mapping):
        for key, item in value.items():
            _check_key(key, f"a key in {where}")
            _check_strings(item, where)
    elif isinstance(value, list):
        if len(value) > MAX_NODES_PER_STAGE:
            raise InstructionError(f"{where}: a list of {len(value)} items")
        for item in value:
            _check_strings(item, where)
