"""What `testbench generate` can be asked for: the options, their checks and the named splits."""

from __future__ import annotations

import re
from dataclasses import dataclass

from testbench.errors import BadInputError

STYLES = ("mixed", "stepwise", "landmark", "metric", "goal")
MIN_ROOMS, MAX_ROOMS = 2, 8
MAX_SCENARIOS = 100_000


@dataclass(frozen=True)
class Split:
    """A named set: its seed and its size. Scenario k of a split is the same at any size."""

    name: str
    seed: int
    n: int
    purpose: str


# The protocol of docs/generalization.md: tune on dev freely; run test only to measure.
SPLITS = {
    "dev": Split("dev", 1, 200, "tuned on freely"),
    "test": Split("test", 1000, 200, "run only to measure a change, never to choose"),
}


class GenerateError(BadInputError):
    """Options the generator cannot use (exit 2)."""


@dataclass(frozen=True)
class GenerateOptions:
    """How a set is generated; every scenario depends on these, its set's seed and its index.

    rooms_min/rooms_max: rooms per building, a hallway counting as one room (an L-shaped one
    too). style: how instructions are written (see STYLES). detector_preset: written into
    each file as sensors.detector.preset when the scenario format has that key.
    """

    rooms_min: int = MIN_ROOMS
    rooms_max: int = MAX_ROOMS
    style: str = "mixed"
    detector_preset: str | None = None

    def __post_init__(self) -> None:
        if not MIN_ROOMS <= self.rooms_min <= self.rooms_max <= MAX_ROOMS:
            raise GenerateError(
                f"rooms {self.rooms_min}-{self.rooms_max}: a building has between "
                f"{MIN_ROOMS} and {MAX_ROOMS} rooms (MIN-MAX with MIN <= MAX)"
            )
        if self.style not in STYLES:
            raise GenerateError(f"unknown style '{self.style}'; known: {', '.join(STYLES)}")


def parse_rooms(text: str) -> tuple[int, int]:
    """'3-6' -> (3, 6); '4' -> (4, 4); GenerateError otherwise."""
    match = re.fullmatch(r"\s*(\d+)\s*(?:-\s*(\d+)\s*)?", text)
    if match is None:
        raise GenerateError(f"--rooms '{text}': expected MIN-MAX (e.g. 2-8) or one number")
    lo = int(match.group(1))
    hi = int(match.group(2)) if match.group(2) is not None else lo
    if not MIN_ROOMS <= lo <= hi <= MAX_ROOMS:
        raise GenerateError(
            f"--rooms '{text}': MIN-MAX with {MIN_ROOMS} <= MIN <= MAX <= {MAX_ROOMS}"
        )
    return lo, hi


def check_count(n: int, seed: int) -> None:
    if not 1 <= n <= MAX_SCENARIOS:
        raise GenerateError(f"--n {n}: between 1 and {MAX_SCENARIOS} scenarios")
    if seed < 0:
        raise GenerateError(f"--seed {seed}: a seed is an integer >= 0")


def scenario_name(seed: int, index: int) -> str:
    """The scenario's name and file stem: derived from its set's seed and its index."""
    return f"gen_s{seed}_{index:04d}"
