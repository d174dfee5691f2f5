"""The agent's config tree: every field by its group path and its flat name, parsed by the
fields' annotations, bad values refused with a ConfigError that names the field."""

from __future__ import annotations

import dataclasses
import enum
import math
import types
import typing

import pytest

from gcvln.config import Ablation, AgentConfig, NavigatorConfig
from gcvln.errors import ConfigError

# The flat names scenarios and `--set agent.params.NAME` used before the groups: all still work.
FLAT_BEFORE_GROUPS = (
    "angle_tolerance_deg",
    "distance_m",
    "distance_tolerance_m",
    "weave_extra_distance_m",
    "weave_distance_tolerance_m",
    "stated_distance_tolerance_ratio",
    "exclusion_radius_m",
    "max_solutions",
    "r_max_m",
    "solver",
    "solver_seeds",
    "solver_grid_m",
    "solver_coarse_factor",
    "max_expansions",
    "budget_fraction",
    "exploration_branches",
    "map_cell_m",
    "perception_range_m",
    "scan_views",
    "obstacle_min_height_m",
    "min_sightings",
    "detection_min_score",
    "label_matcher",
    "waypoint_tolerance_m",
    "unknown_cell_cost",
    "replan_period_s",
    "stuck_timeout_s",
    "sensor_timeout_s",
    "waypoint_accept_m",
    "waypoint_clearance_m",
    "reach_travel_factor",
    "scan_skip_m",
    "objective_shaping",
    "waypoint_angle_weight_with_objects",
    "tie_break_per_m",
    "near_distance_m",
    "near_from_outline",
    "near_outline_distance_m",
    "final_open_space_per_m",
    "resolve_unreachable",
    "accept_drive_end",
    "object_line_of_sight",
    "line_of_sight_skip_m",
    "open_space_cap_m",
    "room_through_as_near",
    "room_inside_bounds",
    "final_refinements",
    "final_tolerance_m",
    "ablation",
    "seed",
)
GROUPS = ("solver", "tree", "perception", "navigator", "scan", "rooms", "budget")


def _other_value(hint: typing.Any, current: typing.Any) -> tuple[typing.Any, typing.Any]:
    """(a value to set, as --set would give it, and what the field then holds)."""
    if typing.get_origin(hint) in (typing.Union, types.UnionType):
        return "0.25", 0.25  # float | None
    if hint is bool:
        return ("false", False) if current else ("true", True)
    if hint is int:
        return str(current + 2), current + 2
    if hint is float:
        return str(current + 0.5), current + 0.5
    if hint is str:
        return "other", "other"
    assert isinstance(hint, type) and issubclass(hint, enum.Enum)
    member = next(m for m in hint if m != current)
    return member.value, member


def _every_field() -> list[tuple[str, str, typing.Any, typing.Any]]:
    """(group, field, annotation, default) of every field, group "" for the top level."""
    out = []
    hints = typing.get_type_hints(AgentConfig)
    defaults = AgentConfig()
    for f in dataclasses.fields(AgentConfig):
        if f.name in GROUPS:
            group = getattr(defaults, f.name)
            group_hints = typing.get_type_hints(type(group))
            for g in dataclasses.fields(group):
                out.append((f.name, g.name, group_hints[g.name], getattr(group, g.name)))
        else:
            out.append(("", f.name, hints[f.name], getattr(defaults, f.name)))
    return out


def test_groups_are_the_documented_ones() -> None:
    names = [f.name for f in dataclasses.fields(AgentConfig)]
    assert names[: len(GROUPS)] == list(GROUPS)
    assert set(names[len(GROUPS) :]) == {"ablation", "seed", "sensor_timeout_s"}


@pytest.mark.parametrize("group, name, hint, default", _every_field())
def test_every_field_by_path_by_group_mapping_and_by_flat_name(
    group: str, name: str, hint: typing.Any, default: typing.Any
) -> None:
    raw, expected = _other_value(hint, default)

    def read(config: AgentConfig) -> typing.Any:
        return getattr(getattr(config, group), name) if group else getattr(config, name)

    path = f"{group}.{name}" if group else name
    assert read(AgentConfig().with_params({path: raw})) == expected
    if group:
        assert read(AgentConfig().with_params({group: {name: raw}})) == expected
    flat = dict(zip(AgentConfig.field_names(), AgentConfig.flat_names(), strict=True))[path]
    assert read(AgentConfig().with_params({flat: raw})) == expected
    assert read(AgentConfig()) == default  # the default is untouched


def test_the_flat_names_from_before_the_groups_are_all_accepted() -> None:
    assert set(FLAT_BEFORE_GROUPS) <= set(AgentConfig.flat_names())
    c = AgentConfig().with_params(
        {"exclusion_radius_m": "0.8", "solver": "slsqp", "scan_views": 4, "budget_fraction": 0.5}
    )
    assert c.solver.exclusion_radius_m == 0.8 and c.solver.method == "slsqp"
    assert c.scan.views == 4 and c.budget.fraction == 0.5


def test_types_come_from_the_annotations() -> None:
    c = AgentConfig().with_params(
        {
            "navigator": {"max_linear_speed_m_s": "0.3", "max_recoveries": "5"},
            "object_line_of_sight": "False",
            "ablation": "no_unary",
            "seed": 3.0,
        }
    )
    assert c.navigator.max_linear_speed_m_s == 0.3 and c.navigator.max_recoveries == 5
    assert c.solver.object_line_of_sight is False
    assert c.ablation is Ablation.NO_UNARY and c.seed == 3
    assert AgentConfig().with_params({"navigator.max_linear_speed_m_s": None}).navigator == (
        NavigatorConfig()
    )
    assert c.with_params({"navigator": {"max_linear_speed_m_s": "null"}}).navigator == (
        NavigatorConfig(max_recoveries=5)
    )


@pytest.mark.parametrize(
    "params, message, key",
    [
        ({"exclusion_radius_m": [1, 2]}, "'exclusion_radius_m' must be a number, got list", None),
        ({"r_max_m": {"a": 1}}, "'r_max_m' must be a number, got dict", None),
        ({"max_solutions": [3]}, "'max_solutions' must be a whole number", None),
        ({"ablation": ["none"]}, "'ablation' must be one of none, relax_constraints", None),
        ({"r_max_m": math.inf}, "'r_max_m' must be finite", None),
        ({"solver": {"tie_break_per_m": float("nan")}}, "'solver.tie_break_per_m' must be finite",
         ("solver", "tie_break_per_m")),
        ({"max_solutions": -1}, "'max_solutions' must be 0 or more, got -1", None),
        ({"scan": {"views": -8}}, "'scan.views' must be 0 or more", ("scan", "views")),
        ({"seed": -1}, "'seed' must be 0 or more", None),
        ({"max_solutions": 2.5}, "'max_solutions' must be a whole number, got 2.5", None),
        ({"max_solutions": True}, "'max_solutions' must be a whole number", None),
        ({"r_max_m": None}, "'r_max_m' needs a value", None),
        ({"object_line_of_sight": "yes"}, "must be true or false", None),
        ({"label_matcher": 3}, "'label_matcher' must be a string", None),
        ({"ablation": "no_such"}, "'ablation': 'no_such' is not one of", None),
        ({"navigator": {"max_speed": 1}}, "unknown agent parameter 'navigator.max_speed' "
         "(did you mean 'max_linear_speed_m_s'?)", ("navigator", "max_speed")),
        ({"exclusion_radus_m": 1}, "did you mean 'exclusion_radius_m'", None),
        ({"navigator": 3}, "group 'navigator' takes a mapping of its fields", ("navigator",)),
    ],
)  # fmt: skip
def test_bad_values_are_config_errors_naming_the_field(
    params: dict, message: str, key: tuple[str, ...] | None
) -> None:
    with pytest.raises(ConfigError) as err:
        AgentConfig().with_params(params)
    assert message in str(err.value)
    assert err.value.key == (key or (next(iter(params)),))
