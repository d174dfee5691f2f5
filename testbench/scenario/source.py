"""YAML text -> plain data plus the line of every key, so errors can point at `FILE:LINE`.

A path is a tuple of mapping keys and list indexes, e.g. ("world", "doors", 0, "at"); its line
is the line of the key (for mapping entries) or of the item (for list entries), 1-based.

Reading cannot be made to crash or hang: files are capped in size, control characters and
undecodable bytes are reported with their line, nesting depth and alias expansion are bounded
(an alias is expanded once per use, so the bound is on the expanded document), and every
problem of the text becomes a YamlSyntaxError with a line. The YAML is read with libyaml where
it is installed (the pure-Python reader otherwise), as yaml.safe_load reads it, plus YAML 1.2
numbers with an exponent and no dot (`1e3`).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from yaml.constructor import SafeConstructor
from yaml.events import (
    AliasEvent,
    CollectionStartEvent,
    DocumentEndEvent,
    DocumentStartEvent,
    Event,
    MappingEndEvent,
    ScalarEvent,
    SequenceEndEvent,
    SequenceStartEvent,
    StreamEndEvent,
    StreamStartEvent,
)
from yaml.nodes import CollectionNode, MappingNode, Node, ScalarNode, SequenceNode

Path_ = tuple[str | int, ...]

MAX_FILE_BYTES = 1024 * 1024  # a scenario of the library is ~2 KiB
MAX_DEPTH = 20  # levels of nesting; a scenario needs 5 (faults.0.force.0)
MAX_VALUES = 100_000  # values of the document with every alias expanded
MAX_ALIASES = 1_000  # uses of aliases (*name)
MAX_INT_CHARS = 30  # longer integers are refused before Python's int() gets them

MAP_TAG = "tag:yaml.org,2002:map"
SEQ_TAG = "tag:yaml.org,2002:seq"
MERGE_TAG = "tag:yaml.org,2002:merge"

# The characters YAML allows in a stream (PyYAML's Reader and libyaml refuse the others).
_NOT_PRINTABLE = re.compile(
    "[^\x09\x0a\x0d\x20-\x7e\x85\xa0-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]"
)
_LINE_BREAK = re.compile("\r\n|[\r\n\x85\u2028\u2029]")
# YAML 1.2 core-schema floats that YAML 1.1 (PyYAML) reads as text: an exponent without a dot
# (1e3, 2E-4) or without a sign (1.5e3).
_FLOAT_WITH_EXPONENT = re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$")


@dataclass(frozen=True)
class Issue:
    """One problem in a scenario: where (key path, line) and what."""

    path: Path_
    line: int | None
    message: str


class YamlSyntaxError(Exception):
    """The text is not usable YAML; `line` is 1-based."""

    def __init__(self, line: int, message: str) -> None:
        super().__init__(message)
        self.line = line
        self.message = message


class SourceReadError(Exception):
    """A file that cannot be read as text; `line` is 1-based, or None when it has none."""

    def __init__(self, message: str, line: int | None = None) -> None:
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


def read_source_text(path: str | Path, max_bytes: int = MAX_FILE_BYTES) -> str:
    """A file's UTF-8 text; SourceReadError (with the line of a bad byte) if it is not that.

    Reads at most max_bytes + 1 bytes, so a huge or endless file (/dev/zero) costs nothing.
    """
    try:
        with open(path, "rb") as f:
            raw = f.read(max_bytes + 1)
    except OSError as exc:
        raise SourceReadError(f"cannot read: {exc.strerror or exc}") from exc
    if len(raw) > max_bytes:
        raise SourceReadError(f"cannot read: the file is larger than {_size(max_bytes)}")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        column = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        byte = raw[exc.start]
        raise SourceReadError(
            f"cannot read: byte 0x{byte:02x} at column {column} is not UTF-8 text "
            "(save the file as UTF-8)",
            line,
        ) from exc


def parse_yaml(text: str, max_chars: int = MAX_FILE_BYTES) -> Source:
    """Compose the YAML (keeping node marks) and build the data and the line index.

    YamlSyntaxError for anything that is not a single usable YAML document.
    """
    if len(text) > max_chars:
        raise YamlSyntaxError(1, f"the text is larger than {_size(max_chars)}")
    bad = _NOT_PRINTABLE.search(text)
    if bad is not None:
        breaks = list(_LINE_BREAK.finditer(text, 0, bad.start()))
        column = bad.start() - (breaks[-1].end() if breaks else 0) + 1
        raise YamlSyntaxError(
            len(breaks) + 1,
            f"character U+{ord(bad.group()):04X} at column {column} is not allowed in YAML "
            "text (a control character; inside double quotes write it as an escape, e.g. \\t)",
        )
    try:
        loader = _Loader(text)
    except yaml.YAMLError as exc:  # the reader's own checks (the ones above should catch)
        raise YamlSyntaxError(1, f"YAML syntax error: {exc}") from exc
    try:
        composer = _Composer(loader)
        node = composer.compose()
        source = Source(data=None, lines={(): 1})
        if node is not None:
            source.lines[()] = node.start_mark.line + 1
            source.data = _Builder(loader, source, composer.own_pairs).build(node, ())
        return source
    except _Refused as exc:
        mark = exc.problem_mark
        raise YamlSyntaxError(mark.line + 1 if mark else 1, str(exc.problem)) from exc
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


# ---------------------------------------------------------------------------------------------
# the loader: libyaml's parser where installed, yaml.safe_load's constructors


def make_loader(base: type) -> type:
    """A loader class on `base` (yaml.CSafeLoader or yaml.SafeLoader) with this module's
    integer bound and YAML 1.2 exponent floats; parse_yaml composes the nodes itself."""
    loader: type = type("ScenarioLoader", (base,), {})
    loader.add_constructor("tag:yaml.org,2002:int", _construct_int)  # type: ignore[attr-defined]
    loader.add_implicit_resolver(  # type: ignore[attr-defined]
        "tag:yaml.org,2002:float", _FLOAT_WITH_EXPONENT, list("-+0123456789.")
    )
    return loader


def _construct_int(loader: SafeConstructor, node: ScalarNode) -> int:
    text = str(node.value)
    if len(text.replace("_", "")) > MAX_INT_CHARS:
        raise _error(
            f"an integer of {len(text)} characters ({text[:12]}...) is too long: at most "
            f"{MAX_INT_CHARS} digits are read",
            node,
        )
    value: int = SafeConstructor.construct_yaml_int(loader, node)
    return value


# libyaml's parser where PyYAML was built with it (3-20x faster here), else the pure-Python one.
_Loader = make_loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader))


def _size(n_bytes: int) -> str:
    return f"{n_bytes / 1024 / 1024:g} MiB" if n_bytes >= 1024 * 1024 else f"{n_bytes} bytes"


class _Refused(yaml.MarkedYAMLError):
    """Valid YAML this reader refuses (too deep, too large, recursive, an odd key or value)."""


def _error(message: str, where: Any) -> _Refused:
    """The refusal at the start of an event or node (its line is what the user sees)."""
    return _Refused(None, None, message, where.start_mark)


@dataclass
class _Open:
    """A collection being composed; `key` holds a mapping's key until its value arrives."""

    node: CollectionNode
    key: Node | None = None


class _Composer:
    """YAML events -> one node graph, without recursion, every bound checked as it goes.

    Like yaml's composer (same tags, anchors, errors) except that an alias of a collection
    still open (a recursive document) is refused, and depth, values and aliases are counted
    with every alias expanded: `size` and `height` of each node are known once it is closed.
    """

    def __init__(self, loader: Any) -> None:
        self.loader = loader
        self.anchors: dict[str, Node] = {}
        self.size: dict[int, int] = {}
        self.height: dict[int, int] = {}
        self.own_pairs: dict[int, int] = {}  # a mapping's pairs before `<<` merges are resolved
        self.stack: list[_Open] = []
        self.values = 0
        self.aliases = 0

    def compose(self) -> Node | None:
        self._expect(StreamStartEvent)
        if self.loader.check_event(StreamEndEvent):
            self.loader.get_event()
            return None
        self._expect(DocumentStartEvent)
        root = self._document()
        self._expect(DocumentEndEvent)
        if not self.loader.check_event(StreamEndEvent):
            event = self.loader.get_event()
            raise _error("expected a single document in the file, found another", event)
        self.loader.get_event()
        return root

    def _expect(self, kind: type) -> Event:
        event: Event = self.loader.get_event()
        if not isinstance(event, kind):
            raise _error(f"unexpected {type(event).__name__}", event)
        return event

    def _document(self) -> Node:
        while True:
            event = self.loader.get_event()
            node: Node | None = None
            if isinstance(event, AliasEvent):
                node = self._alias(event)
            elif isinstance(event, ScalarEvent):
                node = self._scalar(event)
            elif isinstance(event, CollectionStartEvent):
                self._open(event)
            elif isinstance(event, SequenceEndEvent | MappingEndEvent):
                node = self._close(event)
            else:
                raise _error(f"unexpected {type(event).__name__}", event)
            if node is None:
                continue
            if not self.stack:
                return node
            self._attach(node, event)

    def _count(self, n: int, event: Any) -> None:
        self.values += n
        if self.values > MAX_VALUES:
            raise _error(
                f"the document has more than {MAX_VALUES} values (counting each use of an "
                "alias in full): a scenario has a few hundred",
                event,
            )

    def _register(self, anchor: str | None, node: Node, event: Any) -> None:
        if anchor is None:
            return
        if anchor in self.anchors:
            first = self.anchors[anchor].start_mark.line + 1
            raise _error(f"anchor &{anchor} is given twice (first on line {first})", event)
        self.anchors[anchor] = node

    def _alias(self, event: Any) -> Node:
        anchor = event.anchor
        if anchor not in self.anchors:
            raise _error(f"found undefined alias {anchor!r}", event)
        node = self.anchors[anchor]
        if any(frame.node is node for frame in self.stack):
            raise _error(
                f"alias *{anchor} is used inside &{anchor} itself (a recursive value)", event
            )
        self.aliases += 1
        if self.aliases > MAX_ALIASES:
            raise _error(f"more than {MAX_ALIASES} aliases (*name)", event)
        self._count(self.size[id(node)], event)
        return node

    def _scalar(self, event: Any) -> Node:
        tag = event.tag
        if tag is None or tag == "!":
            tag = self.loader.resolve(ScalarNode, event.value, event.implicit)
        node = ScalarNode(tag, event.value, event.start_mark, event.end_mark, style=event.style)
        self._register(event.anchor, node, event)
        self.size[id(node)], self.height[id(node)] = 1, 1
        self._count(1, event)
        return node

    def _open(self, event: Any) -> None:
        if len(self.stack) >= MAX_DEPTH:
            raise _error(f"values nested more than {MAX_DEPTH} levels deep", event)
        cls: type[CollectionNode] = (
            SequenceNode if isinstance(event, SequenceStartEvent) else MappingNode
        )
        tag = event.tag
        if tag is None or tag == "!":
            tag = self.loader.resolve(cls, None, event.implicit)
        if tag != (SEQ_TAG if cls is SequenceNode else MAP_TAG):
            what = "a list" if cls is SequenceNode else "a mapping"
            shown = tag.replace("tag:yaml.org,2002:", "!!")
            raise _error(f"the YAML tag {shown} on {what} is not supported here", event)
        node = cls(tag, [], event.start_mark, None, flow_style=event.flow_style)
        self._register(event.anchor, node, event)
        self._count(1, event)
        self.stack.append(_Open(node))

    def _close(self, event: Any) -> Node:
        frame = self.stack.pop()
        node = frame.node
        node.end_mark = event.end_mark
        if isinstance(node, MappingNode):
            children = [c for pair in node.value for c in pair]
            self.own_pairs[id(node)] = sum(1 for k, _ in node.value if k.tag != MERGE_TAG)
        else:
            children = node.value
        self.size[id(node)] = 1 + sum(self.size[id(c)] for c in children)
        self.height[id(node)] = 1 + max((self.height[id(c)] for c in children), default=0)
        return node

    def _attach(self, node: Node, event: Any) -> None:
        depth = len(self.stack) + self.height[id(node)]
        if depth > MAX_DEPTH:
            raise _error(f"values nested more than {MAX_DEPTH} levels deep", event)
        parent = self.stack[-1]
        if isinstance(parent.node, SequenceNode):
            parent.node.value.append(node)
        elif parent.key is None:
            parent.key = node
        else:
            parent.node.value.append((parent.key, node))
            parent.key = None


class _Builder:
    """A node graph (bounded by _Composer) -> plain data, recording the line of every path."""

    def __init__(self, loader: Any, source: Source, own_pairs: dict[int, int]) -> None:
        self.loader = loader
        self.source = source
        self.own_pairs = own_pairs

    def build(self, node: Node, path: Path_) -> Any:
        if isinstance(node, MappingNode):
            return self._mapping(node, path)
        if isinstance(node, SequenceNode):
            items = []
            for i, item in enumerate(node.value):
                child = (*path, i)
                self.source.lines[child] = item.start_mark.line + 1
                items.append(self.build(item, child))
            return items
        return self._scalar(node)

    def _mapping(self, node: MappingNode, path: Path_) -> dict[Any, Any]:
        self.loader.flatten_mapping(node)  # resolves `<<` merge keys like safe_load would
        # Merged pairs come first (flatten_mapping puts them there); the mapping's own ones win.
        merged = len(node.value) - self.own_pairs[id(node)]
        out: dict[Any, Any] = {}
        own_keys: set[Any] = set()
        for index, (key_node, value_node) in enumerate(node.value):
            if not isinstance(key_node, ScalarNode):
                raise _error("a key must be a plain word, not a list or a mapping", key_node)
            key = self._scalar(key_node)
            if not _plain_key(key):
                # a tag can make a scalar key a set or another unhashable value (`? !!set a`)
                raise _error("a key must be a plain word, not a tagged value", key_node)
            child = (*path, key)
            line = key_node.start_mark.line + 1
            if index >= merged and key in own_keys:
                first = self.source.lines.get(child)
                message = f"duplicate key '{key}' (first given on line {first})"
                self.source.duplicates.append(Issue(child, line, message))
            else:
                self.source.lines[child] = line
            if index >= merged:
                own_keys.add(key)
            out[key] = self.build(value_node, child)
        return out

    def _scalar(self, node: Node) -> Any:
        construct: Callable[[Node], Any] = self.loader.construct_object
        try:
            return construct(node)
        except yaml.YAMLError:
            raise
        except Exception as exc:  # a constructor's own failure (`!!timestamp x`, a bad date)
            shown = str(node.value)
            shown = shown if len(shown) <= 40 else shown[:37] + "..."
            raise _error(f"cannot read the value {shown!r}: {exc}", node) from exc


__all__ = [
    "MAX_DEPTH",
    "MAX_FILE_BYTES",
    "MAX_VALUES",
    "Issue",
    "Path_",
    "Source",
    "SourceReadError",
    "YamlSyntaxError",
    "parse_yaml",
    "read_source_text",
]


def _plain_key(key: Any) -> bool:
    """A mapping key a scenario can have: text, a number, a boolean or null."""
    return key is None or isinstance(key, str | int | float)
