"""YAML text -> plain data plus the line of every key, so errors can point at `FILE:LINE`.

A path is a tuple of mapping keys and list indexes, e.g. ("world", "doors", 0, "at"); its line
is the line of the key (for mapping entries) or of the item (for list entries), 1-based.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import yaml

Path_ = tuple[str | int, ...]


@dataclass(frozen=True)
class Issue:
    """One problem in a scenario: where (key path, line) and what."""

    path: Path_
    line: int | None
    message: str


class YamlSyntaxError(Exception):
    """The text is not YAML; `line` is 1-based."""

    def __init__(self, line: int, message: str) -> None:
        super().__init__(message)
        self.line = line
        self.message = message


@dataclass
class Source:
    """A parsed document with its line index."""

    data: Any
    lines: dict[Path_, int] = field(default_factory=dict)
    duplicates: list[Issue] = field(default_factory=list)

    def line_of(self, path: Path_) -> int | None:
        """The line of the longest prefix of `path` that appears in the file."""
        for n in range(len(path), -1, -1):
            line = self.lines.get(path[:n])
            if line is not None:
                return line
        return None


def parse_yaml(text: str) -> Source:
    """Compose the YAML (keeping node marks) and build the data and the line index."""
    loader = yaml.SafeLoader(text)
    try:
        node = loader.get_single_node()
        source = Source(data=None, lines={(): 1})
        if node is not None:
            source.lines[()] = node.start_mark.line + 1
            source.data = _build(loader, node, (), source)
        return source
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else 1
        what = exc.problem or "not valid YAML"
        if exc.context:
            what = f"{exc.context}: {what}" if exc.problem else exc.context
        raise YamlSyntaxError(line, f"YAML syntax error: {what}") from exc
    except yaml.YAMLError as exc:
        raise YamlSyntaxError(1, f"YAML syntax error: {exc}") from exc
    finally:
        loader.dispose()


def _build(loader: yaml.SafeLoader, node: yaml.Node, path: Path_, source: Source) -> Any:
    if isinstance(node, yaml.MappingNode):
        loader.flatten_mapping(node)  # resolves `<<` merge keys like safe_load would
        out: dict[Any, Any] = {}
        for key_node, value_node in node.value:
            key = loader.construct_object(key_node, deep=True)
            if isinstance(key, list | dict):
                raise YamlSyntaxError(key_node.start_mark.line + 1, "a key must be a plain word")
            child = (*path, key)
            line = key_node.start_mark.line + 1
            if key in out:
                source.duplicates.append(
                    Issue(
                        child,
                        line,
                        f"duplicate key '{key}' (first given on line {source.lines.get(child)})",
                    )
                )
            else:
                source.lines[child] = line
            out[key] = _build(loader, value_node, child, source)
        return out
    if isinstance(node, yaml.SequenceNode):
        items = []
        for i, item in enumerate(node.value):
            child = (*path, i)
            source.lines[child] = item.start_mark.line + 1
            items.append(_build(loader, item, child, source))
        return items
    return loader.construct_object(node, deep=True)
