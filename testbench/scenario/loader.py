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

from testbench.errors import BadInputError, ScenarioError
from testbench.scenario.bounds import (
    check_agent_params,
    check_camera_rate,
    check_coordinates,
    check_objects_in_rooms,
    check_world_size,
)
from testbench.scenario.issues import (
    ValidationFailure,
    did_you_mean,
    dotted,
    format_issue,
    in_line_order,
    validation_issues,
)
from testbench.scenario.models import FAULT_TYPES, FORMAT, Scenario
from testbench.scenario.overrides import Override, OverrideError, apply_overrides, parse_override
from testbench.scenario.placement import check_placements, front_warnings
from testbench.scenario.source import (
    Issue,
    Path_,
    Source,
    SourceReadError,
    YamlSyntaxError,
    parse_yaml,
    read_source_text,
)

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
        text = read_source_text(p)
    except SourceReadError as exc:
        raise ScenarioLoadError(str(p), [Issue((), exc.line, exc.message)], []) from exc
    scenario = parse_scenario(text, str(p), overrides, base_dir=p.parent)
    scenario._source_path = p
    return scenario


def parse_scenario(
    text: str,
    source_name: str = "<string>",
    overrides: Sequence[str] = (),
    *,
    base_dir: Path | None = None,
) -> Scenario:
    """As load_scenario, from text; `source_name` is what error messages call the file and
    base_dir the folder relative paths in it (world.map) start from (default: the working
    folder)."""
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
        issues = validation_issues(exc, source, data, "type", _scenario_cases)
        raise ScenarioLoadError(source_name, issues, parsed) from None
    if scenario.world is not None and base_dir is not None:
        scenario.world._base_dir = Path(base_dir)
    issues = check_scenario(scenario, source)
    if issues:
        raise ScenarioLoadError(source_name, issues, parsed)
    warnings = in_line_order(scenario_warnings(scenario, source))
    scenario._warnings = tuple(
        _format(source_name, Issue(w.path, w.line, f"warning: {w.message}"), parsed)
        for w in warnings
    )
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
    check_agent_params(scenario.agent.params, add)
    check_camera_rate(scenario, add)
    coordinates_ok = check_coordinates(scenario, add)
    world = scenario.world
    if world is None or not coordinates_ok:
        return issues
    names = [r.name for r in world.rooms if r.name]
    for i, room in enumerate(world.rooms):
        if room.name and names.count(room.name) > 1:
            add(("world", "rooms", i, "name"), f"two rooms are called '{room.name}'")
    check_objects_in_rooms(world, add)
    try:
        layout = build_layout(world)
    except LayoutError as exc:
        add(exc.where, str(exc))
        return issues
    if not check_world_size(world, layout, add):
        return issues
    check_placements(layout, add)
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
    if world.map is not None and _on_an_occupied_map_cell(world, start):
        add(
            ("robot", "start", "at"),
            f"the start {_fmt(start)} falls in an occupied cell of the map {world.map}",
        )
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


def scenario_warnings(scenario: Scenario, source: Source) -> list[Issue]:
    """What is allowed but probably not meant (an object's front against a wall), for a
    scenario check_scenario accepted."""
    from testbench.world.layout import build_layout

    warnings: list[Issue] = []
    if scenario.world is not None:
        front_warnings(
            build_layout(scenario.world),
            lambda path, message: warnings.append(Issue(path, source.line_of(path), message)),
        )
    return warnings


def _on_an_occupied_map_cell(world: Any, xy: Sequence[float]) -> bool:
    from testbench.world.ros_map import load_ros_map

    path = world.map_path()
    return path is not None and load_ros_map(path).is_occupied((float(xy[0]), float(xy[1])))


# ---------------------------------------------------------------------------------------------
# pydantic errors -> issues


# Errors raised by the models' own validators: their message is the whole story.
_OWN_MESSAGES = (
    "unknown_class",
    "unknown_label",
    "empty_instruction",
    "instruction_too_long",
    "room_order",
    "wall_length",
    "fixed_length",
)


def _scenario_cases(failure: ValidationFailure, source: Source) -> Issue | None:
    """The scenario format's own errors: fault types (the union tag), its validators' messages."""
    loc = failure.loc
    if failure.kind == "union_tag_invalid":
        tag = str(failure.ctx.get("tag"))
        path = (*loc, "type")
        msg = f"{dotted(path)}: unknown fault type '{tag}'{did_you_mean(tag, FAULT_TYPES)}"
        return Issue(path, source.line_of(path), msg + "; known: " + ", ".join(FAULT_TYPES))
    if failure.kind == "union_tag_not_found":
        msg = f"{failure.where}: missing key 'type' (the fault's type)"
        return Issue(loc, source.line_of(loc), msg)
    if failure.kind in _OWN_MESSAGES:
        where = failure.where
        return Issue(
            loc, source.line_of(loc), f"{where}: {failure.message}" if where else failure.message
        )
    return None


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
