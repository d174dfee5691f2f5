"""Solving an object node: the caller's object instances that satisfy every parent constraint.

No objective (paper): candidates are filtered by label, by distance from the stage's start
(r_max, as waypoints) and by min(c) >= 0 for every constraint from the node's parents, then
ordered by constraint score (sum of sum(c)), agreement with the stage's direction (what ranks
the type 4 searches of near/pass/weave objects), detection confidence and sightings.
An ordinal ("the second door") sorts the node's candidates (label and range, before the
constraints) by signed distance along the stage's direction and puts the n-th first, if it
satisfies the constraints; with fewer than n candidates the n-th is not seen yet: no solution.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from gcvln.config import AgentConfig
from gcvln.graph.library import XY, BoundConstraint

log = logging.getLogger(__name__)

LabelMatch = Callable[[str, str], bool]
"""(instruction name, detector label) -> whether the label names the object."""


@dataclass(frozen=True)
class ObjectCandidate:
    """An object instance on the caller's map: centroid (map frame, m), label, confidence."""

    xy: XY
    label: str
    confidence: float = 1.0
    sightings: int = 1
    instance_id: str | int | None = None


@dataclass(frozen=True)
class ObjectSolution:
    """A candidate accepted for an object node, with its constraint score and alignment."""

    candidate: ObjectCandidate
    score: float
    alignment: float

    @property
    def xy(self) -> XY:
        return self.candidate.xy

    def to_json(self) -> dict[str, Any]:
        c = self.candidate
        return {
            "xy": [round(c.xy[0], 4), round(c.xy[1], 4)],
            "label": c.label,
            "instance_id": c.instance_id,
            "confidence": round(c.confidence, 4),
            "score": round(self.score, 4),
        }


def _exact(name: str, label: str) -> bool:
    return " ".join(name.lower().split()) == " ".join(label.lower().split())


def _as_match(matcher: Any) -> LabelMatch:
    if matcher is None:
        return _exact
    if hasattr(matcher, "matches"):
        return matcher.matches
    if callable(matcher):
        return matcher
    raise TypeError("matcher must be a LabelMatcher, a callable (name, label) -> bool or None")


def solve_object(
    name: str,
    constraints: Sequence[BoundConstraint],
    candidates: Sequence[ObjectCandidate],
    origin_xy: XY,
    config: AgentConfig,
    direction_rad: float | None = None,
    ordinal: int | None = None,
    matcher: LabelMatch | Any = None,
) -> list[ObjectSolution]:
    """Up to config.max_solutions object solutions, best first; [] when none qualifies.

    name: the node's object name ("door"); origin_xy: the stage's start (the search parent);
    direction_rad: the stage's direction, None when unknown; matcher: a LabelMatcher, a
    callable, or None for exact (case- and space-insensitive) label equality.
    """
    match = _as_match(matcher)
    pool = [c for c in candidates if match(name, c.label)]
    if not pool:
        return []
    xy = np.asarray([c.xy for c in pool], dtype=float).reshape(-1, 2)
    ox, oy = origin_xy
    offset = xy - np.asarray([ox, oy])
    ok = np.hypot(offset[:, 0], offset[:, 1]) <= config.r_max_m
    score = np.zeros(len(pool))
    for c in constraints:
        ok &= c.min(xy) >= 0.0
        score += c.sum(xy)
    if direction_rad is not None:
        along = offset[:, 0] * math.cos(direction_rad) + offset[:, 1] * math.sin(direction_rad)
        alignment = along / np.maximum(np.hypot(offset[:, 0], offset[:, 1]), 1e-9)
    else:
        along = np.hypot(offset[:, 0], offset[:, 1])
        alignment = np.zeros(len(pool))
    keep = np.flatnonzero(ok)
    ranked = sorted(
        keep.tolist(),
        key=lambda i: (-score[i], -alignment[i], -pool[i].confidence, -pool[i].sightings),
    )
    if ordinal is not None:
        in_range = np.flatnonzero(np.hypot(offset[:, 0], offset[:, 1]) <= config.r_max_m)
        if len(in_range) < ordinal:
            log.info("%s: ordinal %d asked, %d candidates seen", name, ordinal, len(in_range))
            return []
        nth = int(sorted(in_range.tolist(), key=lambda i: along[i])[ordinal - 1])
        ranked = ([nth] if ok[nth] else []) + [i for i in ranked if i != nth]
    return [
        ObjectSolution(pool[i], float(score[i]), float(alignment[i]))
        for i in ranked[: config.max_solutions]
    ]
