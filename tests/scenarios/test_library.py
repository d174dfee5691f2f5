"""The scenario library (scenarios/*.yaml): every file is valid, the library covers the method's
constraint types, relations and fault kinds, and the reference agent reaches every goal."""

from __future__ import annotations

import itertools
import math
import re
from functools import cache
from pathlib import Path

import pytest
import yaml

from gcvln.config import AgentConfig
from gcvln.graph import ConstraintType, EdgeRole, build_graph_constraint
from gcvln.instruction import make_decomposer
from gcvln.instruction.graph import Direction, InstructionGraph, Relation
from gcvln.perception import make_label_matcher
from testbench.runner.api import run
from testbench.scenario import Scenario, load_scenario

ROOT = Path(__file__).resolve().parents[2]
LIBRARY = sorted((ROOT / "scenarios").glob("*.yaml"))
# Known failures of the GC-VLN agent: no `expect` (the suite reports them), listed in the README.
KNOWN_FAILURES = {"bathroom_go_to", "kitchen"}
# The starter scenarios predate the library and pin agent.kind: reference themselves.
STARTERS = {"hall", "office", "corridor", "kitchen"}
# The reference agent needs no camera: a slow, tiny camera keeps the drives quick.
QUICK_CAMERA = {
    "sensors__camera__rate_hz": 1,
    "sensors__camera__width": 64,
    "sensors__camera__height": 40,
}


def _ids(paths: list[Path]) -> list[str]:
    return [p.stem for p in paths]


@cache
def _scenario(path: Path) -> Scenario:
    return load_scenario(path)


@cache
def _graph(path: Path) -> InstructionGraph:
    return make_decomposer("rules").decompose(_scenario(path).instruction)


def _raw(path: Path) -> dict:
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    assert isinstance(data, dict)
    return data


def _fault_types(path: Path) -> set[str]:
    return {f.type for f in _scenario(path).faults}


def _is_deliberate_failure(path: Path) -> bool:
    expect = _scenario(path).expect
    return expect is not None and expect.success is False


def test_known_failures_are_listed_in_the_readme() -> None:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    known = readme[readme.index("Known failures") :].split("\n\n")[0]
    for name in KNOWN_FAILURES:
        assert f"`{name}`" in known, name


def test_library_has_at_least_twenty_scenarios() -> None:
    assert len(LIBRARY) >= 20, _ids(LIBRARY)
    names = [_scenario(p).name for p in LIBRARY]
    assert len(set(names)) == len(names)
    assert all(_scenario(p).name == p.stem for p in LIBRARY), "name must match the file name"


@pytest.mark.parametrize("path", LIBRARY, ids=_ids(LIBRARY))
def test_file_validates_with_sensible_limits(path: Path) -> None:
    s = _scenario(path)
    assert s.world is not None and s.world.rooms
    assert 120 <= s.limits.time_s <= 300
    assert 1.0 <= s.goal.radius <= 3.0
    if s.name in KNOWN_FAILURES:
        assert s.expect is None, f"{s.name} is listed as a known failure but has an expect"
    else:
        assert s.expect is not None and s.expect.success is not None
    for door in s.world.doors:
        assert 0.9 <= door.width <= 1.6, f"door at {door.at}: width {door.width}"
    for room in s.world.rooms:
        short = min(room.max[0] - room.min[0], room.max[1] - room.min[1])
        assert short >= 1.2, f"room {room.name} is {short} m across: the robot cannot turn"
    if s.name not in STARTERS:
        agent = _raw(path).get("agent") or {}
        assert "kind" not in agent, "library scenarios run the default agent (gcvln)"


def test_every_constraint_type_is_used() -> None:
    used: set[ConstraintType] = set()
    for path in LIBRARY:
        k = build_graph_constraint(_graph(path), AgentConfig())
        used |= {c.ctype for c in k.constraints if c.role is not EdgeRole.SEARCH}
    assert used >= set(ConstraintType), sorted(set(ConstraintType) - used)


def test_every_relation_word_is_used() -> None:
    used = {ref.relation for p in LIBRARY for stage in _graph(p).stages for ref in stage.nodes}
    assert used >= set(Relation), sorted(r.value for r in set(Relation) - used)


def test_distances_in_metres_feet_and_steps_are_read() -> None:
    units = {"metres": r"\b(meters?|metres?)\b", "feet": r"\b(feet|foot)\b", "steps": r"\bsteps\b"}
    for unit, pattern in units.items():
        with_unit = [p for p in LIBRARY if re.search(pattern, _scenario(p).instruction, re.I)]
        assert with_unit, f"no instruction states a distance in {unit}"
        assert any(stage.distance_m is not None for p in with_unit for stage in _graph(p).stages), (
            f"no distance in {unit} is read by the decomposer"
        )


def test_ordinals_rooms_turn_around_and_unknown_direction_occur() -> None:
    refs = [ref for p in LIBRARY for stage in _graph(p).stages for ref in stage.nodes]
    assert any(ref.ordinal == 2 for ref in refs)
    assert len({ref.name for ref in refs if ref.room}) >= 5
    first = [_graph(p).stages[0] for p in LIBRARY]
    assert any(st.direction is Direction.BACK and st.turn_deg is None for st in first)
    assert any(st.direction is Direction.UNKNOWN for st in first)


def test_synonyms_name_objects_of_other_labels() -> None:
    """Instructions say couch, fridge, television ...: a name that is no label in its world
    but that the label matcher resolves to an object that is there."""
    matcher = make_label_matcher(AgentConfig())
    synonyms: set[str] = set()
    for path in LIBRARY:
        labels = {o.label for o in _scenario(path).layout().all_objects}
        for stage in _graph(path).stages:
            for ref in stage.nodes:
                if ref.room or ref.name in labels:
                    continue
                if any(matcher.matches(ref.name, label) for label in labels):
                    synonyms.add(ref.name)
    assert len(synonyms) >= 3, sorted(synonyms)


def _rooms_on_route(s: Scenario) -> set[str]:
    layout = s.layout()
    points = [tuple(p) for p in s.reference_waypoints()]
    visited: set[str] = set()
    for a, b in itertools.pairwise(points):
        steps = max(1, int(math.dist(a, b) / 0.1))
        for i in range(steps + 1):
            xy = (a[0] + (b[0] - a[0]) * i / steps, a[1] + (b[1] - a[1]) * i / steps)
            visited |= {r.name for r in layout.rooms if r.contains(xy)}
    return visited


def test_some_route_crosses_three_rooms() -> None:
    crossing = [p.stem for p in LIBRARY if len(_rooms_on_route(_scenario(p))) >= 3]
    assert crossing, "no scenario's reference route crosses three rooms"


def _crosses(a: tuple, b: tuple, c: tuple, d: tuple) -> bool:
    def side(p: tuple, q: tuple, r: tuple) -> float:
        return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])

    return side(a, b, c) * side(a, b, d) < 0 and side(c, d, a) * side(c, d, b) < 0


def test_some_goals_are_out_of_sight_from_the_start() -> None:
    hidden = []
    for path in LIBRARY:
        s = _scenario(path)
        start, goal = tuple(s.robot.start.at), tuple(s.goal.at)
        walls = [w for w in s.layout().walls if w.base_z_m <= 0.0]
        if any(_crosses(start, goal, w.start_xy, w.end_xy) for w in walls):
            hidden.append(path.stem)
    assert len(hidden) >= 5, hidden


def test_faults_survived_and_fatal() -> None:
    survived = [p for p in LIBRARY if _scenario(p).faults and not _is_deliberate_failure(p)]
    assert len(survived) >= 3
    kinds = set().union(*(_fault_types(p) for p in survived))
    assert kinds >= {
        "camera_dropout",
        "depth_noise",
        "detector_miss",
        "detector_false_positive",
        "detector_confusion",
        "odometry_drift",
        "push",
        "sensor_stop",
        "command_latency",
    }
    timeout_s = AgentConfig().sensor_timeout_s
    fatal = [
        p
        for p in LIBRARY
        if any(
            f.type == "sensor_stop"
            and f.sensor == "pose"
            and (f.duration_s is None or f.duration_s > timeout_s)
            for f in _scenario(p).faults
        )
    ]
    assert fatal
    for path in fatal:
        expect = _scenario(path).expect
        assert expect is not None and expect.stop_reason == "fault" and expect.success is False
    for path in survived:
        for f in _scenario(path).faults:
            if f.type == "sensor_stop":
                assert f.duration_s is not None and f.duration_s < timeout_s


def test_missing_object_scenario_names_nothing_in_its_world() -> None:
    give_ups = [
        p
        for p in LIBRARY
        if (e := _scenario(p).expect) is not None and e.stop_reason == "search_bound"
    ]
    assert give_ups
    matcher = make_label_matcher(AgentConfig())
    for path in give_ups:
        assert _scenario(path).expect.success is False  # type: ignore[union-attr]
        labels = {o.label for o in _scenario(path).layout().all_objects}
        last = _graph(path).stages[-1]
        objects = [ref.name for ref in last.nodes if not ref.room]
        assert objects
        assert not any(matcher.matches(n, label) for n in objects for label in labels)


def _reference_overrides(path: Path) -> dict:
    """Keyword overrides that let the reference agent drive a deliberate failure to its goal:
    success expected, and a fatal sensor silence cut short."""
    sets: dict = dict(QUICK_CAMERA)
    if _is_deliberate_failure(path):
        sets["expect__success"] = True
        sets["expect__stop_reason"] = "stopped"
        for i, f in enumerate(_scenario(path).faults):
            if f.type == "sensor_stop":
                sets[f"faults__{i}__duration_s"] = 2
    return sets


@pytest.mark.slow
@pytest.mark.parametrize("path", LIBRARY, ids=_ids(LIBRARY))
def test_reference_agent_reaches_the_goal(path: Path, tmp_path: Path) -> None:
    result = run(
        path, agent__kind="reference", record=False, out_dir=tmp_path, **_reference_overrides(path)
    )
    assert result.success, (result.stop_reason, result.ne)
    assert result.spl >= 0.9
    assert result.collisions == 0
    assert result.expect_met, result.expect_failures


@pytest.mark.slow
def test_long_pose_silence_ends_the_run_with_a_fault(tmp_path: Path) -> None:
    path = ROOT / "scenarios" / "hallway_pose_lost.yaml"
    result = run(path, agent__kind="reference", record=False, out_dir=tmp_path, **QUICK_CAMERA)
    assert result.stop_reason == "fault"
    assert not result.success
    assert result.expect_met
    fault = _scenario(path).faults[0]
    # The run ends one timeout after the silence starts, not at the time limit.
    assert result.sim_time_s < fault.start_s + AgentConfig().sensor_timeout_s + 2.0
