"""The asset catalogue covers every class of the format page with usable data."""

from __future__ import annotations

import pytest

from testbench.world.assets import Shape, default_catalogue

FORMAT_PAGE_CLASSES = [
    "door",
    "chair",
    "armchair",
    "table",
    "desk",
    "sofa",
    "bed",
    "cabinet",
    "bookshelf",
    "refrigerator",
    "counter",
    "sink",
    "toilet",
    "bathtub",
    "tv",
    "plant",
    "lamp",
    "trash_can",
    "fireplace",
    "piano",
    "rug",
    "picture",
    "staircase",
]


def test_every_class_of_the_format_page_is_in_the_catalogue() -> None:
    assert sorted(default_catalogue().names) == sorted(FORMAT_PAGE_CLASSES)


@pytest.mark.parametrize("name", FORMAT_PAGE_CLASSES)
def test_class_data_is_plausible(name: str) -> None:
    cls = default_catalogue().get(name)
    length, depth, height = cls.size_m
    assert 0.0 < length <= 3.0 and 0.0 < depth <= 3.0 and 0.0 < height <= 2.6
    assert all(0.0 <= c <= 1.0 for c in cls.color_rgb)
    assert cls.label and isinstance(cls.shape, Shape)
    assert all(s == s.lower() for s in cls.synonyms)


def test_flat_and_hanging_things_do_not_block_the_floor() -> None:
    cat = default_catalogue()
    assert not cat.get("rug").blocks_motion
    assert not cat.get("picture").blocks_motion
    assert cat.get("picture").z_range_m[0] > 1.0  # above the robot's full height
    assert cat.get("tv").blocks_motion and cat.get("sofa").blocks_motion


def test_synonyms_name_one_class_each() -> None:
    words = [w for cls in default_catalogue() for w in cls.words]
    assert len(words) == len(set(words))


@pytest.mark.parametrize(
    ("word", "cls"),
    [
        ("couch", "sofa"),
        ("fridge", "refrigerator"),
        ("television", "tv"),
        ("sofa chair", "armchair"),
        ("trash can", "trash_can"),
        ("chiar", "chair"),
    ],
)
def test_words_and_typos_resolve_to_classes(word: str, cls: str) -> None:
    assert default_catalogue().closest(word) == cls


def test_unknown_class_lookup_suggests() -> None:
    with pytest.raises(KeyError, match="did you mean 'sofa'"):
        default_catalogue().get("sofaa")
