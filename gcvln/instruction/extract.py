"""Finding the JSON object in an LLM reply: <think> blocks, code fences and prose around it."""

from __future__ import annotations

import json
import re
from typing import Any

from gcvln.errors import InstructionError

_THINK = re.compile(r"<think>.*?</think>", re.DOTALL | re.IGNORECASE)
_FENCE = re.compile(r"```(?:json|JSON)?\s*(.*?)```", re.DOTALL)
_WRAPPER_KEYS = ("stages", "graph", "result", "output", "instruction graph")


def extract_json(reply: str) -> dict[str, Any]:
    """The stage object of a reply; InstructionError with the reason when there is none."""
    if not isinstance(reply, str) or not reply.strip():
        raise InstructionError("the reply is empty")
    text = _THINK.sub("", reply)
    lowered = text.lower()
    if "</think>" in lowered:  # an opening tag lost in streaming: keep what follows the close
        text = text[lowered.rindex("</think>") + len("</think>") :]
    elif "<think>" in lowered:
        raise InstructionError("the reply ends inside its <think> block (no answer after it)")
    candidates = [m.group(1) for m in _FENCE.finditer(text)] + [text]
    last_error = "no JSON object found in the reply"
    for candidate in candidates:
        for obj_text in _balanced_objects(candidate):
            try:
                data = json.loads(obj_text)
            except json.JSONDecodeError as exc:
                last_error = f"invalid JSON ({exc.msg} at character {exc.pos})"
                continue
            if isinstance(data, dict):
                return _unwrap(data)
    raise InstructionError(last_error)


def _unwrap(data: dict[str, Any]) -> dict[str, Any]:
    """{"stages": {...}} and similar wrappers around the stage object."""
    if len(data) == 1:
        ((key, value),) = data.items()
        if str(key).strip().lower() in _WRAPPER_KEYS and isinstance(value, dict):
            return value
    return data


def _balanced_objects(text: str) -> list[str]:
    """Top-level {...} spans, braces inside JSON strings ignored; one linear scan."""
    spans: list[str] = []
    depth = 0
    start = -1
    in_string = False
    escaped = False
    for index, char in enumerate(text):
        if in_string:
            if escaped:
                escaped = False
            elif char == "\\":
                escaped = True
            elif char == '"':
                in_string = False
            continue
        if char == '"' and depth > 0:
            in_string = True
        elif char == "{":
            if depth == 0:
                start = index
            depth += 1
        elif char == "}" and depth > 0:
            depth -= 1
            if depth == 0:
                spans.append(text[start : index + 1])
    return spans
