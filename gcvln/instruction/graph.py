"""The instruction graph: the paper's stage JSON as a validated, immutable type.

JSON form (paper appendix, with method.md's optional keys):
  {"stage 1": {"waypoint position": "front", "distance": 3.0, "turn": 45,
               "connected nodes": [{"node": "door", "object position": "through",
                                    "ordinal": 2, "room": false}]}, ...}
Input accepts the paper's other spellings; output writes exactly the keys above.
"""

from __future__ import annotations

import enum
import json
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from gcvln.errors import InstructionError


class Direction(str, enum.Enum):
    """Where a stage's waypoint lies relative to the previous heading."""

    FRONT = "front"
    RIGHT = "right"
    LEFT = "left"
    BACK = "back"
    UNKNOWN = "unknown"


class Relation(str, enum.Enum):
    """An object's spatial relation to the stage's path ("object position")."""

    RIGHT = "right"
    LEFT = "left"
    THROUGH = "through"
    WEAVE = "weave"
    PASS = "pass"
    NEAR = "near"
    BACK = "back"
    FRONT = "front"

    @property
    def constrains_waypoint(self) -> bool:
        """True for relations that constrain where the stage ends (edge object -> waypoint)."""
        return self in (Relation.THROUGH, Relation.WEAVE, Relation.NEAR, Relation.PASS)


class RoomMotion(str, enum.Enum):
    """How a stage moves with respect to a room it names: into it or out of it."""

    ENTER = "enter"
    LEAVE = "leave"


class ObjectSide(str, enum.Enum):
    """Which of an object's own sides a stop by it is at: its front ("stop in front of the TV":
    the side it faces, away from the wall it stands against) or a bed's foot."""

    FRONT = "front"
    FOOT = "foot"


DIRECTION_ANGLE_DEG = {
    Direction.FRONT: 0.0,
    Direction.LEFT: 90.0,
    Direction.RIGHT: -90.0,
    Direction.BACK: 180.0,
}

_WAYPOINT_KEYS = ("waypoint position", "waypoint_position", "waypointposition", "position")
_NODES_KEYS = ("connected nodes", "connected_nodes", "nodes", "objects")
_NODE_NAME_KEYS = ("node", "name", "object")
_OBJECT_POSITION_KEYS = ("object position", "object_position", "position", "relation")
_STAGE_KEY = re.compile(r"^\s*stage[\s_-]*(\d+)\s*$", re.IGNORECASE)


@dataclass(frozen=True)
class ObjectRef:
    """An object (or room) named in a stage and its relation to the stage's path."""

    name: str
    relation: Relation
    ordinal: int | None = None
    room: bool = False
    # A room the stage goes into ("enter") or out of ("leave"), when the words say so.
    motion: RoomMotion | None = None
    # The object's own side a stop by it is at, when the words say so.
    side: ObjectSide | None = None

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"node": self.name, "object position": self.relation.value}
        if self.ordinal is not None:
            out["ordinal"] = self.ordinal
        if self.room:
            out["room"] = True
        if self.motion is not None:
            out["motion"] = self.motion.value
        if self.side is not None:
            out["side"] = self.side.value
        return out


@dataclass(frozen=True)
class Stage:
    """One displacement: its direction, optional stated distance (m) and turn (deg, left +)."""

    direction: Direction
    nodes: tuple[ObjectRef, ...] = ()
    distance_m: float | None = None
    turn_deg: float | None = None

    @property
    def heading_offset_deg(self) -> float | None:
        """The stage's direction relative to the previous heading; None when unknown."""
        if self.turn_deg is not None:
            return self.turn_deg
        return DIRECTION_ANGLE_DEG.get(self.direction)

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"waypoint position": self.direction.value}
        if self.distance_m is not None:
            out["distance"] = self.distance_m
        if self.turn_deg is not None:
            out["turn"] = self.turn_deg
        out["connected nodes"] = [n.to_json() for n in self.nodes]
        return out


@dataclass(frozen=True)
class InstructionGraph:
    """The stages of an instruction, in order. Never empty."""

    stages: tuple[Stage, ...] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        if not self.stages:
            raise InstructionError("no movement or destination found: the graph has no stage")
        for index, stage in enumerate(self.stages, start=1):
            _check_stage(index, stage)

    def to_json(self) -> dict[str, Any]:
        return {f"stage {i}": s.to_json() for i, s in enumerate(self.stages, start=1)}

    def dumps(self) -> str:
        return json.dumps(self.to_json())

    @property
    def object_names(self) -> list[str]:
        return [n.name for s in self.stages for n in s.nodes]

    @classmethod
    def from_json(cls, data: Any) -> InstructionGraph:
        """Validate the paper's JSON (a dict or a JSON string); raise InstructionError on misfit."""
        if isinstance(data, str):
            try:
                data = json.loads(data)
            except json.JSONDecodeError as exc:
                raise InstructionError(f"instruction graph is not valid JSON: {exc}") from exc
        if not isinstance(data, Mapping):
            raise InstructionError(
                f"instruction graph must be an object of stages, got {type(data).__name__}"
            )
        numbered: list[tuple[int, str, Any]] = []
        for key, value in data.items():
            match = _STAGE_KEY.match(str(key))
            if not match:
                raise InstructionError(f"unexpected key '{key}': stage keys are 'stage 1', ...")
            numbered.append((int(match.group(1)), str(key), value))
        numbered.sort()
        expected = list(range(1, len(numbered) + 1))
        if [n for n, _, _ in numbered] != expected:
            raise InstructionError(
                "stages must be numbered 1..n without gaps, got "
                + ", ".join(k for _, k, _ in numbered)
            )
        return cls(tuple(_parse_stage(key, value) for _, key, value in numbered))


def _pick(data: Mapping[str, Any], keys: tuple[str, ...], where: str, required: bool) -> Any:
    lowered = {str(k).strip().lower(): v for k, v in data.items()}
    for key in keys:
        if key in lowered:
            return lowered[key]
    if required:
        raise InstructionError(f"{where}: missing '{keys[0]}'")
    return None


def _parse_stage(key: str, value: Any) -> Stage:
    if not isinstance(value, Mapping):
        raise InstructionError(f"{key}: a stage must be an object, got {type(value).__name__}")
    known = set(_WAYPOINT_KEYS + _NODES_KEYS + ("distance", "turn"))
    for k in value:
        if str(k).strip().lower() not in known:
            raise InstructionError(f"{key}: unknown key '{k}'")
    direction = _enum(
        Direction, _pick(value, _WAYPOINT_KEYS, key, True), f"{key}.waypoint position"
    )
    raw_nodes = _pick(value, _NODES_KEYS, key, False)
    if raw_nodes is None:
        raw_nodes = []
    if not isinstance(raw_nodes, list):
        raise InstructionError(f"{key}: 'connected nodes' must be a list")
    nodes = tuple(_parse_node(f"{key}.connected nodes[{i}]", n) for i, n in enumerate(raw_nodes))
    distance = _number(value.get("distance"), f"{key}.distance")
    turn = _number(value.get("turn"), f"{key}.turn")
    return Stage(direction, nodes, distance, turn)


def _parse_node(where: str, value: Any) -> ObjectRef:
    if not isinstance(value, Mapping):
        raise InstructionError(f"{where}: a node must be an object")
    known = set(_NODE_NAME_KEYS + _OBJECT_POSITION_KEYS + ("ordinal", "room", "motion", "side"))
    for k in value:
        if str(k).strip().lower() not in known:
            raise InstructionError(f"{where}: unknown key '{k}'")
    name = _pick(value, _NODE_NAME_KEYS, where, True)
    if not isinstance(name, str) or not name.strip():
        raise InstructionError(f"{where}: 'node' must be a non-empty string")
    relation = _enum(Relation, _pick(value, _OBJECT_POSITION_KEYS, where, True), where)
    ordinal = value.get("ordinal")
    if ordinal is not None and (isinstance(ordinal, bool) or not isinstance(ordinal, int)):
        raise InstructionError(f"{where}: 'ordinal' must be a whole number")
    if ordinal is not None and ordinal < 1:
        raise InstructionError(f"{where}: 'ordinal' must be >= 1")
    room = value.get("room", False)
    if room is None:  # LLMs write null for "not a room"
        room = False
    if not isinstance(room, bool):
        raise InstructionError(f"{where}: 'room' must be true or false")
    raw_motion = value.get("motion")
    motion = None if raw_motion is None else _enum(RoomMotion, raw_motion, f"{where}.motion")
    raw_side = value.get("side")
    side = None if raw_side is None else _enum(ObjectSide, raw_side, f"{where}.side")
    name = " ".join(name.strip().lower().split())
    return ObjectRef(name, relation, ordinal, room, motion, side)


def _enum(kind: type[enum.Enum], raw: Any, where: str) -> Any:
    text = str(raw).strip().lower() if raw is not None else ""
    try:
        return kind(text)
    except ValueError:
        allowed = ", ".join(e.value for e in kind)
        raise InstructionError(f"{where}: '{raw}' is not one of {allowed}") from None


def _number(raw: Any, where: str) -> float | None:
    if raw is None:
        return None
    if isinstance(raw, bool) or not isinstance(raw, (int, float)) or not math.isfinite(raw):
        raise InstructionError(f"{where}: must be a finite number, got {raw!r}")
    return float(raw)


def _check_stage(index: int, stage: Stage) -> None:
    weave = [n for n in stage.nodes if n.relation is Relation.WEAVE]
    if weave and len(weave) != 2:
        raise InstructionError(
            f"stage {index}: 'weave' takes exactly two nodes (between A and B), got {len(weave)}"
        )
    if stage.distance_m is not None and stage.distance_m <= 0:
        raise InstructionError(f"stage {index}: distance must be positive")
