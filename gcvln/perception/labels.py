"""Lexical label matching: synonyms, plurals and head nouns, no model needed.

"couch" in an instruction and "sofa" from the detector name the same thing; "kitchen counters"
reduces to its head noun "counter"; "armchair" is a kind of "chair": related (a score between 0
and the threshold) but not a match, since the world tells the two classes apart.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping

# Canonical class -> phrases meaning it (lower case, singular). The canonical names are the
# testbench world's object classes.
SYNONYMS: Mapping[str, tuple[str, ...]] = {
    "door": (
        "door frame",
        "entry",
        "opening",
        "doorway",
        "entrance",
        "entryway",
        "front door",
        "exit",
    ),
    "chair": ("seat", "stool", "dining chair", "office chair"),
    "armchair": ("sofa chair", "arm chair", "recliner", "easy chair", "lounge chair", "club chair"),
    "table": ("dining table", "coffee table", "side table", "end table", "kitchen table"),
    "desk": ("writing desk", "office desk", "work desk", "workstation"),
    "sofa": ("couch", "settee", "loveseat", "love seat", "sectional", "divan"),
    "bed": ("bunk", "double bed", "mattress", "bedstead"),
    "cabinet": (
        "sideboard",
        "cupboard",
        "wardrobe",
        "closet",
        "dresser",
        "chest of drawers",
        "drawers",
    ),
    "bookshelf": (
        "shelving unit",
        "bookcase",
        "book shelf",
        "shelf",
        "shelves",
        "shelving",
        "book case",
    ),
    "refrigerator": ("fridge", "freezer", "icebox", "ice box"),
    "counter": (
        "countertop",
        "counter top",
        "kitchen counter",
        "worktop",
        "island",
        "kitchen island",
        "bar",
    ),
    "sink": ("basin", "washbasin", "wash basin", "vanity"),
    "toilet": ("toilet bowl", "wc", "lavatory", "commode", "loo"),
    "bathtub": ("tub", "bath", "bath tub", "jacuzzi"),
    "tv": ("television", "tv set", "television set", "telly", "monitor", "screen", "tv screen"),
    "plant": (
        "potted plant",
        "houseplant",
        "house plant",
        "flower",
        "flowers",
        "flower pot",
        "plant pot",
        "tree",
    ),
    "lamp": ("floor lamp", "table lamp", "light", "lampshade", "lamp shade"),
    "trash_can": (
        "trash can",
        "trashcan",
        "bin",
        "garbage can",
        "garbage bin",
        "waste bin",
        "wastebasket",
        "waste basket",
        "dustbin",
        "rubbish bin",
    ),
    "fireplace": ("fire place", "hearth", "mantel", "mantelpiece", "chimney"),
    "piano": ("keyboard", "grand piano", "upright piano"),
    "rug": ("carpet", "mat", "doormat", "runner"),
    "picture": (
        "painting",
        "photo",
        "photograph",
        "portrait",
        "poster",
        "artwork",
        "frame",
        "picture frame",
        "print",
    ),
    "staircase": (
        "stairwell",
        "stairs",
        "stair",
        "stairway",
        "steps",
        "staircase",
        "flight of stairs",
    ),
}

# Kinds of a broader class: (narrow, broad) pairs that match with a lower score.
HYPERNYMS: Mapping[str, str] = {"armchair": "chair", "desk": "table"}

# Different classes that look or serve alike (a couch and an armchair): a low score, far below
# the threshold, so they never match; a detector model uses it for how often one is mistaken
# for the other.
RELATED: frozenset[frozenset[str]] = frozenset(
    frozenset(pair)
    for pair in (
        ("sofa", "armchair"),
        ("sofa", "bed"),
        ("cabinet", "bookshelf"),
        ("cabinet", "refrigerator"),
        ("counter", "table"),
        ("counter", "desk"),
        ("sink", "bathtub"),
        ("tv", "picture"),
        ("table", "chair"),
    )
)

_STOP_WORDS = frozenset(
    [
        "a",
        "an",
        "the",
        "this",
        "that",
        "these",
        "those",
        "some",
        "any",
        "of",
        "to",
        "in",
        "on",
        "at",
        "by",
        "with",
        "its",
        "their",
        "his",
        "her",
        "my",
        "our",
        "your",
        "big",
        "small",
        "large",
        "little",
        "tall",
        "short",
        "white",
        "black",
        "brown",
        "red",
        "blue",
        "green",
        "grey",
        "gray",
        "wooden",
        "wood",
        "metal",
        "glass",
        "leather",
    ]
)
_IRREGULAR = {
    "shelves": "shelf",
    "knives": "knife",
    "people": "person",
    "feet": "foot",
    "leaves": "leaf",
    "stairs": "stair",
    "drawers": "drawer",
    "glasses": "glass",
    "sofas": "sofa",
}


def singular(word: str) -> str:
    """A crude English singular that is right for household nouns."""
    if word in _IRREGULAR:
        return _IRREGULAR[word]
    if len(word) <= 3 or word.endswith(("ss", "us", "is", "ous")):
        return word
    if word.endswith("ies") and len(word) > 4:
        return word[:-3] + "y"
    if word.endswith(("ches", "shes", "xes", "zes", "sses")):
        return word[:-2]
    if word.endswith("s"):
        return word[:-1]
    return word


def normalise(text: str) -> str:
    """Lower case, underscores and hyphens as spaces, no determiners or colours, singular words."""
    words = re.findall(r"[a-z0-9]+", text.lower().replace("_", " ").replace("-", " "))
    kept = [singular(w) for w in words if w not in _STOP_WORDS]
    return " ".join(kept) if kept else " ".join(singular(w) for w in words)


def _build_index(synonyms: Mapping[str, Iterable[str]]) -> dict[str, str]:
    index: dict[str, str] = {}
    for canonical, phrases in synonyms.items():
        index[normalise(canonical)] = canonical
        for phrase in phrases:
            index.setdefault(normalise(phrase), canonical)
    return index


class LexicalMatcher:
    """LabelMatcher from a synonym table: 1.0 same class, `hypernym_score` for a kind of it
    (armchair vs chair; below the threshold by default), `head_score` when only the head nouns
    agree, `related_score` for related classes (sofa vs armchair), else 0."""

    def __init__(
        self,
        synonyms: Mapping[str, Iterable[str]] | None = None,
        hypernyms: Mapping[str, str] | None = None,
        threshold: float = 0.7,
        hypernym_score: float = 0.6,
        head_score: float = 0.8,
        related_score: float = 0.4,
    ) -> None:
        self._index = _build_index(SYNONYMS if synonyms is None else synonyms)
        self._hypernyms = dict(HYPERNYMS if hypernyms is None else hypernyms)
        self.threshold = threshold
        self.hypernym_score = hypernym_score
        self.head_score = head_score
        self.related_score = related_score

    def canonical(self, name: str) -> str:
        """The class a name refers to: the whole phrase, else its head noun (last word)."""
        norm = normalise(name)
        if norm in self._index:
            return self._index[norm]
        words = norm.split()
        # Longest known suffix: "big kitchen counter" -> "kitchen counter" -> counter.
        for i in range(1, len(words)):
            tail = " ".join(words[i:])
            if tail in self._index:
                return self._index[tail]
        return norm

    def similarity(self, instruction_name: str, detector_label: str) -> float:
        a, b = self.canonical(instruction_name), self.canonical(detector_label)
        if a == b:
            return 1.0
        if self._hypernyms.get(a) == b or self._hypernyms.get(b) == a:
            return self.hypernym_score
        head_a, head_b = a.split()[-1:], b.split()[-1:]
        if head_a and head_a == head_b:
            return self.head_score
        if frozenset((a, b)) in RELATED:
            return self.related_score
        return 0.0

    def matches(self, instruction_name: str, detector_label: str) -> bool:
        return self.similarity(instruction_name, detector_label) >= self.threshold
