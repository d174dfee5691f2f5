"""One generated scenario from (set seed, index, options), and whole sets written to a folder.

Every scenario is checked before it is returned: the file parses and validates as
testbench/v1 (the loader's own checks), its instruction reads back unchanged, every door and
room is reachable, and its goal lies at the end of the route its instruction describes. A draw
that fails a check is replaced by the next attempt (attempt k has streams of its own), so the
result still depends on nothing but the seed, the index and the options.
"""

from __future__ import annotations

import functools
import logging
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from testbench.generate.claims import Claim
from testbench.generate.draw import Draw, stream_seed
from testbench.generate.furnish import (
    APPROACH_M,
    LOOKALIKE_CLASSES,
    Item,
    add_lookalike,
    furnish,
)
from testbench.generate.layout import Building, plan_building
from testbench.generate.options import GenerateError, GenerateOptions, scenario_name
from testbench.generate.phrasing import Instruction, describe
from testbench.generate.route import Route, World, plan_route
from testbench.generate.writer import (
    ScenarioText,
    distance_limit_m,
    scenario_text,
    time_limit_s,
    world_document,
)
from testbench.world.layout import Layout

log = logging.getLogger(__name__)

GENERATOR_VERSION = 1
PLAN_WORDS = {
    "corridor": "a hallway",
    "l_hall": "an L-shaped hallway",
    "open_plan": "an open-plan living area",
    "hall": "an entrance hall",
    "pair": "two rooms",
}
MAX_ATTEMPTS = 60
BUILDING_DRAWS = 30


@dataclass(frozen=True)
class GeneratedScenario:
    """A scenario file's text and what it was made from (for reports and checks)."""

    name: str
    text: str
    instruction: Instruction
    building: Building
    route: Route
    world: World
    attempts: int

    @property
    def claims(self) -> tuple[Claim, ...]:
        return self.instruction.claims


@functools.lru_cache(maxsize=1)
def _robot_radius_m() -> float:
    from testbench.robot_model import find_robot

    return find_robot("hexmove_trigger_a").geometry.footprint_radius_m


def _layout(building: Building, items: list[Item]) -> Layout:
    from testbench.scenario.models import World as WorldModel
    from testbench.world.layout import build_layout

    return build_layout(WorldModel.model_validate(world_document(building, items)))


def _connected(world: World) -> bool:
    """Both sides of every doorway reachable from one another (no room shut in by furniture)."""
    truth = world.truth
    points = []
    for d in world.building.doors:
        for sign in (1.0, -1.0):
            if d.axis == "x":
                points.append((d.at[0], d.at[1] + sign * APPROACH_M))
            else:
                points.append((d.at[0] + sign * APPROACH_M, d.at[1]))
    if not points:
        return True
    if any(truth.snap(p) is None for p in points):
        return False
    field = truth.distance_field(points[0])
    cells = [truth.snap(p) for p in points]
    return all(cell is not None and math.isfinite(float(field[cell])) for cell in cells)


def generate_scenario(seed: int, index: int, options: GenerateOptions) -> GeneratedScenario:
    """Scenario `index` of the set of `seed` (independent of the set's size)."""
    from testbench.errors import ScenarioError
    from testbench.scenario.loader import parse_scenario
    from testbench.world.ground_truth import ground_truth

    name = scenario_name(seed, index)
    radius = _robot_radius_m()
    for attempt in range(MAX_ATTEMPTS):
        draws = {
            k: Draw(stream_seed(seed, index, attempt, k))
            for k in ("building", "furniture", "route", "words")
        }
        n_rooms = draws["building"].integer(options.rooms_min, options.rooms_max)
        building = None
        for _ in range(BUILDING_DRAWS):
            building = plan_building(draws["building"], n_rooms)
            if building is not None:
                break
        if building is None:
            continue
        bare = _layout(building, [])
        items = furnish(building, bare, draws["furniture"], radius)
        _lookalikes(building, bare, items, draws["furniture"], radius)
        layout = _layout(building, items)
        world = World(building, layout, items, ground_truth(layout, radius))
        if not _connected(world):
            log.debug("%s attempt %d: a room is shut in", name, attempt)
            continue
        route = plan_route(world, draws["route"])
        if route is None:
            log.debug("%s attempt %d: no route", name, attempt)
            continue
        style = options.style
        if style == "mixed":
            style = draws["words"].weighted(
                [("stepwise", 0.4), ("landmark", 0.25), ("metric", 0.15), ("goal", 0.2)]
            )
        instruction = describe(world, route, style, draws["words"])
        if instruction is None:
            log.debug("%s attempt %d: no sufficient wording", name, attempt)
            continue
        text = _file_text(name, seed, index, options, style, world, route, instruction)
        try:
            scenario = parse_scenario(text, f"{name}.yaml")
        except ScenarioError as exc:  # a generator bug: say which check, draw again
            log.warning("%s attempt %d does not validate: %s", name, attempt, exc)
            continue
        if scenario.instruction != instruction.text:
            log.warning("%s attempt %d: instruction did not read back", name, attempt)
            continue
        return GeneratedScenario(name, text, instruction, building, route, world, attempt + 1)
    raise GenerateError(f"{name}: no valid scenario after {MAX_ATTEMPTS} attempts")


def _lookalikes(
    building: Building, layout: Layout, items: list[Item], draw: Draw, radius: float
) -> None:
    """A second sofa, table, plant ... in another room, so no landmark is unique by class."""
    for cls in LOOKALIKE_CLASSES:
        rooms = {it.room for it in items if it.cls == cls}
        if len(rooms) != 1 or not draw.chance(0.6):
            continue
        add_lookalike(building, layout, items, cls, next(iter(rooms)), draw, radius)


def _file_text(
    name: str,
    seed: int,
    index: int,
    options: GenerateOptions,
    style: str,
    world: World,
    route: Route,
    instruction: Instruction,
) -> str:
    b = world.building
    start_room = route.legs[0].room
    goal_item = world.items[route.goal.item]
    header = [
        f"Generated by `testbench generate` (generator v{GENERATOR_VERSION}): set seed {seed}, "
        f"scenario {index},",
        f"rooms {options.rooms_min}-{options.rooms_max}, style {options.style}"
        + (f" ({style})" if options.style == "mixed" else "")
        + ". The same command gives the same file.",
    ]
    stages = instruction.stages
    description = (
        f"{b.kind.capitalize()} with {PLAN_WORDS[b.shape]}, {len(b.spaces)} rooms: from the "
        f"{start_room.use.replace('_', ' ')} to the {goal_item.cls.replace('_', ' ')} in the "
        f"{route.legs[-1].room.use.replace('_', ' ')}, a route through {len(route.legs)} "
        f"room{'s' if len(route.legs) > 1 else ''}, {stages} stage{'s' if stages > 1 else ''}."
    )
    length = route.length_m
    return scenario_text(
        ScenarioText(
            header=header,
            name=name,
            description=description,
            seed=stream_seed(seed, index, "scenario") % 10_000,
            start_xy=route.start,
            start_yaw_deg=route.start_yaw_deg,
            instruction=instruction.text,
            goal_xy=route.goal.point,
            goal_radius_m=route.goal.radius_m,
            reference_path=route.path,
            time_s=time_limit_s(length),
            distance_m=distance_limit_m(length),
            detector_preset=options.detector_preset,
        ),
        world_document(b, world.items),
    )


def generate_set(
    out_dir: Path,
    n: int,
    seed: int,
    options: GenerateOptions,
    progress: Callable[[int, int, GeneratedScenario], None] | None = None,
) -> list[Path]:
    """Write scenarios 0..n-1 of the set of `seed` as OUT/<name>.yaml; their paths."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for index in range(n):
        g = generate_scenario(seed, index, options)
        path = out_dir / f"{g.name}.yaml"
        path.write_text(g.text, encoding="utf-8")
        paths.append(path)
        if progress is not None:
            progress(index + 1, n, g)
    return paths
