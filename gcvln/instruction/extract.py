"""Finding the JSON object in an LLM reply: <think> blocks, code fences and prose around it.

Every step is one linear scan (no backtracking pattern), so a hostile reply of any size
costs time proportional to its length.
"""

from __future__ import annotations

import json
import re
from typing import Any

from gcvln.errors import InstructionError
from gcvln.instruction.reply_limits import JsonLimitError, loads_bounded

_THINK_OPEN = re.compile(re.escape("<think>"), re.IGNORECASE)
_THINK_CLOSE = re.compile(re.escape("</think>"), re.IGNORECASE)
# anchored at the start: the greedy .* backs off at most once over the text, so linear
_THROUGH_LAST_CLOSE = re.compile(r".*</think>", re.IGNORECASE | re.DOTALL)
_FENCE = "```"
_WRAPPER_KEYS = ("stages", "graph", "result", "output", "instruction graph")


def extract_json(reply: str) -> dict[str, Any]:
    """The stage object of a reply; InstructionError with the reason when there is none."""
    if not isinstance(reply, str) or not reply.strip():
        raise InstructionError("the reply is empty")
    text = strip_think_blocks(reply)
    candidates = [*_fenced_blocks(text), text]
    last_error = "no JSON object found in the reply"
    for candidate in candidates:
        for obj_text in _balanced_objects(candidate):
            try:
                data = loads_bounded(obj_text)
            except JsonLimitError as exc:
                last_error = f"unusable JSON ({exc})"
                continue
            except json.JSONDecodeError as exc:
                last_error = f"invalid JSON ({exc.msg} at character {exc.pos})"
                continue
            if isinstance(data, dict):
                return _unwrap(data)
    raise InstructionError(last_error)


def strip_think_blocks(reply: str) -> str:
    """reply without its <think>...</think> blocks (tags in any case).

    A closing tag with no opening one (lost in streaming) keeps only what follows the
    last close; an opening tag that is never closed is an InstructionError."""
    pieces: list[str] = []
    position = 0
    while True:
        opening = _THINK_OPEN.search(reply, position)
        if opening is None:
            pieces.append(reply[position:])
            break
        pieces.append(reply[position : opening.start()])
        closing = _THINK_CLOSE.search(reply, opening.end())
        if closing is None:
            raise InstructionError("the reply ends inside its <think> block (no answer after it)")
        position = closing.end()
    text = "".join(pieces)
    through_last_close = _THROUGH_LAST_CLOSE.match(text)
    if through_last_close is not None:
        text = text[through_last_close.end() :]
    return text


def _fenced_blocks(text: str) -> list[str]:
    """The contents of ```json ... ``` (or bare ```) fences, in order; an unclosed fence ends
    the search."""
    blocks: list[str] = []
    position = 0
    while True:
        start = text.find(_FENCE, position)
        if start < 0:
            break
        body = start + len(_FENCE)
        if text.startswith(("json", "JSON"), body):
            body += len("json")
        end = text.find(_FENCE, body)
        if end < 0:
            break
        blocks.append(text[body:end])
        position = end + len(_FENCE)
    return blocks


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
