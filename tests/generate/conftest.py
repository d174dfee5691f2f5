"""A sample of generated scenarios shared by the generator's tests (made once per session)."""

from __future__ import annotations

import pytest

from testbench.generate import GeneratedScenario, GenerateOptions, generate_scenario

SAMPLE_SEED = 11


@pytest.fixture(scope="session")
def sample() -> list[GeneratedScenario]:
    """14 scenarios in the mixed style and 2 in each single style (22 in all)."""
    out = [generate_scenario(SAMPLE_SEED, i, GenerateOptions()) for i in range(14)]
    for style in ("stepwise", "landmark", "metric", "goal"):
        out += [generate_scenario(SAMPLE_SEED, i, GenerateOptions(style=style)) for i in (20, 21)]
    return out
