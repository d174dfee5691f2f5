"""Why a run failed (result.json `failure`): one cause from the agent's events, its navigation
tree and how the run ended; null exactly when the run succeeded.

Causes (design.md): landmark_not_found, no_waypoint_solution, room_not_located,
search_budget_exhausted, wrong_instance, stopped_short, stuck, fault. Every input is plain data
(see `FailureFacts` and `classify_failure`); coordinates are in the odom frame (the start pose).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

XY = tuple[float, float]

FAILURE_CAUSES = (
    "landmark_not_found",
    "no_waypoint_solution",
    "room_not_located",
    "search_budget_exhausted",
    "wrong_instance",
    "stopped_short",
    "stuck",
    "fault",
)
LIMIT_STOPS = ("search_bound", "time_limit", "distance_limit")

# The goal lies beside an instance when it is this close to the instance's outline.
GOAL_BESIDE_INSTANCE_M = 1.5
# An object the agent bound is the ground-truth instance of its class nearest it, within this.
BOUND_INSTANCE_MATCH_M = 2.0
# Stuck: after a stuck report, the robot moved less than this over the run's last stretch.
STUCK_WINDOW_S = 20.0
STUCK_PROGRESS_M = 0.5

# What each kind of graph node is called when the tree found no solution for it.
_NO_SOLUTION_CAUSE = {
    "object": "landmark_not_found",
    "room": "room_not_located",
    "waypoint": "no_waypoint_solution",
}


@dataclass(frozen=True)
class TruthObject:
    """A ground-truth object: its label, centre (odom frame, m) and bounding radius (m)."""

    label: str
    xy: XY
    radius_m: float = 0.0


@dataclass(frozen=True)
class FailureFacts:
    """Ground truth for the classifier: the goal and the objects in the odom frame, and the
    robot's path as (t_s, x, y) samples in any fixed frame (the stuck rule; may be empty)."""

    goal_xy: XY
    objects: tuple[TruthObject, ...] = ()
    path: tuple[tuple[float, float, float], ...] = field(default=())


def failure(cause: str, stage: int | None = None, node: str | None = None) -> dict[str, Any]:
    """The `failure` value: {cause, stage, node}."""
    if cause not in FAILURE_CAUSES:
        raise ValueError(f"unknown failure cause {cause!r}")
    return {"cause": cause, "stage": stage, "node": node}


def classify_failure(
    result: Mapping[str, Any],
    events: Sequence[Mapping[str, Any]],
    tree_state: Mapping[str, Any] | None,
    ground_truth: FailureFacts,
) -> dict[str, Any] | None:
    """The failure of a run, or None when it succeeded.

    result: the result.json row (success, stop_reason, agent); events: the agent's events
    ({t_s, kind, message, fields}); tree_state: for GC-VLN the navigation tree (`order`,
    `nodes`, `events`, `result` of NavigationTree.to_json plus `node_kinds` name -> waypoint |
    object | room, `node_stages`, `node_labels`), for the landmark agent {"target": label},
    else None; ground_truth: the goal and objects. Never None for a failed run."""
    if result.get("success"):
        return None
    stop = str(result.get("stop_reason") or "")
    if stop in ("fault", "interrupted"):  # interrupted: a run on the robot stopped by a signal
        return failure("fault")
    state = dict(tree_state or {})
    agent = str(result.get("agent") or "")
    if stop == "stopped":
        return _stopped(agent, events, state, ground_truth)
    return _ended_on_limit(agent, events, state, ground_truth)


# -- a run the agent stopped itself -----------------------------------------------------------
def _stopped(
    agent: str, events: Sequence[Mapping[str, Any]], state: dict[str, Any], truth: FailureFacts
) -> dict[str, Any]:
    if agent == "landmark":
        target = state.get("target")
        bound = _last_target_xy(events)
        if target and bound and _wrong_instance(str(target), bound, truth):
            return failure("wrong_instance", None, str(target))
        return failure("stopped_short", None, str(target) if target else None)
    if "order" not in state:
        return failure("stopped_short")
    bound_object = _last_bound_object(state)
    if bound_object is not None:
        name, xy = bound_object
        label = state.get("node_labels", {}).get(name, name)
        if _wrong_instance(label, xy, truth):
            return failure("wrong_instance", _stage(state, name), name)
    last = state["order"][-1]
    return failure("stopped_short", _stage(state, last), last)


def _last_target_xy(events: Sequence[Mapping[str, Any]]) -> XY | None:
    for event in reversed(events):
        if event.get("kind") == "target":
            xy = (event.get("fields") or {}).get("xy")
            if xy is not None:
                return (float(xy[0]), float(xy[1]))
    return None


def _last_bound_object(state: Mapping[str, Any]) -> tuple[str, XY] | None:
    """The last object (not a room) on the tree's final path, with the point it was bound to."""
    nodes = {int(n["id"]): n for n in state.get("nodes", [])}
    done = state.get("result") or {}
    cursor = nodes.get(int(done["node"])) if done.get("node") is not None else None
    kinds = state.get("node_kinds", {})
    while cursor is not None:
        if cursor.get("kind") == "solution" and kinds.get(cursor["node"]) == "object":
            return str(cursor["node"]), (float(cursor["xy"][0]), float(cursor["xy"][1]))
        parent = cursor.get("parent")
        cursor = nodes.get(int(parent)) if parent is not None else None
    return None


def _wrong_instance(label: str, bound_xy: XY, truth: FailureFacts) -> bool:
    """The agent bound an instance of `label` other than the one the goal lies beside."""
    same = [o for o in truth.objects if _same_label(o.label, label)]
    intended = [o for o in same if _gap(o, truth.goal_xy) <= GOAL_BESIDE_INSTANCE_M]
    if not intended:
        return False
    target = min(intended, key=lambda o: _gap(o, truth.goal_xy))
    bound = min(same, key=lambda o: math.dist(o.xy, bound_xy))
    if math.dist(bound.xy, bound_xy) > bound.radius_m + BOUND_INSTANCE_MATCH_M:
        return False  # nothing of that class there: the agent bound a false detection
    return bound is not target


def _same_label(a: str, b: str) -> bool:
    return " ".join(a.lower().replace("_", " ").split()) == " ".join(
        b.lower().replace("_", " ").split()
    )


def _gap(obj: TruthObject, xy: XY) -> float:
    return max(0.0, math.dist(obj.xy, xy) - obj.radius_m)


# -- a run that ended on its budget or a limit ------------------------------------------------
def _ended_on_limit(
    agent: str, events: Sequence[Mapping[str, Any]], state: dict[str, Any], truth: FailureFacts
) -> dict[str, Any]:
    if agent == "landmark" and state.get("target") and _last_target_xy(events) is None:
        return failure("landmark_not_found", None, str(state["target"]))
    blocked = _blocked_node(state) if "order" in state else None
    if blocked is not None:
        name, never_solved = blocked
        kind = state.get("node_kinds", {}).get(name, "object")
        if never_solved:
            return failure(
                _NO_SOLUTION_CAUSE.get(kind, "landmark_not_found"), _stage(state, name), name
            )
    stage, node = (_stage(state, blocked[0]), blocked[0]) if blocked else (None, None)
    if _stuck(events, truth.path):
        return failure("stuck", stage, node)
    return failure("search_budget_exhausted", stage, node)


def _blocked_node(state: Mapping[str, Any]) -> tuple[str, bool] | None:
    """The node the search could not get past (the one after the deepest solution reached),
    and whether every solve of it found nothing (at least one solve made); None when the
    search reached the last node."""
    order = list(state["order"])
    reached = [
        int(n["level"])
        for n in state.get("nodes", [])
        if n.get("kind") in ("root", "solution") and n.get("status") in ("visited", "dead_end")
    ]
    level = max(reached, default=0) + 1
    if level >= len(order):
        return None
    solves = [
        e
        for e in state.get("events", [])
        if e.get("kind") == "solved" and int(e.get("level", -1)) == level
    ]
    never_solved = bool(solves) and all(int(e.get("solutions", 0)) == 0 for e in solves)
    return order[level], never_solved


def _stuck(events: Sequence[Mapping[str, Any]], path: Sequence[tuple[float, float, float]]) -> bool:
    """The navigator reported being stuck, and either the run's last drive ended so or the
    robot made no progress over the run's last STUCK_WINDOW_S."""
    outcomes = [e for e in events if e.get("kind") in ("arrived", "drive_failed")]
    reports = [e for e in outcomes if e.get("kind") == "drive_failed" and _says_stuck(e)]
    if not reports:
        return False
    if outcomes[-1] is reports[-1]:
        return True
    if not path or path[-1][0] - path[0][0] < STUCK_WINDOW_S:
        return False
    end_t, end_x, end_y = path[-1]
    recent = [p for p in path if p[0] >= end_t - STUCK_WINDOW_S]
    furthest = max(math.dist((x, y), (end_x, end_y)) for _, x, y in recent)
    return furthest < STUCK_PROGRESS_M


def _says_stuck(event: Mapping[str, Any]) -> bool:
    return "stuck" in str(event.get("message", ""))


def _stage(state: Mapping[str, Any], name: str) -> int | None:
    stage = state.get("node_stages", {}).get(name)
    return int(stage) if stage is not None else None


def describe_failure(found: Mapping[str, Any] | None) -> str:
    """`cause (node, stage N)` of a failure, `-` for none."""
    if not found:
        return "-"
    where = [str(found["node"])] if found.get("node") else []
    if found.get("stage") is not None:
        where.append(f"stage {found['stage']}")
    return f"{found.get('cause')}" + (f" ({', '.join(where)})" if where else "")


def failure_counts(rows: Sequence[Mapping[str, Any]]) -> dict[str, int]:
    """How many rows failed for each cause (causes in FAILURE_CAUSES order, zeros left out)."""
    counts = {cause: 0 for cause in FAILURE_CAUSES}
    for row in rows:
        cause = (row.get("failure") or {}).get("cause")
        if cause in counts:
            counts[cause] += 1
    return {cause: n for cause, n in counts.items() if n}
