"""Pydantic validation errors -> Issues (key path, line, message) and `FILE:LINE: message` lines.

The pieces the scenario loader and the hardware-config loader share; each loader keeps the
cases that only its format has (fault types, backends, --set overrides).
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from pydantic import ValidationError

from testbench.scenario.source import Issue, Path_, Source

# Pydantic error type -> what the value should have been, in words.
EXPECTED: Mapping[str, str] = {
    "float_type": "a number",
    "float_parsing": "a number",
    "int_type": "a whole number",
    "int_parsing": "a whole number",
    "int_from_float": "a whole number",
    "bool_type": "true or false",
    "bool_parsing": "true or false",
    "string_type": "text",
    "list_type": "a list",
    "tuple_type": "a list",
    "dict_type": "a mapping of keys",
    "model_type": "a mapping of keys",
    "model_attributes_type": "a mapping of keys",
    "finite_number": "a finite number",
}


@dataclass(frozen=True)
class ValidationFailure:
    """One pydantic error as a loader reads it: its type, its key path in the document (union
    tags dropped), pydantic's context, the value that failed and pydantic's message."""

    kind: str
    loc: Path_
    ctx: Mapping[str, Any]
    value: Any
    message: str

    @property
    def where(self) -> str:
        return dotted(self.loc)


OwnCases = Callable[[ValidationFailure, Source], Issue | None]


def validation_issues(
    exc: ValidationError, source: Source, data: Any, tag_key: str, own_cases: OwnCases
) -> list[Issue]:
    """The Issues of a model's validation of `data` (parsed from `source`), each once."""
    return dedupe(error_issue(err, source, data, tag_key, own_cases) for err in exc.errors())


def error_issue(
    err: Mapping[str, Any], source: Source, data: Any, tag_key: str, own_cases: OwnCases
) -> Issue:
    """The Issue for one pydantic error: an unknown or missing key, else the format's own cases
    (`own_cases`: its union tags, its validators' messages; None for the rest), else a value
    not among a literal's or enum's options (with a did-you-mean), else the value's type or
    bounds. `tag_key` names the key whose value selects a union member (dropped from paths)."""
    failure = ValidationFailure(
        err["type"],
        document_path(tuple(err["loc"]), data, tag_key),
        err.get("ctx") or {},
        err.get("input"),
        str(err.get("msg", "")),
    )
    issue = key_issue(failure.kind, failure.loc, failure.ctx, source) or own_cases(failure, source)
    if issue is not None:
        return issue
    if failure.kind in ("literal_error", "enum"):
        options = literal_options(failure.ctx)
        value = failure.value
        hint = did_you_mean(str(value), options) if isinstance(value, str) else ""
        msg = f"{failure.where}: {value!r} is not one of {', '.join(options)}{hint}"
        return Issue(failure.loc, source.line_of(failure.loc), msg)
    return value_issue(err, failure.loc, source)


def did_you_mean(name: str, options: list[str] | tuple[str, ...]) -> str:
    """' (did you mean 'X'?)' for the option closest to `name`, or ''."""
    hint = difflib.get_close_matches(name, list(options), n=1)
    return f" (did you mean '{hint[0]}'?)" if hint else ""


def read_reason(exc: OSError | UnicodeDecodeError) -> str:
    """Why a file could not be read, in the OS's words where it has them."""
    return exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)


def document_path(loc: tuple[Any, ...], data: Any, tag_key: str) -> Path_:
    """Pydantic's loc without the union tags (the values of `tag_key`: not keys of `data`)."""
    out: list[str | int] = []
    node = data
    for part in loc:
        if isinstance(node, dict):
            if part in node:
                out.append(part)
                node = node[part]
            elif node.get(tag_key) == part:
                continue
            else:
                out.append(part)
                node = None
        elif isinstance(node, list) and isinstance(part, int) and part < len(node):
            out.append(part)
            node = node[part]
        else:
            out.append(part)
            node = None
    return tuple(out)


def key_issue(kind: str, loc: Path_, ctx: Mapping[str, Any], source: Source) -> Issue | None:
    """The issue for an unknown key (with its did-you-mean hint) or a missing one; else None."""
    if kind == "unknown_key":
        path = (*loc, ctx["key"])
        where = dotted(loc)
        inside = f" in {where}" if where else ""
        return Issue(path, source.line_of(path), f"unknown key '{ctx['key']}'{inside}{ctx['hint']}")
    if kind == "missing":
        parent = loc[:-1]
        inside = f" in {dotted(parent)}" if parent else ""
        return Issue(parent, source.line_of(parent), f"missing key '{loc[-1]}'{inside}")
    return None


def literal_options(ctx: Mapping[str, Any]) -> list[str]:
    """The allowed values of a literal or enum error, from pydantic's `'a', 'b' or 'c'`."""
    options = [o.strip(" '") for o in str(ctx.get("expected", "")).replace(" or ", ",").split(",")]
    return [o for o in options if o]


def value_issue(
    err: Mapping[str, Any], loc: Path_, source: Source, expected: Mapping[str, str] = EXPECTED
) -> Issue:
    """The issue for a value of the wrong type or outside its bounds (the general case)."""
    kind = err["type"]
    ctx = err.get("ctx") or {}
    where = dotted(loc)
    value = err.get("input")
    what = expected.get(kind)
    if what:
        return Issue(loc, source.line_of(loc), f"{where}: expected {what}, got {show(value)}")
    if kind == "string_too_long" and isinstance(value, str):
        limit = ctx.get("max_length")
        msg = f"{where}: {len(value)} characters, at most {limit} are allowed"
        return Issue(loc, source.line_of(loc), msg)
    msg = str(err["msg"]).replace("Input should be", "must be")
    if (
        isinstance(value, int | float | str)
        and not isinstance(value, bool)
        and kind != "string_pattern_mismatch"
    ):
        msg = f"{msg}, got {show(value)}"
    elif kind == "string_pattern_mismatch":
        msg = f"{show(value)} does not match {ctx.get('pattern')}"
    return Issue(loc, source.line_of(loc), f"{where}: {msg}" if where else msg)


def dedupe(issues: Iterable[Issue]) -> list[Issue]:
    """`issues` in order, each (path, message) once (union members repeat the same problem)."""
    seen: set[tuple[Path_, str]] = set()
    out = []
    for issue in issues:
        if (issue.path, issue.message) not in seen:
            seen.add((issue.path, issue.message))
            out.append(issue)
    return out


def in_line_order(issues: Iterable[Issue]) -> tuple[Issue, ...]:
    """`issues` sorted by line (those without one first), then by key path."""
    return tuple(sorted(issues, key=lambda i: (i.line or 0, repr(i.path))))


def format_issue(source_name: str, issue: Issue) -> str:
    """`FILE:LINE: message`, or `FILE: message` for an issue with no line."""
    if issue.line is None:
        return f"{source_name}: {issue.message}"
    return f"{source_name}:{issue.line}: {issue.message}"


def dotted(path: Path_) -> str:
    """A key path as the user writes it: world.doors.0.at."""
    return ".".join(str(p) for p in path)


def show(value: Any, max_chars: int = 60) -> str:
    """A value as an error message quotes it (containers by kind, long text cut short)."""
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    if value is None:
        return "nothing"
    if isinstance(value, str) and len(value) > max_chars:
        return f"{value[:max_chars]!r}... ({len(value)} characters)"
    text = repr(value)
    return text if len(text) <= max_chars else f"{text[:max_chars]}..."


__all__ = [
    "EXPECTED",
    "dedupe",
    "document_path",
    "dotted",
    "format_issue",
    "in_line_order",
    "key_issue",
    "literal_options",
    "read_reason",
    "show",
    "value_issue",
]
