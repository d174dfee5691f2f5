"""Solving an object node: the caller's object instances that satisfy every parent constraint.

No objective (paper): candidates are filtered by label, by distance from the stage's start
(r_max, as waypoints, to the candidate's outline when it has one) and by min(c) >= 0 for every
constraint from the node's parents, then ordered by constraint score (sum of sum(c)), by
whether they stand in another room than the search origin (given the rooms), whether a known
obstacle hides them from the search origin (given the map), agreement with
the stage's direction (what ranks the type 4 searches of near/pass/weave objects; the
direction of travel when the stage's is unknown), detection confidence and sightings.
An ordinal ("the second door") sorts the node's candidates (label, before the constraints) by
signed distance along the direction of travel and puts the n-th first, if it satisfies the
constraints; with fewer than n candidates the n-th is not seen yet: no solution. Given the
travel heading and where that travel began, only candidates ahead of that start count, and
when the stage turns to a side ("the second door on your right") only those on that side:
counting runs along the corridor walked, not across it.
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
from gcvln.graph.terms import Outline
from gcvln.solver.line_of_sight import SightTerm
from gcvln.solver.open_space import ClearanceField

log = logging.getLogger(__name__)

LabelMatch = Callable[[str, str], bool]
"""(instruction name, detector label) -> whether the label names the object."""


@dataclass(frozen=True)
class ObjectCandidate:
    """An object instance on the caller's map: centroid (map frame, m), label, confidence,
    and its footprint rectangle when the map knows it."""

    xy: XY
    label: str
    confidence: float = 1.0
    sightings: int = 1
    instance_id: str | int | None = None
    outline: Outline | None = None


@dataclass(frozen=True)
class ObjectSolution:
    """A candidate accepted for an object node, with its constraint score and alignment."""

    candidate: ObjectCandidate
    score: float
    alignment: float

    @property
    def xy(self) -> XY:
        return self.candidate.xy

    @property
    def outline(self) -> Outline | None:
        return self.candidate.outline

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
    travel_rad: float | None = None,
    count_from_xy: XY | None = None,
    sight: ClearanceField | None = None,
    elsewhere: Callable[[XY], bool] | None = None,
) -> list[ObjectSolution]:
    """Up to config.solver.max_solutions object solutions, best first; [] when none qualifies.

    name: the node's object name ("door"); origin_xy: the stage's start (the search parent);
    direction_rad: the stage's direction, None when unknown; matcher: a LabelMatcher, a
    callable, or None for exact (case- and space-insensitive) label equality; travel_rad: the
    direction of travel into the stage (its "front"), None to count ordinals along
    direction_rad as before; count_from_xy: where that travel began (ordinals count only
    candidates ahead of it), None for no such bound; sight: the map's clearance field, when
    given candidates in sight of origin_xy rank before those behind a known obstacle (after
    the constraint score: the bed in this room before the one through the wall); elsewhere:
    whether a candidate stands in another room than origin_xy, when given those in its room
    rank before the others (after the score, before sight).
    """
    match = _as_match(matcher)
    pool = [c for c in candidates if match(name, c.label)]
    if not pool:
        return []
    xy = np.asarray([c.xy for c in pool], dtype=float).reshape(-1, 2)
    ox, oy = origin_xy
    offset = xy - np.asarray([ox, oy])
    ok = _range_m(pool, offset, origin_xy) <= config.solver.r_max_m
    score = np.zeros(len(pool))
    for c in constraints:
        ok &= c.satisfied(xy)
        score += c.sum(xy)
    facing = direction_rad if direction_rad is not None else travel_rad
    if facing is not None:
        along = offset[:, 0] * math.cos(facing) + offset[:, 1] * math.sin(facing)
        alignment = along / np.maximum(np.hypot(offset[:, 0], offset[:, 1]), 1e-9)
    else:
        along = np.hypot(offset[:, 0], offset[:, 1])
        alignment = np.zeros(len(pool))
    keep = np.flatnonzero(ok)
    hidden = _hidden(pool, origin_xy, sight)
    away = np.zeros(len(pool), dtype=bool)
    if elsewhere is not None and len(keep) > 1:  # one candidate or none: nothing to rank
        away[keep] = [elsewhere(pool[i].xy) for i in keep]
    ranked = sorted(
        keep.tolist(),
        key=lambda i: (
            -score[i],
            away[i],
            hidden[i],
            -alignment[i],
            -pool[i].confidence,
            -pool[i].sightings,
        ),
    )
    if ordinal is not None:
        counted, key = _ordinal_pool(
            xy, offset, config, along, direction_rad, travel_rad, count_from_xy
        )
        if len(counted) < ordinal:
            log.info("%s: ordinal %d asked, %d candidates seen", name, ordinal, len(counted))
            return []
        nth = int(sorted(counted.tolist(), key=lambda i: key[i])[ordinal - 1])
        ranked = ([nth] if ok[nth] else []) + [i for i in ranked if i != nth]
    return [
        ObjectSolution(pool[i], float(score[i]), float(alignment[i]))
        for i in ranked[: config.solver.max_solutions]
    ]


def _range_m(pool: Sequence[ObjectCandidate], offset: np.ndarray, origin_xy: XY) -> np.ndarray:
    """(N,) distance from the search origin to each candidate: to its outline when the map
    knows one (a room whose near side is in reach is in range though its centre is not), else
    to its centre."""
    out = np.hypot(offset[:, 0], offset[:, 1])
    for i, c in enumerate(pool):
        if c.outline is not None:
            out[i] = float(c.outline.distance(origin_xy)[0])
    return out


def _hidden(
    pool: Sequence[ObjectCandidate], origin_xy: XY, sight: ClearanceField | None
) -> list[bool]:
    """Per candidate: whether a known obstacle stands between origin_xy and it."""
    if sight is None:
        return [False] * len(pool)
    return [bool(SightTerm(sight, c.xy, c.outline).blocked(origin_xy)[0]) for c in pool]


# The stage's turn relative to travel beyond which an ordinal counts one side only: "on your
# right" is about 90 degrees off the travel; a slight turn (45 degrees) still names a side.
_SIDE_SINE = 0.5


def _ordinal_pool(
    xy: np.ndarray,
    offset: np.ndarray,
    config: AgentConfig,
    along: np.ndarray,
    direction_rad: float | None,
    travel_rad: float | None,
    count_from_xy: XY | None,
) -> tuple[np.ndarray, np.ndarray]:
    """The indices an ordinal counts and the key they are counted by (ascending)."""
    if travel_rad is None:
        in_range = np.hypot(offset[:, 0], offset[:, 1]) <= config.solver.r_max_m
        return np.flatnonzero(in_range), along
    fx, fy = count_from_xy if count_from_xy is not None else (0.0, 0.0)
    rel = xy - np.asarray([fx, fy]) if count_from_xy is not None else offset
    cos_t, sin_t = math.cos(travel_rad), math.sin(travel_rad)
    key = rel[:, 0] * cos_t + rel[:, 1] * sin_t
    lateral = -rel[:, 0] * sin_t + rel[:, 1] * cos_t  # left of the travel line is positive
    keep = key > 0.0 if count_from_xy is not None else np.ones(len(xy), dtype=bool)
    if direction_rad is not None:
        side = math.sin(direction_rad - travel_rad)
        if side >= _SIDE_SINE:
            keep &= lateral > 0.0
        elif side <= -_SIDE_SINE:
            keep &= lateral < 0.0
    return np.flatnonzero(keep), key
