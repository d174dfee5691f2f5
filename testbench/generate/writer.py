"""Scenario files (testbench/v1) as text: one layout of keys, numbers to the centimetre, so one
seed always gives the same bytes.

The world is also given as a plain document (`world_document`) so the generator can build the
very layout the file describes before writing it.
"""

from __future__ import annotations

import math
import textwrap
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from testbench.generate.furnish import Item
from testbench.generate.layout import Building

WRAP_COLUMNS = 92


def num(value: float) -> str:
    """A number as files hold it: at most two decimals, no trailing zeros, no negative zero."""
    text = f"{round(float(value), 2):.2f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def vec(values: Sequence[float]) -> str:
    return "[" + ", ".join(num(v) for v in values) + "]"


def world_document(building: Building, items: Sequence[Item]) -> dict[str, Any]:
    """The `world` mapping of the scenario file, as plain data (what the YAML parses to)."""
    return {
        "rooms": [
            {"name": r.name, "min": [r.rect.x0, r.rect.y0], "max": [r.rect.x1, r.rect.y1]}
            for r in building.rooms
        ],
        "doors": [{"at": list(d.at), "width": d.width_m, "leaf": d.leaf} for d in building.doors],
        "objects": [_object_document(it) for it in items],
    }


def _object_document(item: Item) -> dict[str, Any]:
    out: dict[str, Any] = {"class": item.cls, "at": list(item.at)}
    if item.yaw_deg % 360:
        out["yaw"] = item.yaw_deg % 360
    if item.size is not None:
        out["size"] = list(item.size)
    if item.color is not None:
        out["color"] = list(item.color)
    return out


@dataclass(frozen=True)
class ScenarioText:
    """Everything a generated file holds besides the world."""

    header: Sequence[str]  # comment lines, without '# '
    name: str
    description: str
    seed: int
    start_xy: tuple[float, float]
    start_yaw_deg: float
    instruction: str
    goal_xy: tuple[float, float]
    goal_radius_m: float
    reference_path: Sequence[tuple[float, float]]
    time_s: float
    distance_m: float | None
    detector_preset: str | None


def scenario_text(s: ScenarioText, world: dict[str, Any]) -> str:
    lines = [f"# {h}" if h else "#" for h in s.header]
    lines += [
        "format: testbench/v1",
        f"name: {s.name}",
        f"description: {_quoted(s.description)}",
        f"seed: {s.seed}",
        "",
        "world:",
        "  rooms:",
    ]
    for room in world["rooms"]:
        lines.append(
            f"    - {{name: {room['name']}, min: {vec(room['min'])}, max: {vec(room['max'])}}}"
        )
    lines.append("  doors:")
    for door in world["doors"]:
        leaf = ", leaf: true" if door["leaf"] else ""
        lines.append(f"    - {{at: {vec(door['at'])}, width: {num(door['width'])}{leaf}}}")
    lines.append("  objects:")
    for obj in world["objects"]:
        parts = [f"class: {obj['class']}", f"at: {vec(obj['at'])}"]
        if "yaw" in obj:
            parts.append(f"yaw: {num(obj['yaw'])}")
        if "size" in obj:
            parts.append(f"size: {vec(obj['size'])}")
        if "color" in obj:
            parts.append(f"color: {vec(obj['color'])}")
        lines.append("    - {" + ", ".join(parts) + "}")
    lines += [
        "",
        "robot:",
        "  model: hexmove_trigger_a",
        f"  start: {{at: {vec(s.start_xy)}, yaw: {num(s.start_yaw_deg)}}}",
        "",
        "instruction: >-",
    ]
    lines += ["  " + line for line in textwrap.wrap(s.instruction, WRAP_COLUMNS - 2,
                                                    break_long_words=False,
                                                    break_on_hyphens=False)]
    lines += [
        "",
        "goal:",
        f"  at: {vec(s.goal_xy)}",
        f"  radius: {num(s.goal_radius_m)}",
        "",
        "reference_path: [" + ", ".join(vec(p) for p in s.reference_path) + "]",
        "",
        "limits:",
        f"  time_s: {num(s.time_s)}",
    ]
    if s.distance_m is not None:
        lines.append(f"  distance_m: {num(s.distance_m)}")
    if s.detector_preset is not None:
        lines += ["", "sensors:", f"  detector: {{preset: {s.detector_preset}}}"]
    lines += ["", "expect:", "  success: true", ""]
    return "\n".join(lines)


def _quoted(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def time_limit_s(path_length_m: float) -> float:
    """A generous budget for a route: 90 s plus 8 s per metre, in tens, at least 120 s."""
    return float(max(120, math.ceil((90 + 8 * path_length_m) / 10) * 10))


def distance_limit_m(path_length_m: float) -> float | None:
    """The format's default 100 m, or four times the route when that is longer."""
    need = math.ceil(4 * path_length_m / 10) * 10
    return float(need) if need > 100 else None
