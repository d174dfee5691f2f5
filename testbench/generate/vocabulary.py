"""Words for rooms, objects, turns and numbers, as people use them in written directions.

Object words are drawn only from the asset library's own words for each class (its label,
class name and synonyms: testbench.world.assets), so every word resolves to the class meant;
a word that fits one kind of instance (a wardrobe is a tall cabinet, a coffee table a low one)
is used only for that kind.
"""

from __future__ import annotations

from testbench.generate.draw import Draw
from testbench.generate.furnish import Item

ROOM_WORDS: dict[str, tuple[str, ...]] = {
    "hallway": ("hallway", "corridor", "hall"),
    "living_room": ("living room", "lounge", "sitting room"),
    "kitchen": ("kitchen",),
    "dining_room": ("dining room",),
    "bedroom": ("bedroom",),
    "bathroom": ("bathroom",),
    "study": ("study",),
    "office": ("office",),
    "meeting_room": ("meeting room", "conference room"),
    "entrance_hall": ("entrance hall", "foyer", "entryway"),
    "lobby": ("lobby", "reception area"),
    "open_plan": ("living area", "open-plan living area", "open-plan room"),
}

_OBJECT_WORDS: dict[str, tuple[str, ...]] = {
    "sofa": ("sofa", "couch", "settee"),
    "armchair": ("armchair", "easy chair"),
    "table": ("table",),
    "desk": ("desk", "work desk"),
    "bed": ("bed",),
    "cabinet": ("cabinet", "cupboard"),
    "bookshelf": ("bookshelf", "bookcase", "shelves"),
    "refrigerator": ("fridge", "refrigerator", "fridge freezer"),
    "counter": ("counter", "worktop"),
    "sink": ("sink",),
    "toilet": ("toilet",),
    "bathtub": ("bathtub", "bath", "tub"),
    "tv": ("tv", "television"),
    "plant": ("plant", "potted plant", "houseplant"),
    "lamp": ("lamp", "floor lamp", "standing lamp"),
    "trash_can": ("bin", "trash can", "wastebasket", "rubbish bin"),
    "fireplace": ("fireplace", "hearth"),
    "piano": ("piano", "upright piano"),
    "rug": ("rug", "carpet"),
    "picture": ("picture", "painting", "poster"),
    "chair": ("chair",),
    "staircase": ("stairs", "staircase"),
}

ORDINALS = ("first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth")
ORDINAL_DIGITS = ("1st", "2nd", "3rd", "4th", "5th", "6th", "7th", "8th")
NUMBER_WORDS = ("zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine",
                "ten", "eleven", "twelve")


def room_words(use: str, uses_in_building: set[str]) -> tuple[str, ...]:
    """Words for a room of `use`; "hall" names a hallway only where no entrance hall is."""
    words = ROOM_WORDS[use]
    if use == "hallway" and "entrance_hall" in uses_in_building:
        words = tuple(w for w in words if w != "hall")
    return words


def uses_named(word: str) -> set[str]:
    """Every room use a word can name (for uniqueness: "hall" may mean either hall)."""
    out = {use for use, words in ROOM_WORDS.items() if word in words}
    if word == "hall":
        out.add("entrance_hall")
    return out


def object_words(item: Item, room_use: str) -> tuple[str, ...]:
    """Words for one object, by its class and, where it matters, its kind and room."""
    words = list(_OBJECT_WORDS[item.cls])
    length, depth, height = item.dims
    if item.cls == "table":
        if height <= 0.5:
            words.append("coffee table")
        elif room_use in ("dining_room",):
            words.append("dining table")
        elif room_use == "kitchen":
            words.append("kitchen table")
    elif item.cls == "cabinet":
        if height >= 1.8:
            words = ["wardrobe", "cabinet"]
        elif room_use == "bedroom" and height >= 0.75:
            words += ["chest of drawers", "dresser"]
        elif room_use == "dining_room" and length >= 1.2:
            words.append("sideboard")
    elif item.cls == "bed":
        words.append("double bed" if depth >= 1.4 else "single bed")
    elif item.cls == "sink":
        if room_use == "bathroom":
            words += ["washbasin", "basin"]
        elif room_use in ("kitchen", "open_plan"):
            words.append("kitchen sink")
    elif item.cls == "counter" and room_use in ("kitchen", "open_plan"):
        words.append("kitchen counter")
    elif item.cls == "desk" and room_use == "office":
        words.append("office desk")
    return tuple(words)


def number(draw: Draw, n: int) -> str:
    """A count of metres as people write it: a digit or a word."""
    if n < len(NUMBER_WORDS) and draw.chance(0.4):
        return NUMBER_WORDS[n]
    return str(n)


def metres(draw: Draw, n: int) -> str:
    unit = draw.weighted([("metres", 4), ("meters", 3), ("m", 1)])
    if n == 1 and unit != "m":
        unit = unit[:-1]
    if unit == "m":
        return f"{n}m" if draw.chance(0.5) else f"{n} m"
    return f"{number(draw, n)} {unit}"


def ordinal(draw: Draw, n: int) -> str:
    return ORDINAL_DIGITS[n - 1] if draw.chance(0.15) else ORDINALS[n - 1]
