"""The JSON Schema of format testbench/v1, generated from the strict models."""

from __future__ import annotations

from typing import Any

from testbench.scenario.models import FORMAT, Scenario
from testbench.world.assets import default_catalogue


def scenario_json_schema() -> dict[str, Any]:
    """A draft 2020-12 JSON Schema of a scenario file, with descriptions and defaults."""
    schema = Scenario.model_json_schema(by_alias=True, mode="validation")
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["$id"] = "https://gcvln-testbench/schemas/testbench-v1.json"
    schema["title"] = f"Scenario ({FORMAT})"
    schema["description"] = (
        "One scenario: a world, a robot start, an instruction, a goal and what to check. "
        "Metres, seconds, newtons; angles in degrees; world frame x east, y north, z up."
    )
    objects = schema.get("$defs", {}).get("WorldObject", {}).get("properties", {})
    if "class" in objects:
        objects["class"]["enum"] = list(default_catalogue().names)
    return schema
