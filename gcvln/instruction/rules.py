"""The rule-based decomposer: English text -> InstructionGraph, offline and deterministic.

Three passes, each linear in the number of tokens: tokenise and split into clauses
(sentences, commas, "then", "and" before a verb, "until", "once/when/after you"),
read each clause (verb class, direction, turn, distance, noun phrases with their
relation), then fold the clauses into stages (one displacement each; a rotation
changes the next stage's direction). The grammar and its limits: docs/decomposer.md.
"""

from __future__ import annotations

import logging
import re
from dataclasses import dataclass, field

from gcvln.errors import InstructionError
from gcvln.instruction import lexicon as lx
from gcvln.instruction.base import MAX_INSTRUCTION_CHARS
from gcvln.instruction.graph import (
    Direction,
    InstructionGraph,
    ObjectRef,
    ObjectSide,
    Relation,
    RoomMotion,
    Stage,
)

log = logging.getLogger(__name__)

_TOKEN = re.compile(r"\d+(?:st|nd|rd|th)\b|\d+(?:\.\d+)?|[a-z]+(?:'[a-z]+)?|[.!?;,]")
_NUMBER = re.compile(r"^\d+(?:\.\d+)?$")
# words that say an amount comes on top of what was walked: "2 more metres", "a further 3 m"
_MORE_WORDS = frozenset({"more", "extra", "additional", "further"})
_SENTENCE_END = {".", "!", "?", ";"}
_CONDITION_STARTS = {"once", "when", "whenever", "as", "after", "before", "where"}
_ALL_VERBS = {**lx.MOVE_FORMS, **lx.TURN_FORMS, **lx.STOP_FORMS, **lx.TASK_FORMS}
_SPLIT_VERBS = {
    w
    for w, base in _ALL_VERBS.items()
    if base
    in {
        "go",
        "walk",
        "turn",
        "stop",
        "wait",
        "continue",
        "proceed",
        "veer",
        "enter",
        "climb",
        "descend",
        "ascend",
        "make",
        "take",
        "head",
        "exit",
        "keep",
        "follow",
        "move",
        "step",
        "cross",
        "pass",
        "stand",
        "leave",
    }
}
_PASSAGES = {
    "stairs",
    "stair",
    "staircase",
    "stairway",
    "stairwell",
    "steps",
    "step",
    "door",
    "doors",
    "doorway",
    "hallway",
    "hall",
    "corridor",
    "elevator",
    "exit",
    "path",
    "ramp",
    "escalator",
    "archway",
    "arch",
    "opening",
    "entrance",
    "passage",
    "passageway",
    "walkway",
    "aisle",
    "gate",
    "room",
}
# After an ambiguous verb word ("turn", "stand"), these show it is an action, not a noun.
_ACTION_FOLLOWERS = (
    lx.DETERMINERS
    | lx.FRONT_WORDS
    | lx.BACK_WORDS
    | {"left", "right", "there", "still", "up", "down", "around", "into", "through", "out"}
)
# Prepositions indexed by their first word, longest phrase first.
_PREPOSITIONS_BY_FIRST: dict[str, list[tuple[tuple[str, ...], Relation]]] = {}
for _words, _rel in sorted(lx.PREPOSITIONS, key=lambda p: -len(p[0])):
    _PREPOSITIONS_BY_FIRST.setdefault(_words[0], []).append((_words, _rel))
# Vague place nouns that name a place once modified ("the dining area", "the open space").
_PLACE_HEADS = {"area", "space", "spot", "section", "level", "floor", "corner", "side"}
# Verb forms that, after a determiner or modifier, are the passage itself ("the opening").
_ING_PASSAGES = {"opening", "openings", "clearing", "crossing"}
# "the far end of X", "the other side of X": part nouns that put the place beyond X.
_FAR_PARTS = {"end", "side"}
# Part nouns that name one of the object's own sides ("the foot of the bed").
_SIDE_PARTS = {"foot": ObjectSide.FOOT, "front": ObjectSide.FRONT}
_FAR_WORDS = {"far", "farther", "further", "farthest", "furthest", "other", "opposite"}
_UNIT_NOT_OBJECT = set(lx.UNIT_TO_M) - {"step", "steps"}
_PERCEIVE_VERBS = {"see", "notice", "spot", "look"}
_LOCATIVE_PREPS = {"at", "by", "near", "beside", "next", "before", "in", "on", "after"}
_INTENSIFIER_NEXT = {
    "there",
    "here",
    "away",
    "now",
    "behind",
    "beside",
    "before",
    "next",
    "in",
    "outside",
    "inside",
    "below",
    "above",
    "under",
    "at",
    "where",
    "when",
    "as",
    "until",
}


@dataclass
class _Node:
    name: str
    relation: Relation | None
    ordinal: int | None = None
    room: bool = False
    # "arrival": where a turn happens (turn left at the X); "moving": a turn clause that moves.
    role: str = "plain"
    end: int = 0
    motion: RoomMotion | None = None
    side: ObjectSide | None = None


# Words between a turn verb and "around" that keep it a turn around.
_TURN_AROUND_FILLERS = frozenset(
    {"all", "the", "way", "yourself", "completely", "fully", "totally"}
)


@dataclass
class _Clause:
    connector: str
    kinds: set[str] = field(default_factory=set)
    direction: Direction | None = None
    turned: bool = False
    turn_sign: float | None = None
    turn_abs_deg: float | None = None
    turn_around: bool = False
    slight: bool = False
    distance_m: float | None = None
    nodes: list[_Node] = field(default_factory=list)
    starts_with_preposition: bool = False
    moving_preposition: bool = False

    @property
    def turn_deg(self) -> float | None:
        """The clause's rotation (deg, left +); None without one or when its side is unsaid."""
        if not self.turned:
            return None
        if self.turn_around:
            return 180.0
        if self.turn_sign is None:
            return 180.0 if self.turn_abs_deg == 180.0 else None
        magnitude = self.turn_abs_deg or (45.0 if self.slight else 90.0)
        return self.turn_sign * magnitude


@dataclass
class _Draft:
    direction: Direction
    turn_deg: float | None = None
    distance_m: float | None = None
    nodes: list[_Node] = field(default_factory=list)

    @property
    def constrained(self) -> bool:
        return any(n.relation is not None and n.relation.constrains_waypoint for n in self.nodes)


class RuleDecomposer:
    """Deterministic English decomposer (no network, no weights); the project's default."""

    name = "rules"

    def __init__(self, max_chars: int = MAX_INSTRUCTION_CHARS) -> None:
        self.max_chars = max_chars

    def decompose(self, text: str) -> InstructionGraph:
        tokens = tokenize(text, self.max_chars)
        clauses = [_ClauseReader(toks, conn).read() for conn, toks in split_clauses(tokens)]
        drafts = _fold(clauses)
        if not drafts:
            raise InstructionError(
                "no movement or destination found: the instruction names no walk, turn-and-walk,"
                " or place to go"
            )
        return InstructionGraph(tuple(_finish(d) for d in drafts))


def tokenize(text: str, max_chars: int = MAX_INSTRUCTION_CHARS) -> list[str]:
    """Lower-case word, number and punctuation tokens; InstructionError on unusable text."""
    if not isinstance(text, str):
        raise InstructionError(f"instruction must be text, got {type(text).__name__}")
    stripped = text.strip()
    if not stripped:
        raise InstructionError("empty instruction")
    if len(stripped) > max_chars:
        raise InstructionError(
            f"instruction too long: {len(stripped)} characters (limit {max_chars})"
        )
    lowered = stripped.lower().replace("\u2019", "'").replace("`", "'")
    lowered = re.sub(r"\bu[\s-]?turn\b", "uturn", lowered)
    lowered = re.sub(r"\b(left|right)[\s-]hand\b", r"\1", lowered)
    # "a little" / "a bit" to a side is a slight turn, not an object named "little".
    lowered = re.sub(r"\ba (little|bit)\b", "slightly", lowered)
    lowered = re.sub(r"\bopen[\s-]plan\b", "openplan", lowered)
    lowered = lowered.replace("-", " ")
    tokens = _TOKEN.findall(lowered)
    if not any(t.isalpha() for t in tokens):
        raise InstructionError("no English words found in the instruction")
    return tokens


def split_clauses(tokens: list[str]) -> list[tuple[str, list[str]]]:
    """Split into (connector, tokens) clauses; connector is start, and, then, comma, until, once."""
    out: list[tuple[str, list[str]]] = []
    current: list[str] = []
    connector = "start"

    def flush(next_connector: str) -> None:
        nonlocal current, connector
        if current:
            out.append((connector, current))
            connector = next_connector
        elif next_connector not in ("comma", "and") or connector in ("start",):
            connector = next_connector if next_connector != "comma" else connector
        current = []

    n = len(tokens)
    i = 0
    while i < n:
        t = tokens[i]
        nxt = tokens[i + 1] if i + 1 < n else ""
        if t in _SENTENCE_END:
            flush("start")
        elif t == ",":
            flush("comma")
        elif t == "then":
            flush("then")
        elif t in ("until", "till") and (nxt in ("you", "reaching") or nxt in _ALL_VERBS):
            flush("until")
        elif t in _CONDITION_STARTS and nxt in ("you", "you're", "youre"):
            flush("once")
        elif t == "as" and nxt == "soon" and i + 2 < n and tokens[i + 2] == "as":
            flush("once")
            i += 2
        elif t == "and" and (nxt in _ALL_VERBS or nxt in ("then", "you", "once", "when")):
            flush("and")
        elif (
            t in _SPLIT_VERBS
            and current
            and _has_verb(current)
            and current[-1] not in lx.DETERMINERS
            and current[-1] not in lx.ORDINALS
            and current[-1] not in ("to", "and", "you", "will", "should", "then", "must", "or")
            and current[-1] not in _ALL_VERBS
            and current[-1] not in lx.NUMBER_WORDS
            and current[-1] not in lx.SHARP_WORDS
            and current[-1] not in lx.SLIGHT_WORDS
            and not _NUMBER.match(current[-1])
            and t not in lx.UNIT_TO_M
            and nxt not in ("on", "off")
            and (t not in lx.AMBIGUOUS_VERBS or nxt in _ACTION_FOLLOWERS)
        ):
            # A run-on clause ("walk forward turn left"): a second verb starts a new clause.
            flush("and")
            current.append(t)
        else:
            current.append(t)
        i += 1
    flush("start")
    return out


def _has_verb(tokens: list[str]) -> bool:
    return any(t in _ALL_VERBS for t in tokens)


class _ClauseReader:
    """Reads one clause left to right; every step consumes at least one token."""

    def __init__(self, tokens: list[str], connector: str) -> None:
        self.t = tokens
        self.n = len(tokens)
        self.c = _Clause(connector)
        self.rel: Relation | None = None  # relation of the current preposition or verb
        # into or out of a room, as the current verb or preposition says ("exit", "into")
        self.motion: RoomMotion | None = None
        self.side: ObjectSide | None = None  # "in front of": the next object's own front
        self.role = "plain"
        self.last_verb: str | None = None

    def at(self, i: int) -> str:
        return self.t[i] if 0 <= i < self.n else ""

    def read(self) -> _Clause:
        i = 0
        while i < self.n and self.t[i] in ("and", "or", "but", "so", "also", "now", "please"):
            i += 1
        if i < self.n and self._preposition_at(i)[0] is not None and self.t[i] != "to":
            self.c.starts_with_preposition = True
        while i < self.n:
            j = self._step(i)
            i = max(j, i + 1)
        return self.c

    # -- one step -----------------------------------------------------------------------------

    def _step(self, i: int) -> int:
        t = self.t[i]
        nxt = self.at(i + 1)
        c = self.c
        dist, j = _distance_at(self.t, i)
        if dist is not None:
            if c.distance_m is None:
                c.distance_m = dist
            return j
        value, j = _number_at(self.t, i)
        if value is not None and self.at(j) in ("degrees", "degree", "deg"):
            c.turn_abs_deg = min(value, 360.0)
            return j + 1
        if t in ("going", "want", "need", "have", "try", "able", "ready") and nxt == "to":
            return i + 2
        if t == "to" and nxt in _ALL_VERBS and nxt not in lx.AMBIGUOUS_VERBS:
            return i + 1
        j = self._turn_phrase(i)
        if j:
            return j
        if (
            t.endswith("ing")
            and _ALL_VERBS.get(t) != t
            and t not in lx.MOVE_FORMS
            and t not in lx.TURN_FORMS
            and t not in lx.STOP_FORMS
            and nxt.isalpha()
            and _is_content(nxt)
            and nxt not in _ALL_VERBS
        ):
            return self._object(i, self.rel, self.role)  # "sitting room", "dining table"
        if t in lx.DESCRIBING_WORDS:
            return i + 1
        if t in ("turn", "switch", "flip") and nxt in ("on", "off"):
            c.kinds.add("task")
            self.rel, self.role = Relation.NEAR, "plain"
            return i + 2
        if t == "uturn":
            c.turned, c.turn_around = True, True
            c.kinds.add("turn")
            return i + 1
        if t in lx.TURN_FORMS:
            base = lx.TURN_FORMS[t]
            c.turned = True
            c.kinds.add("turn")
            if base in ("veer", "bear", "angle"):
                c.slight = True
            self.last_verb = base
            self.rel = Relation.FRONT if base == "face" else None
            self.motion, self.role, self.side = None, "plain", None
            if nxt in ("around", "back", "uturn") or (nxt == "round" and base != "face"):
                c.turn_around = True
                return i + 2
            j = i + 1
            while j < i + 5 and self.at(j) in _TURN_AROUND_FILLERS:
                j += 1  # "turn all the way around", "turn yourself completely round"
            fillers = set(self.t[i + 1 : j]) - {"the"}  # "face the round table" is no turn
            if base != "face" and fillers and self.at(j) in ("around", "round"):
                c.turn_around = True
                return j + 1
            return i + 1
        if t in lx.MOVE_FORMS and not (t in lx.AMBIGUOUS_VERBS and self._in_noun_context(i)):
            base = lx.MOVE_FORMS[t]
            c.kinds.add("move")
            self.last_verb = base
            self.rel = lx.VERB_OBJECT_RELATION.get(base)
            self.motion = lx.VERB_ROOM_MOTION.get(base)
            self.role, self.side = "plain", None
            return i + 1
        if t in lx.STOP_FORMS and not (t in lx.AMBIGUOUS_VERBS and self._in_noun_context(i)):
            c.kinds.add("stop")
            self.last_verb = lx.STOP_FORMS[t]
            self.rel, self.role, self.motion, self.side = None, "plain", None, None
            return i + 1
        if t in lx.TASK_FORMS and not (t in lx.AMBIGUOUS_VERBS and self._in_noun_context(i)):
            base = lx.TASK_FORMS[t]
            c.kinds.add("see" if base in _PERCEIVE_VERBS else "task")
            self.last_verb = base
            self.rel, self.role, self.motion, self.side = Relation.NEAR, "plain", None, None
            return i + 1
        if t in lx.FRONT_WORDS:
            if c.direction is None:
                c.direction = Direction.FRONT
            return i + 1
        if t in lx.BACK_WORDS and nxt != "of":
            if c.turned:
                c.turn_around = True
            elif c.direction is None:
                c.direction = Direction.BACK
            return i + 1
        if t in lx.SLIGHT_WORDS or t in lx.SHARP_WORDS:
            c.slight = c.slight or t in lx.SLIGHT_WORDS
            return i + 1
        if t in ("left", "right"):
            turning = c.turned and c.turn_sign is None
            if t == "right" and nxt in _INTENSIFIER_NEXT and not turning:
                return i + 1  # "right in front of", "right there": not a direction
            self._side_direction(1.0 if t == "left" else -1.0)
            return i + 1
        if t in ("on", "to") or (t in ("left", "right") and nxt == "of"):
            j = self._side_phrase(i)
            if j:
                return j
        if t in ("behind", "ahead") or (t == "in" and nxt == "front"):
            j = self._relative_to_you(i)
            if j:
                return j
        if t in ("and", "or", "plus"):
            return i + 1
        if t == "with":
            self.rel, self.role = None, "plain"
            return i + 1
        rel, j = self._preposition_at(i)
        if rel is not None:
            return self._preposition(i, rel, j)
        if t in lx.NP_BREAKERS or (not t.isalpha() and not _NUMBER.match(t)):
            return i + 1
        if _NUMBER.match(t):
            return i + 1
        return self._object(i, self.rel, self.role)

    # -- pieces -------------------------------------------------------------------------------

    def _in_noun_context(self, i: int) -> bool:
        """An ambiguous word ("exit", "stand") after a determiner or preposition is a noun."""
        prev = self.at(i - 1)
        nxt = self.at(i + 1)
        after_preposition = prev in lx.PREPOSITION_WORDS and (
            prev != "to" or nxt not in lx.DETERMINERS
        )
        return (
            prev in lx.DETERMINERS
            or prev in lx.ORDINALS
            or (after_preposition and nxt not in lx.DETERMINERS)
            or nxt == "of"
            or (bool(self.c.nodes) and self.c.nodes[-1].end == i)
        )

    def _turn_phrase(self, i: int) -> int:
        """A rotation phrase ("take a slight left", "make a right"): its end, or 0 when none."""
        t = self.t[i]
        if t not in ("take", "took", "taking", "make", "made", "making", "hang", "do", "hook"):
            return 0
        j = i + 1
        slight = False
        while j < self.n and j <= i + 4:
            w = self.t[j]
            if w in ("a", "an", "the", "your", "next", "first", "quick", "another", "immediate"):
                j += 1
                continue
            if w in lx.SLIGHT_WORDS or w in lx.SHARP_WORDS or w in ("turn", "turns"):
                slight = slight or w in lx.SLIGHT_WORDS
                j += 1
                continue
            if w in ("left", "right"):
                if self.at(j + 1) == "of" or self._looks_like_modifier(j):
                    return 0
                c = self.c
                c.turned = True
                c.kinds.add("turn")
                c.slight = c.slight or slight
                c.turn_sign = 1.0 if w == "left" else -1.0
                end = j + 1
                if self.at(end) in ("turn", "hand", "handed"):
                    end += 1
                self.rel, self.role = None, "plain"
                return end
            if w == "uturn":
                self.c.turned, self.c.turn_around = True, True
                self.c.kinds.add("turn")
                return j + 1
            return 0
        return 0

    def _looks_like_modifier(self, j: int) -> bool:
        """ "the left door": left/right before a noun describes it, not a direction."""
        nxt = self.at(j + 1)
        return bool(nxt) and nxt.isalpha() and _is_content(nxt) and nxt not in lx.AMBIGUOUS_VERBS

    def _side_direction(self, sign: float) -> None:
        c = self.c
        if c.turned:
            if c.turn_sign is None:
                c.turn_sign = sign
        elif c.direction is None:
            c.direction = Direction.LEFT if sign > 0 else Direction.RIGHT

    def _side_phrase(self, i: int) -> int:
        """ "on your left", "to the right (of X)"; returns the end, or 0 when not a side phrase."""
        j = i + 1 if self.t[i] in ("on", "to") else i
        while self.at(j) in ("your", "the", "you", "you're", "my", "its", "their", "his", "her"):
            j += 1
        side = self.at(j)
        if side not in ("left", "right"):
            return 0
        if self._looks_like_modifier(j) and self.at(j + 1) not in ("hand", "side", "handside"):
            return 0
        j += 1
        while self.at(j) in ("hand", "side", "handside"):
            j += 1
        sign = 1.0 if side == "left" else -1.0
        if self.at(j) == "of":
            if self.at(j + 1) in ("you", "yourself"):
                j += 2
            else:
                # "to the left of the table": the table is a landmark beside the path's end.
                self.rel, self.role = Relation.NEAR, "plain"
                return j + 1
        node = self.c.nodes[-1] if self.c.nodes else None
        if node is not None and node.end == i and node.relation is None:
            node.relation = Relation.LEFT if sign > 0 else Relation.RIGHT
            self._side_to_coordinated(node.relation)
        elif node is not None and node.end == i:
            # An object with a stronger relation keeps it; a passage on one side ("through the
            # opening on the left") also says which way the stage goes.
            if node.relation is Relation.THROUGH:
                self._side_direction(sign)
        else:
            self._side_direction(sign)
        return j

    def _side_to_coordinated(self, relation: Relation) -> None:
        """ "the counter and the fridge on your left": the side phrase covers every object of
        the coordination, not only the last one."""
        nodes = self.c.nodes
        k = len(nodes) - 1
        while k >= 1:
            prev, cur = nodes[k - 1], nodes[k]
            start = cur.end - len(cur.name.split())
            between = self.t[prev.end : max(start, prev.end)]
            if prev.relation is not None or not any(w in ("and", "or", ",") for w in between):
                break
            if not all(w in ("and", "or", ",", "the", "a", "an", "both") for w in between):
                break
            prev.relation = relation
            k -= 1

    def _relative_to_you(self, i: int) -> int:
        """ "behind you", "in front of you", "ahead of you": the previous object's side."""
        t = self.t[i]
        if t == "behind" and self.at(i + 1) in ("you", "yourself"):
            rel, end = Relation.BACK, i + 2
        elif t == "ahead" and self.at(i + 1) == "of" and self.at(i + 2) in ("you", "yourself"):
            rel, end = Relation.FRONT, i + 3
        elif t == "in" and self.at(i + 2) == "of" and self.at(i + 3) in ("you", "yourself"):
            rel, end = Relation.FRONT, i + 4
        else:
            return 0
        node = self.c.nodes[-1] if self.c.nodes else None
        if node is not None and node.relation is None:
            node.relation = rel
        elif node is None and self.c.direction is None and rel is Relation.FRONT:
            self.c.direction = Direction.FRONT
        return end

    def _preposition_at(self, i: int) -> tuple[Relation | None, int]:
        for words, rel in _PREPOSITIONS_BY_FIRST.get(self.t[i], ()):
            k = len(words)
            if tuple(self.t[i : i + k]) == words:
                return rel, i + k
        return None, i

    def _preposition(self, i: int, rel: Relation, j: int) -> int:
        word = self.t[i]
        c = self.c
        if word == "by" and "stop" in c.kinds:
            rel = Relation.NEAR
        if word == "from" and "task" in c.kinds:
            rel = Relation.NEAR  # "bring me the book from the office": go there
        if word in ("of", "for", "like") and not self.c.nodes:
            return j
        role = "plain"
        if c.turned and not (c.kinds - {"turn"}):
            if word in lx.MOVING_PREPOSITIONS:
                role = "moving"
                c.moving_preposition = True
            elif word in _LOCATIVE_PREPS or word in ("after", "past"):
                role = "arrival"
            else:
                role = "front"
        elif word in lx.MOVING_PREPOSITIONS and word not in ("to", "toward", "towards"):
            c.moving_preposition = True
        self.rel, self.role = rel, role
        self.motion = lx.PREPOSITION_ROOM_MOTION.get(tuple(self.t[i:j]))
        self.side = ObjectSide.FRONT if tuple(self.t[i:j]) == ("in", "front", "of") else None
        return j

    def _object(self, i: int, rel: Relation | None, role: str) -> int:
        phrase = _noun_phrase(self.t, i, start_is_noun=self.t[i] in lx.AMBIGUOUS_VERBS)
        if phrase.end <= i:
            return i + 1
        if phrase.name is None:
            return phrase.end
        if rel is None and self.last_verb in ("take", "use") and not self.c.nodes:
            rel = Relation.THROUGH
        if rel is Relation.THROUGH and self.last_verb in ("take", "use"):
            head = phrase.name.split()[-1]
            if head not in _PASSAGES and not phrase.room:
                rel = Relation.NEAR  # "take the towel": a task, not a passage
        if phrase.beyond and rel in (None, Relation.NEAR):
            rel = Relation.PASS  # "stop at the far end of the table": beyond it, along the way
        copies = 1
        if rel is Relation.WEAVE and (phrase.count == 2 or phrase.plural):
            copies = 2
        name = _singular(phrase.name) if copies == 2 else phrase.name
        for _ in range(copies):
            self.c.nodes.append(
                _Node(
                    name, rel, phrase.ordinal, phrase.room, role=role, end=phrase.end,
                    motion=self.motion if phrase.room else None,
                    side=None if phrase.room or rel not in (None, Relation.NEAR)
                    else phrase.side or self.side,
                )
            )  # fmt: skip
        return phrase.end


@dataclass
class _Phrase:
    name: str | None
    ordinal: int | None
    count: int | None
    plural: bool
    room: bool
    end: int
    # "the far end of the table": the place lies beyond the object, not merely near it.
    beyond: bool = False
    # "the foot of the bed", "the front of the cabinet": the object's own side named.
    side: ObjectSide | None = None


def _is_content(word: str) -> bool:
    return (
        word not in lx.NP_BREAKERS
        and word not in lx.PREPOSITION_WORDS
        and word not in lx.DETERMINERS
        and word.isalpha()
    )


def _noun_phrase(t: list[str], i: int, start_is_noun: bool = False) -> _Phrase:
    """Determiners, ordinal and count, modifiers and head; "X of Y" keeps Y after a part noun.

    start_is_noun: the caller already knows the first word is a noun ("near exit sign").
    """
    n = len(t)
    j = i
    ordinal: int | None = None
    count: int | None = None
    words: list[str] = []
    det_seen = False
    beyond = far_word = False
    side: ObjectSide | None = None
    while j < n and len(words) < 6:
        w = t[j]
        nxt = t[j + 1] if j + 1 < n else ""
        if w in lx.ORDINALS and not words:
            ordinal = lx.ORDINALS[w]
            det_seen = True
            j += 1
            continue
        if not words and w in lx.DETERMINERS:
            count = lx.COUNT_WORDS.get(w, count)
            det_seen = True
            far_word = far_word or w in _FAR_WORDS
            j += 1
            continue
        if _NUMBER.match(w) and not words:
            count = int(float(w)) if float(w) < 100 else None
            det_seen = True
            j += 1
            continue
        if not w.isalpha() and "'" not in w:
            break
        if w == "of" and words:
            if words[-1] in lx.PART_NOUNS:
                far_word = far_word or any(w in _FAR_WORDS for w in words)
                beyond = beyond or (words[-1] in _FAR_PARTS and far_word)
                side = _SIDE_PARTS.get(words[-1], side)
                words = []
                far_word = False
                j += 1
                continue
            # "a picture of a bicycle": the complement describes the object, it is not one.
            rest = _noun_phrase(t, j + 1)
            j = max(rest.end, j + 1)
            break
        if w in ("left", "right") and (det_seen or words) and nxt and _is_content(nxt):
            j += 1  # "the left door": the side is not part of the name
            continue
        if w in lx.PREPOSITION_WORDS or w in lx.NP_BREAKERS:
            break
        if words and (
            w in lx.DESCRIBING_WORDS
            or (
                w.endswith(("ing", "ed"))
                and w not in _ING_PASSAGES
                and (nxt in lx.PREPOSITION_WORDS or nxt in lx.DETERMINERS)
            )
        ):
            break
        if w in _ALL_VERBS:
            follower_breaks = (
                not nxt
                or nxt in lx.DETERMINERS
                or nxt in lx.PREPOSITION_WORDS
                or nxt in lx.NP_BREAKERS
                or nxt in _ALL_VERBS
                or not nxt.isalpha()
            )
            if w in lx.AMBIGUOUS_VERBS:
                # "the steps", "the tv stand", "end of": a noun unless an action clearly follows
                acts = nxt in lx.DETERMINERS or nxt in lx.PREPOSITION_WORDS or nxt in _ALL_VERBS
                if nxt == "of" or (w in _ING_PASSAGES and (det_seen or words)):
                    acts = False  # "the wide opening into the dining room": still the noun
                elif not (det_seen or words) and not start_is_noun:
                    break
                if words and acts:
                    break
            elif words or not det_seen or follower_breaks:
                break
        words.append(w)
        j += 1
    while (
        words and words[-1] in lx.NON_OBJECTS and not (len(words) > 1 and words[-1] in _PLACE_HEADS)
    ):
        words.pop()
    words = [w for w in words if len(w) > 1 or w.isdigit()]
    vague = (
        words and words[-1] in lx.NON_OBJECTS and not (len(words) > 1 and words[-1] in _PLACE_HEADS)
    )
    if not words or vague or words[-1] in _UNIT_NOT_OBJECT:
        return _Phrase(None, ordinal, count, False, False, max(j, i + 1))
    words = words[-3:]
    name = " ".join(words)
    head = words[-1]
    room = head in lx.ROOM_WORDS or name in lx.ROOM_WORDS or head.endswith("room")
    plural = head.endswith("s") and not head.endswith("ss") and head not in ("stairs", "glass")
    return _Phrase(name, ordinal, count, plural, room, max(j, i + 1), beyond, side)


def _ref(node: _Node, relation: Relation) -> ObjectRef:
    return ObjectRef(node.name, relation, node.ordinal, node.room, node.motion, node.side)


def _singular(name: str) -> str:
    words = name.split()
    head = words[-1]
    if head.endswith("ies") and len(head) > 4:
        head = head[:-3] + "y"
    elif head.endswith(("ches", "shes", "xes", "sses")):
        head = head[:-2]
    elif head.endswith("s") and not head.endswith("ss") and len(head) > 3:
        head = head[:-1]
    return " ".join([*words[:-1], head])


def _distance_at(t: list[str], i: int) -> tuple[float | None, int]:
    """A metric distance at token i ("3 meters", "ten feet", "a few steps"), in metres."""
    n = len(t)
    if i > 0 and t[i - 1] in ("the", "these", "those", "your", "this", "that"):
        return None, i
    start = i
    # "another 2 metres", "a further 3 metres", "an extra two meters": the amount follows
    if t[i] in ("a", "an") and i + 1 < n and t[i + 1] in _MORE_WORDS:
        i += 2
    elif t[i] in _MORE_WORDS or t[i] == "another":
        i += 1
    if i >= n:
        return None, start
    value, j = _number_at(t, i)
    w = t[i]
    if value is None:
        return None, start
    if not _NUMBER.match(w):
        if w in ("a", "an") and j < n and t[j] in ("few", "couple", "half"):
            value = lx.NUMBER_WORDS[t[j]]
            j += 1
        if w == "half" and j < n and t[j] in ("a", "an"):
            j += 1
        if j < n and t[j] == "of" and t[j - 1] in ("couple", "few"):
            j += 1
        if j < n and t[j] in ("or", "big", "small", "large"):
            j += 1
    if j < n and t[j] in _MORE_WORDS:
        j += 1
    if j < n and t[j] == "and" and j + 2 < n and t[j + 1] == "a" and t[j + 2] == "half":
        value += 0.5
        j += 3
    if j < n and t[j] in lx.UNIT_TO_M:
        metres = value * lx.UNIT_TO_M[t[j]]
        j += 1
        if j < n and t[j] in _MORE_WORDS:  # "2 metres more"
            j += 1
        if 0.0 < metres <= 500.0:
            return round(metres, 3), j
    return None, start


def _number_at(t: list[str], i: int) -> tuple[float | None, int]:
    """A number at token i: digits, or words ("ninety", "forty five"); (None, i) when none."""
    w = t[i]
    if _NUMBER.match(w):
        return float(w), i + 1
    if w not in lx.NUMBER_WORDS:
        return None, i
    value = float(lx.NUMBER_WORDS[w])
    nxt = t[i + 1] if i + 1 < len(t) else ""
    if 20 <= value < 100 and value % 10 == 0 and nxt in lx.NUMBER_WORDS:
        unit = lx.NUMBER_WORDS[nxt]
        if 1 <= unit <= 9 and unit == int(unit):
            return value + unit, i + 2
    return value, i + 1


# -- folding clauses into stages ------------------------------------------------------------------


def _fold(clauses: list[_Clause]) -> list[_Draft]:
    drafts: list[_Draft] = []
    pending_turn: float | None = None
    pending_unknown_turn = False
    pending_front: list[_Node] = []

    def direction_for(clause: _Clause, default: Direction) -> tuple[Direction, float | None]:
        nonlocal pending_turn, pending_unknown_turn
        if pending_turn is not None:
            result = _fold_turn(pending_turn)
        elif pending_unknown_turn:
            result = (Direction.UNKNOWN, None)
        elif clause.direction is not None:
            result = (clause.direction, _slight_turn(clause))
        else:
            result = (default, None)
        pending_turn, pending_unknown_turn = None, False
        return result

    def new_stage(clause: _Clause, nodes: list[_Node], default: Direction) -> None:
        nonlocal pending_front
        direction, turn = direction_for(clause, default)
        for node in pending_front:
            node.relation = node.relation or Relation.FRONT
        drafts.append(_Draft(direction, turn, clause.distance_m, [*pending_front, *nodes]))
        pending_front = []

    def attach(draft: _Draft, nodes: list[_Node], fallback: Relation) -> None:
        for node in nodes:
            if node.relation is None:
                node.relation = draft.nodes[-1].relation if draft.nodes else fallback
        draft.nodes.extend(nodes)

    for clause in clauses:
        kinds = clause.kinds
        displacement = bool(kinds & {"move", "task"}) or (
            "turn" in kinds and clause.moving_preposition
        )
        if not kinds or kinds == {"see"}:
            if clause.starts_with_preposition and clause.moving_preposition and clause.nodes:
                displacement = True
            else:
                if clause.nodes:
                    if drafts:
                        attach(drafts[-1], clause.nodes, Relation.NEAR)
                    else:
                        pending_front.extend(clause.nodes)
                if clause.distance_m is not None and drafts and drafts[-1].distance_m is None:
                    drafts[-1].distance_m = clause.distance_m
                continue
        previous = drafts[-1] if drafts else None
        if (
            clause.connector in ("until", "once")
            and previous is not None
            and (clause.connector == "until" or not previous.constrained)
            and pending_turn is None
            and not clause.turned
        ):
            _default_near(clause.nodes)
            attach(previous, clause.nodes, Relation.NEAR)
            if clause.distance_m is not None and previous.distance_m is None:
                previous.distance_m = clause.distance_m
            continue
        if "turn" in kinds and not displacement:
            arrival = [n for n in clause.nodes if n.role == "arrival"]
            front = [n for n in clause.nodes if n.role != "arrival"]
            if previous is not None:
                known = {n.name for n in previous.nodes}
                arrival = [n for n in arrival if n.name not in known]
            if arrival:
                _default_near(arrival)
                if previous is not None and not previous.constrained and pending_turn is None:
                    attach(previous, arrival, Relation.NEAR)
                else:
                    new_stage(_Clause("turn"), arrival, Direction.UNKNOWN)
            pending_front.extend(front)
            angle = clause.turn_deg
            if angle is None:
                pending_unknown_turn = pending_turn is None
            else:
                pending_turn = (pending_turn or 0.0) + angle
            continue
        if "turn" in kinds and displacement:
            angle = clause.turn_deg
            if angle is not None:
                pending_turn = (pending_turn or 0.0) + angle
            elif pending_turn is None:
                pending_unknown_turn = True
        if not displacement:
            # a stop (or wait) clause: a stage only when it names where to stop
            if not clause.nodes:
                if clause.distance_m is not None and previous is not None:
                    previous.distance_m = previous.distance_m or clause.distance_m
                continue
            _default_near(clause.nodes)
            if (
                previous is not None
                and not previous.constrained
                and pending_turn is None
                and (not pending_unknown_turn)
            ):
                attach(previous, clause.nodes, Relation.NEAR)
                continue
            new_stage(clause, clause.nodes, Direction.UNKNOWN)
            continue
        _default_near(clause.nodes)
        only_destinations = bool(clause.nodes) and all(
            n.relation is Relation.NEAR for n in clause.nodes
        )
        default = Direction.UNKNOWN if ("task" in kinds or only_destinations) else Direction.FRONT
        if (
            previous is not None
            and not previous.nodes
            and previous.distance_m is None
            and pending_turn is None
            and not pending_unknown_turn
            and clause.direction in (None, previous.direction)
            and "task" not in kinds
        ):
            # "walk forward and go through the door": one displacement said twice
            previous.nodes.extend(clause.nodes)
            previous.distance_m = clause.distance_m
            continue
        new_stage(clause, clause.nodes, default)
    if pending_front and drafts:
        for node in pending_front:
            node.relation = node.relation or Relation.FRONT
        drafts[-1].nodes.extend(pending_front)
    if drafts and (pending_turn is not None or pending_unknown_turn):
        turn = "" if pending_turn is None else f" ({pending_turn:+.0f} deg)"
        log.warning(
            "the instruction ends with a turn%s and no movement after it: waypoints are "
            "positions, so the final turn is left out",
            turn,
        )
    return drafts


def _slight_turn(clause: _Clause) -> float | None:
    """ "walk slightly left": the side's half angle; None for any other direction."""
    if not clause.slight:
        return None
    return {Direction.LEFT: 45.0, Direction.RIGHT: -45.0}.get(clause.direction or Direction.FRONT)


def _default_near(nodes: list[_Node]) -> None:
    for node in nodes:
        if node.relation is None:
            node.relation = Relation.NEAR


def _fold_turn(angle_deg: float) -> tuple[Direction, float | None]:
    """Accumulated rotation (deg, left +) -> coarse direction and the exact turn when it differs."""
    a = (angle_deg + 180.0) % 360.0 - 180.0
    if a == -180.0:
        a = 180.0
    exact = {0.0: Direction.FRONT, 90.0: Direction.LEFT, -90.0: Direction.RIGHT}
    if a in exact:
        return exact[a], None
    if a == 180.0:
        return Direction.BACK, None
    if abs(a) <= 30.0:
        return Direction.FRONT, a
    if abs(a) >= 150.0:
        return Direction.BACK, a
    return (Direction.LEFT if a > 0 else Direction.RIGHT), a


def _finish(draft: _Draft) -> Stage:
    nodes: list[ObjectRef] = []
    seen: set[tuple[str, Relation, int | None]] = set()
    weave_budget = 2
    weave = [n for n in draft.nodes if n.relation is Relation.WEAVE]
    if len(weave) < 2:
        weave_budget = 0
    for node in draft.nodes:
        relation = node.relation or Relation.NEAR
        if relation is Relation.WEAVE:
            if weave_budget == 0:
                relation = Relation.NEAR
            else:
                weave_budget -= 1
                nodes.append(_ref(node, relation))
                continue
        key = (node.name, relation, node.ordinal)
        if key in seen:
            continue
        seen.add(key)
        nodes.append(_ref(node, relation))
    return Stage(draft.direction, tuple(nodes), draft.distance_m, draft.turn_deg)
