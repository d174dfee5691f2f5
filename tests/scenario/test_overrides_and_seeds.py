"""--set overrides apply to the raw document and are validated like the file; derived seeds."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from gcvln.config import Ablation
from testbench.errors import ScenarioError
from testbench.scenario import load_scenario, parse_scenario
from testbench.world.ground_truth import path_length_m


@pytest.fixture
def path(tmp_path: Path, valid_text: str) -> Path:
    p = tmp_path / "s.yaml"
    p.write_text(valid_text)
    return p


def test_design_md_examples_apply(path: Path) -> None:
    s = load_scenario(
        path,
        [
            "agent.ablation=no_backtracking",
            "agent.params.exclusion_radius_m=0.8",
            "goal.radius=3",
            "faults.0.probability=0.25",
            "seed=9",
        ],
    )
    assert s.agent.ablation is Ablation.NO_BACKTRACKING
    assert s.agent.params == {"exclusion_radius_m": 0.8}
    assert s.goal.radius == 3.0 and s.seed == 9
    assert s.faults[0].probability == 0.25  # type: ignore[union-attr]
    config = s.agent_config()
    assert config.solver.exclusion_radius_m == 0.8 and config.ablation is Ablation.NO_BACKTRACKING


def test_set_creates_missing_mappings(path: Path) -> None:
    s = load_scenario(path, ["expect.max_collisions=0", "limits.time_s=60"])
    assert s.expect is not None and s.expect.max_collisions == 0
    assert s.limits.time_s == 60.0 and s.limits.distance_m == 100.0


@pytest.mark.parametrize(
    ("override", "pattern"),
    [
        (
            "goal.radius=abc",
            r": --set goal\.radius=abc: goal\.radius: expected a number, got 'abc'",
        ),
        ("goal.radius=-1", r"--set goal\.radius=-1: goal\.radius: must be greater than 0"),
        (
            "agent.ablation=no_backtrack",
            r"--set agent\.ablation=no_backtrack: .*did you mean 'no_backtracking'",
        ),
        (
            "agent.params.exclusion_radus_m=1",
            r"--set agent\.params\.exclusion_radus_m=1: unknown agent parameter"
            r".*did you mean 'exclusion_radius_m'",
        ),
        (
            "agent.params.max_solutions=2.5",
            r"--set agent\.params\.max_solutions=2\.5: "
            r"agent parameter 'max_solutions' must be a whole number",
        ),
        ("faults.5.probability=0.1", r"--set faults\.5\.probability=0\.1: faults has 2 entries"),
        ("goal.radius.x=1", r"'goal\.radius' is a single value"),
        ("goal", r"--set goal: expected KEY=VALUE"),
        ("goal.at=[30, 2]", r"--set goal\.at=\[30, 2\]: the goal \[30, 2\] is outside the world"),
        ("robot.model=hexmove", r"--set robot\.model=hexmove: unknown robot model"),
        (
            "world.objects.0.clas=sofa",
            r"unknown key 'clas' in world\.objects\.0 \(did you mean 'class'\?\)",
        ),
    ],
)
def test_bad_set_is_rejected_naming_the_set(path: Path, override: str, pattern: str) -> None:
    with pytest.raises(ScenarioError, match=pattern) as err:
        load_scenario(path, [override])
    assert err.value.exit_code == 2
    assert str(err.value).startswith(f"{path}: --set ")


def test_seeds_are_stable_distinct_and_derived(valid_text: str) -> None:
    s = parse_scenario(valid_text)
    other = parse_scenario(valid_text.replace("seed: 7", "seed: 8"))
    assert s.seed_for("camera") == parse_scenario(valid_text).seed_for("camera")
    assert s.seed_for("camera") != s.seed_for("faults")
    assert s.seed_for("camera") != other.seed_for("camera")
    assert 0 <= s.seed_for("camera") < 2**31
    assert s.agent_config().seed == s.seed_for("agent")


def test_seeds_do_not_depend_on_the_process(path: Path) -> None:
    code = (
        "from testbench.scenario import load_scenario; import sys; "
        "print(load_scenario(sys.argv[1]).seed_for('camera'))"
    )
    outs = {
        subprocess.run(
            [sys.executable, "-c", code, str(path)],
            capture_output=True,
            text=True,
            check=True,
            env={"PYTHONHASHSEED": seed, "PATH": ""},
        ).stdout.strip()
        for seed in ("12345",)
    }
    assert outs == {str(load_scenario(path).seed_for("camera"))}


def test_default_reference_path_is_the_geodesic(valid_text: str) -> None:
    s = parse_scenario(valid_text)
    path = s.reference_waypoints()
    assert path[0] == (1.0, 2.0) and path[-1] == (16.0, 5.5)
    length = path_length_m(path)
    geodesic = s.ground_truth().geodesic_distance((1.0, 2.0), (16.0, 5.5))
    assert length == pytest.approx(geodesic, rel=0.02)
    assert 15.0 < geodesic < 17.0  # 11 m along the hall, then about 4.9 m to the sofa
