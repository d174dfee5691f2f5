"""Seeded random draws for the generator, stable across runs, machines and Python versions.

Each scenario of a set owns independent streams ("building", "furniture", "route", "words"),
seeded from the set's seed, the scenario's index and the stream's name with CRC-32, so scenario
k is the same whatever the set's size and one stream's draws never shift another's. Only
`random.Random.random()` (Mersenne Twister, whose output Python guarantees) is used; every
other draw is derived from it here.
"""

from __future__ import annotations

import math
import random
import zlib
from collections.abc import Sequence
from typing import TypeVar

T = TypeVar("T")


def stream_seed(*parts: object) -> int:
    """A 31-bit seed from the parts' text (CRC-32), e.g. stream_seed(1, 17, "building")."""
    return zlib.crc32("/".join(str(p) for p in parts).encode()) & 0x7FFFFFFF


class Draw:
    """One random stream: uniform numbers, integers, choices, all from random()."""

    def __init__(self, seed: int) -> None:
        self._random = random.Random(seed)

    def unit(self) -> float:
        """A number in [0, 1)."""
        return self._random.random()

    def uniform(self, lo: float, hi: float) -> float:
        return lo + (hi - lo) * self.unit()

    def step(self, lo: float, hi: float, step_m: float) -> float:
        """A multiple of step_m in [lo, hi] (both ends included when they are multiples)."""
        first = math.ceil(lo / step_m - 1e-9)
        last = math.floor(hi / step_m + 1e-9)
        if last < first:
            return round(lo / step_m) * step_m
        return round(self.integer(first, last) * step_m, 6)

    def integer(self, lo: int, hi: int) -> int:
        """An integer in [lo, hi], both included."""
        return lo + min(int(self.unit() * (hi - lo + 1)), hi - lo)

    def chance(self, probability: float) -> bool:
        return self.unit() < probability

    def choice(self, options: Sequence[T]) -> T:
        if not options:
            raise ValueError("choice from an empty sequence")
        return options[self.integer(0, len(options) - 1)]

    def weighted(self, options: Sequence[tuple[T, float]]) -> T:
        """One of the options, each (value, weight) with probability weight / total."""
        total = sum(w for _, w in options)
        x = self.unit() * total
        for value, weight in options:
            x -= weight
            if x < 0:
                return value
        return options[-1][0]

    def shuffled(self, items: Sequence[T]) -> list[T]:
        out = list(items)
        for i in range(len(out) - 1, 0, -1):
            j = self.integer(0, i)
            out[i], out[j] = out[j], out[i]
        return out
