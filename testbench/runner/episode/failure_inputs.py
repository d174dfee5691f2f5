"""The inputs of the failure classifier, gathered from an episode's agent and ground truth.

Everything handed on is plain data in the odom frame (the agent's own frame), so
testbench.runner.evaluation.failure stays a pure function.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from testbench.runner.evaluation.failure import FailureFacts, TruthObject

if TYPE_CHECKING:
    from testbench.runner.episode.context import EpisodeContext


def agent_events(agent: Any) -> list[dict[str, Any]]:
    """Every event the agent emitted (drained by a recorder or not), oldest first."""
    log = getattr(agent, "events", None)
    return list(getattr(log, "history", []) or [])


def agent_state(agent: Any) -> dict[str, Any] | None:
    """The GC-VLN agent's navigation tree with each graph node's kind, stage and label; the
    landmark agent's target label; None for any other agent (or before the tree exists)."""
    if getattr(agent, "kind", "") == "landmark":
        return {"target": str(getattr(agent, "target", ""))}
    tree = getattr(agent, "tree", None)
    k = getattr(agent, "k", None)
    if tree is None or k is None:
        return None
    state = tree.to_json()
    state["order"] = list(tree.order)
    kinds: dict[str, str] = {}
    stages: dict[str, int] = {}
    labels: dict[str, str] = {}
    for name in tree.order:
        node = k.node(name)
        ref = node.ref
        kinds[name] = (
            "waypoint" if ref is None else ("room" if getattr(ref, "room", False) else "object")
        )
        stages[name] = int(node.stage)
        labels[name] = node.label
    state.update(node_kinds=kinds, node_stages=stages, node_labels=labels)
    return state


def failure_facts(
    ctx: EpisodeContext, path_xy: list[tuple[float, float]], stamps_s: list[float]
) -> FailureFacts:
    """The goal and the layout's objects in the odom frame, and the robot's path (t_s, x, y).
    On the robot there is no layout (an OdomContext): no objects, so no wrong_instance."""
    goal = ctx.world_to_odom(np.asarray(ctx.goal_xy, dtype=float).reshape(1, 2))[0]
    layout = getattr(ctx, "layout", None)
    objects = []
    for obj in layout.objects if layout is not None else ():
        xy = ctx.world_to_odom(np.asarray(obj.centre_xy, dtype=float).reshape(1, 2))[0]
        radius = 0.5 * math.hypot(float(obj.size_m[0]), float(obj.size_m[1]))
        for label in {obj.label, obj.class_name}:
            objects.append(TruthObject(str(label), (float(xy[0]), float(xy[1])), radius))
    path = tuple(
        (float(t), float(x), float(y)) for t, (x, y) in zip(stamps_s, path_xy, strict=False)
    )
    return FailureFacts((float(goal[0]), float(goal[1])), tuple(objects), path)
