"""Checks beyond the schema that keep a valid scenario runnable: rates, agent sizes, world size.

`run` and `validate` call the same checks (through check_scenario), so a file that validates
runs: a camera rate that does not divide the physics rate, an agent whose map would not fit in
memory or a world whose ground-truth grid would not, is refused before anything is built.
World frame x east, y north, metres.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from typing import TYPE_CHECKING, Any

from gcvln.config import AgentConfig
from gcvln.errors import ConfigError
from testbench.errors import BadInputError
from testbench.scenario.source import Path_

if TYPE_CHECKING:
    from testbench.scenario.models import Scenario, World
    from testbench.world.layout import Layout

AddIssue = Callable[[Path_, str], None]

WORLD_MAX_COORDINATE_M = 1000.0  # every x and y given, from the origin
WORLD_MAX_SIDE_M = 500.0  # of the world's bounding box
# The ground-truth grid has 5 cm cells over the bounding box: 10,000 m^2 is 4 million cells;
# checking a 100 m square peaks at 0.35 GB (2.7 s on a quiet core), a 200 m one at 1.0 GB.
WORLD_MAX_AREA_M2 = 10_000.0
# Agent parameters that size the agent's grids: a 0.1 mm map cell asks for 95 GiB.
# (group, field) of the resolved configuration -> allowed range
AGENT_PARAM_RANGES: dict[tuple[str, str], tuple[float, float]] = {
    ("perception", "map_cell_m"): (0.01, 1.0),
    ("solver", "grid_m"): (0.01, 1.0),
}


def check_agent_params(params: dict[str, Any], add: AddIssue) -> None:
    """Each parameter known to the agent's config (a flat name, a GROUP.FIELD path or a group's
    mapping), of its type, within its domain."""
    from gcvln.solver import make_waypoint_solver

    for name, value in params.items():
        try:
            config = AgentConfig().with_params({name: value})
        except ConfigError as exc:
            add(("agent", "params", *(exc.key or (name,))), str(exc))
            continue
        try:
            make_waypoint_solver(config)
        except ConfigError as exc:
            add(("agent", "params", name), str(exc))
        for (group, field), (lo, hi) in AGENT_PARAM_RANGES.items():
            number = float(getattr(getattr(config, group), field))
            if not lo <= number <= hi:
                add(
                    ("agent", "params", name),
                    f"agent parameter '{group}.{field}' must be between {lo:g} and {hi:g},"
                    f" got {number:g}",
                )


def check_camera_rate(scenario: Scenario, add: AddIssue) -> None:
    """The camera rate divides the physics rate, and frames come faster than the sensor timeout.

    A camera silent for longer than the agent's sensor_timeout_s ends the run (exit 3).
    """
    from testbench.rates import PHYSICS_RATE_HZ, steps_per_period

    path: Path_ = ("sensors", "camera", "rate_hz")
    rate_hz = scenario.sensors.camera.rate_hz
    try:
        steps = steps_per_period(rate_hz, PHYSICS_RATE_HZ, "camera")
    except BadInputError as exc:
        add(path, f"sensors.camera.rate_hz: {exc}")
        return
    try:
        timeout_s = scenario.agent_config().sensor_timeout_s
    except ConfigError:  # reported by check_agent_params
        return
    period_s = steps / PHYSICS_RATE_HZ
    if period_s >= timeout_s:
        add(
            path,
            f"sensors.camera.rate_hz: one frame every {period_s:g} s is too slow for the "
            f"agent's sensor_timeout_s ({timeout_s:g} s): the run would end with a silent camera",
        )


def check_coordinates(scenario: Scenario, add: AddIssue) -> bool:
    """Every point given lies within WORLD_MAX_COORDINATE_M of the origin; False if not."""
    ok = True
    for path, point in _points(scenario):
        if any(abs(v) > WORLD_MAX_COORDINATE_M for v in point):
            add(
                path,
                f"{'.'.join(map(str, path))}: {_fmt(point)} is too far from the origin: "
                f"coordinates are at most {WORLD_MAX_COORDINATE_M:g} m either way",
            )
            ok = False
    return ok


def check_objects_in_rooms(world: World, add: AddIssue) -> None:
    """With rooms, each object's centre lies in one (or on its edge)."""
    if not world.rooms:
        return
    for i, obj in enumerate(world.objects):
        x, y = obj.at
        if not any(r.min[0] <= x <= r.max[0] and r.min[1] <= y <= r.max[1] for r in world.rooms):
            add(
                ("world", "objects", i, "at"),
                f"world.objects.{i} ({obj.class_} at {_fmt(obj.at)}) is outside every room",
            )


def check_world_size(world: World, layout: Layout, add: AddIssue) -> bool:
    """The world's bounding box (rooms, walls, objects) is within the size bounds; False if not.

    The issue is at the entry reaching farthest from the middle of the others.
    """
    (x0, y0), (x1, y1) = layout.bounds_min_xy, layout.bounds_max_xy
    width, depth = x1 - x0, y1 - y0
    if max(width, depth) <= WORLD_MAX_SIDE_M and width * depth <= WORLD_MAX_AREA_M2:
        return True
    add(
        _farthest_entry(world),
        f"the world spans {width:.1f} x {depth:.1f} m ({_fmt((x0, y0))} to {_fmt((x1, y1))}): "
        f"a world is at most {WORLD_MAX_SIDE_M:g} m a side and {WORLD_MAX_AREA_M2:g} m^2",
    )
    return False


def _points(scenario: Scenario) -> Iterator[tuple[Path_, Sequence[float]]]:
    world = scenario.world
    if world is not None:
        for i, room in enumerate(world.rooms):
            yield ("world", "rooms", i, "min"), room.min
            yield ("world", "rooms", i, "max"), room.max
        for i, door in enumerate(world.doors):
            yield ("world", "doors", i, "at"), door.at
        for i, wall in enumerate(world.walls):
            yield ("world", "walls", i, "from"), wall.from_
            yield ("world", "walls", i, "to"), wall.to
        for i, obj in enumerate(world.objects):
            yield ("world", "objects", i, "at"), obj.at
    yield ("robot", "start", "at"), scenario.robot.start.at
    yield ("goal", "at"), scenario.goal.at
    for i, point in enumerate(scenario.reference_path or ()):
        yield ("reference_path", i), point


def _farthest_entry(world: World) -> Path_:
    """The room, wall or object reaching farthest from the median of all entries' points."""
    entries: list[tuple[Path_, list[tuple[float, float]]]] = []
    for i, room in enumerate(world.rooms):
        entries.append((("world", "rooms", i), [room.min, room.max]))
    for i, wall in enumerate(world.walls):
        entries.append((("world", "walls", i), [wall.from_, wall.to]))
    for i, obj in enumerate(world.objects):
        half = max(obj.size[:2]) / 2 if obj.size else 0.0
        x, y = obj.at
        entries.append((("world", "objects", i), [(x - half, y - half), (x + half, y + half)]))
    if not entries:
        return ("world",)
    xs = sorted(p[0] for _, pts in entries for p in pts)
    ys = sorted(p[1] for _, pts in entries for p in pts)
    mx, my = xs[len(xs) // 2], ys[len(ys) // 2]
    reach = [max(abs(p[0] - mx) + abs(p[1] - my) for p in pts) for _, pts in entries]
    return entries[reach.index(max(reach))][0]


def _fmt(p: Sequence[float]) -> str:
    return f"[{p[0]:g}, {p[1]:g}]"


__all__ = [
    "AGENT_PARAM_RANGES",
    "WORLD_MAX_AREA_M2",
    "WORLD_MAX_COORDINATE_M",
    "WORLD_MAX_SIDE_M",
    "check_agent_params",
    "check_camera_rate",
    "check_coordinates",
    "check_objects_in_rooms",
    "check_world_size",
]
