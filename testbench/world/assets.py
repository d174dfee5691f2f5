"""The asset library catalogue: every object class a scenario may place, as pure data.

Sizes are [length along the object's yaw, depth, height] in metres; the object's front (the
seat side of a sofa, the screen of a tv, the doors of a cabinet) faces its local +y, that is
yaw + 90 degrees in the world. Colours are RGB in 0..1. `base_z_m` is the height of the
object's bottom above the floor (a picture hangs on a wall), so it occupies
[base_z_m, base_z_m + height] in z.
"""

from __future__ import annotations

import difflib
import enum
from collections.abc import Iterator
from dataclasses import dataclass

Vec3 = tuple[float, float, float]

DOOR_FRAME_POST_M = 0.08  # width of each post of a door frame, inside its length
DOOR_HEIGHT_M = 2.1  # clear height of a doorway (capped at the wall's height)


class Shape(str, enum.Enum):
    """How the world builder models a class; every shape fits its [length, depth, height] box."""

    BOX = "box"  # one solid box
    TABLE_WITH_LEGS = "table_with_legs"  # a top slab on four legs
    CHAIR = "chair"  # seat on legs with a backrest along the back (local -y) edge
    CYLINDER = "cylinder"  # upright cylinder, elliptic if length != depth
    FLAT = "flat"  # a thin slab (rug on the floor, picture on a wall)
    TV_ON_STAND = "tv_on_stand"  # a low stand box with a screen on top
    DOOR_FRAME = "door_frame"  # two posts (DOOR_FRAME_POST_M) and a lintel; opening between
    STAIRS = "stairs"  # steps rising along local +y


@dataclass(frozen=True)
class AssetClass:
    """One object class of the asset library.

    `label` is what the simulated detector reports; `synonyms` are other words people use for
    it in instructions (lower case), for label matchers. `blocks_motion` says whether the
    object is an obstacle for the ground-truth occupancy grid and the start check.
    """

    name: str
    size_m: Vec3
    color_rgb: Vec3
    label: str
    synonyms: tuple[str, ...]
    shape: Shape
    blocks_motion: bool = True
    base_z_m: float = 0.0

    @property
    def z_range_m(self) -> tuple[float, float]:
        """(bottom, top) of the default-sized object above the floor, metres."""
        return (self.base_z_m, self.base_z_m + self.size_m[2])

    @property
    def words(self) -> tuple[str, ...]:
        """Every word naming this class: its label, its class name spelled out, its synonyms."""
        spelled = self.name.replace("_", " ")
        out = [self.label]
        for word in (spelled, *self.synonyms):
            if word not in out:
                out.append(word)
        return tuple(out)


# Why some flags are what they are:
# - door: the frame's posts sit in the wall beside the clear opening, so the frame itself adds
#   no obstacle; the open leaf panel (layout.DoorLeaf) is an obstacle of its own.
# - rug: 1 cm high, below any obstacle height; the robot drives over it.
# - picture: hangs on a wall from 1.3 m, above the robot's full height (1.0 m): not an obstacle.
# - tv: stands on a low stand (part of the asset, 0.5 m) that blocks the floor.
_CLASSES: tuple[AssetClass, ...] = (
    AssetClass(
        "door",
        (0.9, 0.14, 2.1),
        (0.55, 0.38, 0.22),
        "door",
        ("doorway", "door frame", "entrance", "exit", "entry", "opening"),
        Shape.DOOR_FRAME,
        blocks_motion=False,
    ),
    AssetClass(
        "chair",
        (0.5, 0.5, 0.9),
        (0.45, 0.30, 0.20),
        "chair",
        ("seat", "stool", "dining chair", "office chair", "kitchen chair"),
        Shape.CHAIR,
    ),
    AssetClass(
        "armchair",
        (0.85, 0.85, 0.9),
        (0.35, 0.45, 0.60),
        "armchair",
        ("sofa chair", "arm chair", "easy chair", "recliner", "lounge chair", "club chair"),
        Shape.BOX,
    ),
    AssetClass(
        "table",
        (1.4, 0.8, 0.75),
        (0.60, 0.42, 0.25),
        "table",
        ("dining table", "coffee table", "kitchen table", "side table", "end table"),
        Shape.TABLE_WITH_LEGS,
    ),
    AssetClass(
        "desk",
        (1.2, 0.6, 0.75),
        (0.50, 0.36, 0.24),
        "desk",
        ("writing desk", "office desk", "computer desk", "workstation", "work desk"),
        Shape.TABLE_WITH_LEGS,
    ),
    AssetClass(
        "sofa",
        (2.0, 0.9, 0.85),
        (0.30, 0.35, 0.55),
        "sofa",
        ("couch", "settee", "loveseat", "love seat", "divan"),
        Shape.BOX,
    ),
    AssetClass(
        "bed",
        (2.0, 1.6, 0.55),
        (0.85, 0.85, 0.92),
        "bed",
        ("double bed", "single bed", "mattress", "bunk bed"),
        Shape.BOX,
    ),
    AssetClass(
        "cabinet",
        (0.8, 0.45, 0.9),
        (0.70, 0.62, 0.50),
        "cabinet",
        ("cupboard", "dresser", "chest of drawers", "drawers", "sideboard", "wardrobe", "closet"),
        Shape.BOX,
    ),
    AssetClass(
        "bookshelf",
        (0.9, 0.35, 1.9),
        (0.45, 0.32, 0.22),
        "bookshelf",
        ("bookcase", "book shelf", "shelf", "shelves", "shelving unit"),
        Shape.BOX,
    ),
    AssetClass(
        "refrigerator",
        (0.7, 0.7, 1.8),
        (0.92, 0.92, 0.94),
        "refrigerator",
        ("fridge", "freezer", "icebox", "fridge freezer"),
        Shape.BOX,
    ),
    AssetClass(
        "counter",
        (1.8, 0.6, 0.9),
        (0.78, 0.76, 0.72),
        "counter",
        ("countertop", "kitchen counter", "worktop", "kitchen island", "island", "bar"),
        Shape.BOX,
    ),
    AssetClass(
        "sink",
        (0.6, 0.5, 0.9),
        (0.90, 0.90, 0.90),
        "sink",
        ("washbasin", "wash basin", "basin", "vanity", "kitchen sink"),
        Shape.BOX,
    ),
    AssetClass(
        "toilet",
        (0.4, 0.7, 0.8),
        (0.96, 0.96, 0.96),
        "toilet",
        ("loo", "wc", "lavatory", "commode", "toilet bowl"),
        Shape.BOX,
    ),
    AssetClass(
        "bathtub",
        (1.7, 0.75, 0.55),
        (0.95, 0.95, 0.97),
        "bathtub",
        ("bath", "tub", "bath tub"),
        Shape.BOX,
    ),
    AssetClass(
        "tv",
        (1.2, 0.45, 1.2),
        (0.10, 0.10, 0.12),
        "tv",
        ("television", "tv set", "telly", "tv screen", "flat screen"),
        Shape.TV_ON_STAND,
    ),
    AssetClass(
        "plant",
        (0.5, 0.5, 1.0),
        (0.20, 0.55, 0.25),
        "plant",
        ("potted plant", "houseplant", "house plant", "flower pot", "flowers", "pot plant"),
        Shape.CYLINDER,
    ),
    AssetClass(
        "lamp",
        (0.4, 0.4, 1.6),
        (0.95, 0.85, 0.55),
        "lamp",
        ("floor lamp", "standing lamp", "light", "lampshade"),
        Shape.CYLINDER,
    ),
    AssetClass(
        "trash_can",
        (0.35, 0.35, 0.6),
        (0.35, 0.38, 0.40),
        "trash can",
        ("bin", "trash bin", "garbage can", "wastebasket", "waste bin", "rubbish bin", "dustbin"),
        Shape.CYLINDER,
    ),
    AssetClass(
        "fireplace",
        (1.5, 0.5, 1.1),
        (0.55, 0.30, 0.25),
        "fireplace",
        ("fire place", "hearth", "mantel", "mantelpiece", "chimney"),
        Shape.BOX,
    ),
    AssetClass(
        "piano",
        (1.5, 0.6, 1.25),
        (0.08, 0.08, 0.08),
        "piano",
        ("upright piano", "grand piano", "keyboard"),
        Shape.BOX,
    ),
    AssetClass(
        "rug",
        (2.0, 1.4, 0.01),
        (0.65, 0.25, 0.25),
        "rug",
        ("carpet", "mat", "doormat", "runner"),
        Shape.FLAT,
        blocks_motion=False,
    ),
    AssetClass(
        "picture",
        (0.6, 0.03, 0.45),
        (0.80, 0.70, 0.40),
        "picture",
        ("painting", "photo", "photograph", "poster", "artwork", "portrait", "picture frame"),
        Shape.FLAT,
        blocks_motion=False,
        base_z_m=1.3,
    ),
    AssetClass(
        "staircase",
        (1.0, 3.0, 2.5),
        (0.62, 0.55, 0.48),
        "staircase",
        ("stairs", "stairway", "steps", "stair", "stairwell"),
        Shape.STAIRS,
    ),
)


@dataclass(frozen=True)
class AssetCatalogue:
    """An immutable set of asset classes, looked up by class name."""

    classes: tuple[AssetClass, ...]

    def __post_init__(self) -> None:
        names = [c.name for c in self.classes]
        if len(set(names)) != len(names):
            raise ValueError("asset class names must be unique")

    def __iter__(self) -> Iterator[AssetClass]:
        return iter(self.classes)

    def __contains__(self, name: object) -> bool:
        return any(c.name == name for c in self.classes)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.classes)

    @property
    def labels(self) -> tuple[str, ...]:
        return tuple(c.label for c in self.classes)

    def get(self, name: str) -> AssetClass:
        """The class called `name`; KeyError (with a suggestion) if there is none."""
        for c in self.classes:
            if c.name == name:
                return c
        raise KeyError(f"unknown object class '{name}'{self.suggestion(name)}")

    def suggestion(self, name: str) -> str:
        """' (did you mean 'X'?)' for the closest class name or synonym, or ''."""
        hint = self.closest(name)
        return f" (did you mean '{hint}'?)" if hint else ""

    def closest(self, name: str) -> str | None:
        """The class name nearest to `name`, also trying labels and synonyms (fridge)."""
        key = name.strip().lower()
        by_word = self.word_index()
        if key in by_word:
            return by_word[key]
        spelled = key.replace(" ", "_")
        hit = difflib.get_close_matches(spelled, list(self.names), n=1, cutoff=0.6)
        if hit:
            return hit[0]
        word_hit = difflib.get_close_matches(key, list(by_word), n=1, cutoff=0.75)
        return by_word[word_hit[0]] if word_hit else None

    def word_index(self) -> dict[str, str]:
        """Every word (label, spelled name, synonym) -> class name, for label matchers."""
        index: dict[str, str] = {}
        for c in self.classes:
            for word in c.words:
                index.setdefault(word, c.name)
        return index

    def by_label(self, label: str) -> AssetClass:
        """The class whose detector label is `label`; KeyError if none."""
        for c in self.classes:
            if c.label == label:
                return c
        raise KeyError(f"no asset class has the label '{label}'")


DEFAULT_CATALOGUE = AssetCatalogue(_CLASSES)


def default_catalogue() -> AssetCatalogue:
    """The asset library every scenario of format testbench/v1 uses."""
    return DEFAULT_CATALOGUE
