"""Procedural scenarios: buildings, furniture, routes and instructions people would write.

`generate_scenario(seed, index, options)` makes scenario `index` of the set of `seed`;
`generate_set(out_dir, n, seed, options)` writes the first n of a set. See docs/generator.md.
"""

from testbench.generate.generator import GeneratedScenario, generate_scenario, generate_set
from testbench.generate.options import SPLITS, STYLES, GenerateOptions, scenario_name

__all__ = [
    "SPLITS",
    "STYLES",
    "GenerateOptions",
    "GeneratedScenario",
    "generate_scenario",
    "generate_set",
    "scenario_name",
]
