"""AgentConfig.with_params: values outside a field's type or domain are ConfigErrors, never a
TypeError or OverflowError, and never a NaN or a negative count in the config."""

from __future__ import annotations

import pytest

from gcvln.config import AgentConfig
from gcvln.errors import ConfigError


@pytest.mark.parametrize(
    ("name", "value", "pattern"),
    [
        ("exclusion_radius_m", [1, 2], r"must be a number, got list \[1, 2\]"),
        ("exclusion_radius_m", {"a": 1}, r"must be a number, got dict"),
        ("exclusion_radius_m", None, r"'exclusion_radius_m' needs a value"),
        ("exclusion_radius_m", float("nan"), r"must be finite, got nan"),
        ("exclusion_radius_m", float("-inf"), r"must be finite, got -inf"),
        ("exclusion_radius_m", "nan", r"must be finite, got 'nan'"),
        ("exclusion_radius_m", 10**400, r"must be finite, got 1000+\.\.\.$"),
        ("max_solutions", -5, r"must be 0 or more, got -5"),
        ("max_solutions", [3], r"must be a whole number, got list \[3\]"),
        ("max_solutions", float("inf"), r"must be a whole number, got inf"),
        ("seed", -1, r"'seed' must be 0 or more"),
        ("objective_shaping", [True], r"must be true or false"),
        ("solver", 3, r"must be a string, got 3"),
        ("ablation", ["none"], r"must be one of none, .*, got list"),
        ("label_matcher", "x" * 500, None),  # accepted here: the matcher checks its names
    ],
)
def test_bad_values_are_config_errors(name: str, value: object, pattern: str | None) -> None:
    if pattern is None:
        assert AgentConfig().with_params({name: value}).perception.label_matcher == value
        return
    with pytest.raises(ConfigError, match=pattern):
        AgentConfig().with_params({name: value})


def test_values_in_the_domain_are_coerced() -> None:
    config = AgentConfig().with_params(
        {"exclusion_radius_m": 2, "max_solutions": 0, "solver_seeds": 4.0, "seed": 10**20}
    )
    radius = config.solver.exclusion_radius_m
    assert radius == 2.0 and isinstance(radius, float)
    assert (config.solver.max_solutions, config.solver.seeds, config.seed) == (0, 4, 10**20)
