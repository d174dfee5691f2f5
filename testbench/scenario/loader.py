"""Load a scenario file: YAML -> overrides -> strict models -> semantic checks, or FILE:LINE errors.

Every problem becomes an Issue (key path, line, message); all of them are raised together as
one ScenarioLoadError whose message has one `FILE:LINE: message` per line. Problems at a key
set by `--set` name the --set instead of a line.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from gcvln.config import AgentConfig
from gcvln.errors import ConfigError
from testbench.errors import BadInputError, ScenarioError
from testbench.scenario.issues import (
    dedupe,
    document_path,
    dotted,
    format_issue,
    in_line_order,
    key_issue,
    literal_options,
    read_reason,
    value_issue,
)
from testbench.scenario.models import FAULT_TYPES, FORMAT, Scenario, did_you_mean
from testbench.scenario.overrides import Override, OverrideError, apply_overrides, parse_override
from testbench.scenario.source import Issue, Path_, Source, YamlSyntaxError, parse_yaml

log = logging.getLogger(__name__)


class ScenarioLoadError(ScenarioError):
    """A scenario that cannot be used; `issues` lists every problem found, in line order."""

    def __init__(self, source_name: str, issues: Sequence[Issue], overrides: Sequence[Override]):
        self.source_name = source_name
        self.issues = in_line_order(issues)
        self.lines = tuple(_format(source_name, i, overrides) for i in self.issues)
        super().__init__("\n".join(self.lines))


def load_scenario(path: str | Path, overrides: Sequence[str] = ()) -> Scenario:
    """Read, validate and check one scenario file; raise ScenarioError (exit 2) if unusable."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        issue = Issue((), None, f"cannot read: {read_reason(exc)}")
        raise ScenarioLoadError(str(p), [issue], []) from exc
    scenario = parse_scenario(text, str(p), overrides)
    scenario._source_path = p
    return scenario


def parse_scenario(
    text: str, source_name: str = "<string>", overrides: Sequence[str] = ()
) -> Scenario:
    """As load_scenario, from text; `source_name` is what error messages call the file."""
    parsed: list[Override] = []
    for text_ in overrides:
        try:
            parsed.append(parse_override(text_))
        except OverrideError as exc:
            raise ScenarioLoadError(source_name, [Issue((), None, str(exc))], []) from exc
    try:
        source = parse_yaml(text)
    except YamlSyntaxError as exc:
        raise ScenarioLoadError(source_name, [Issue((), exc.line, exc.message)], []) from exc
    if source.duplicates:
        raise ScenarioLoadError(source_name, source.duplicates, parsed)
    if source.data is None and not parsed:
        raise ScenarioLoadError(source_name, [Issue((), 1, "the file is empty")], [])
    if not isinstance(source.data, dict | None):
        issue = Issue((), 1, "a scenario is a mapping of keys (format, name, robot, ...)")
        raise ScenarioLoadError(source_name, [issue], [])
    try:
        data = apply_overrides(source.data, parsed)
    except OverrideError as exc:
        raise ScenarioLoadError(source_name, [Issue((), None, str(exc))], []) from exc
    if data.get("format") not in (FORMAT, None):
        issue = Issue(
            ("format",),
            source.line_of(("format",)),
            f"format '{data['format']}' is not supported; this testbench reads {FORMAT}",
        )
        raise ScenarioLoadError(source_name, [issue], parsed)
    try:
        scenario = Scenario.model_validate(data)
    except ValidationError as exc:
        issues = [_issue(err, source, data) for err in exc.errors()]
        raise ScenarioLoadError(source_name, dedupe(issues), parsed) from None
    issues = check_scenario(scenario, source)
    if issues:
        raise ScenarioLoadError(source_name, issues, parsed)
    return scenario


# ---------------------------------------------------------------------------------------------
# semantic checks


def check_scenario(scenario: Scenario, source: Source) -> list[Issue]:
    """Every check the format page lists beyond the schema; [] when the scenario is usable."""
    from testbench.robot_model import find_robot
    from testbench.world.ground_truth import ground_truth
    from testbench.world.layout import LayoutError, build_layout

    issues: list[Issue] = []

    def add(path: Path_, message: str) -> None:
        issues.append(Issue(path, source.line_of(path), message))

    try:
        robot = find_robot(scenario.robot.model)
    except BadInputError as exc:
        add(("robot", "model"), str(exc))
        robot = None
    for name, value in scenario.agent.params.items():
        try:
            AgentConfig().with_params({name: value})
        except ConfigError as exc:
            add(("agent", "params", *(exc.key or (name,))), str(exc))
    world = scenario.world
    if world is None:
        return issues
    names = [r.name for r in world.rooms if r.name]
    for i, room in enumerate(world.rooms):
        if room.name and names.count(room.name) > 1:
            add(("world", "rooms", i, "name"), f"two rooms are called '{room.name}'")
    try:
        layout = build_layout(world)
    except LayoutError as exc:
        add(exc.where, str(exc))
        return issues
    start, goal = scenario.robot.start.at, scenario.goal.at
    if not layout.in_world(start):
        add(
            ("robot", "start", "at"),
            f"the start {_fmt(start)} is outside the world ({_rooms(layout)})",
        )
    if not layout.in_world(goal):
        add(("goal", "at"), f"the goal {_fmt(goal)} is outside the world ({_rooms(layout)})")
    if scenario.reference_path is not None:
        end = scenario.reference_path[-1]
        if math.dist(end, goal) > scenario.goal.radius:
            add(
                ("reference_path", len(scenario.reference_path) - 1),
                f"the reference path ends at {_fmt(end)}, {math.dist(end, goal):.2f} m from the "
                f"goal: it must end at the goal (within its radius {scenario.goal.radius:g} m)",
            )
    if robot is None or issues:
        return issues
    radius = robot.geometry.footprint_radius_m
    clearance, what = layout.clearance_m(start, below_z_m=robot.geometry.full_height_m)
    if clearance < radius:
        add(
            ("robot", "start", "at"),
            f"the robot's footprint (radius {radius:g} m, from robot.yaml of {robot.name}) at "
            f"the start {_fmt(start)} overlaps {what} ({clearance:.2f} m away): move the start",
        )
        return issues
    gt = ground_truth(layout, radius)
    if gt.snap(goal) is None:
        g_clear, g_what = layout.clearance_m(goal, below_z_m=2.0)
        add(
            ("goal", "at"),
            f"the goal {_fmt(goal)} is unreachable: it is {g_clear:.2f} m from {g_what}, closer "
            f"than the robot's footprint radius {radius:g} m",
        )
    elif not math.isfinite(gt.geodesic_distance(start, goal)):
        add(
            ("goal", "at"),
            f"the goal {_fmt(goal)} is unreachable from the start {_fmt(start)}: no "
            f"collision-free path for a robot of footprint radius {radius:g} m (a closed room or "
            "a door too narrow?)",
        )
    return issues


# ---------------------------------------------------------------------------------------------
# pydantic errors -> issues


def _issue(err: Any, source: Source, data: Any) -> Issue:
    loc = document_path(tuple(err["loc"]), data, tag_key="type")
    kind = err["type"]
    ctx = err.get("ctx") or {}
    where = dotted(loc)
    value = err.get("input")
    issue = key_issue(kind, loc, ctx, source)
    if issue is not None:
        return issue
    if kind == "union_tag_invalid":
        tag = str(ctx.get("tag"))
        path = (*loc, "type")
        msg = f"{dotted(path)}: unknown fault type '{tag}'{did_you_mean(tag, FAULT_TYPES)}"
        return Issue(path, source.line_of(path), msg + "; known: " + ", ".join(FAULT_TYPES))
    if kind == "union_tag_not_found":
        return Issue(loc, source.line_of(loc), f"{where}: missing key 'type' (the fault's type)")
    if kind in ("literal_error", "enum"):
        options = literal_options(ctx)
        hint = did_you_mean(str(value), options) if isinstance(value, str) else ""
        msg = f"{where}: {value!r} is not one of {', '.join(options)}{hint}"
        return Issue(loc, source.line_of(loc), msg)
    if kind in ("unknown_class", "unknown_label", "empty_instruction", "room_order", "wall_length"):
        return Issue(loc, source.line_of(loc), f"{where}: {err['msg']}" if where else err["msg"])
    return value_issue(err, loc, source)


def _format(source_name: str, issue: Issue, overrides: Sequence[Override]) -> str:
    for ov in reversed(overrides):
        n = min(len(ov.path), len(issue.path))
        if issue.path and issue.path[:n] == ov.path[:n]:
            return f"{source_name}: --set {ov.text}: {issue.message}"
    return format_issue(source_name, issue)


def _fmt(p: Sequence[float]) -> str:
    return f"[{p[0]:g}, {p[1]:g}]"


def _rooms(layout: Any) -> str:
    if layout.rooms:
        return "rooms: " + ", ".join(
            f"{r.name} {_fmt(r.min_xy)}-{_fmt(r.max_xy)}" for r in layout.rooms
        )
    return f"bounds {_fmt(layout.bounds_min_xy)}-{_fmt(layout.bounds_max_xy)}"
