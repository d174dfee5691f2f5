"""Colours shared by the report pictures (one place, so plan.png and topdown.png agree)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

DRIVEN_HEX = "#1f5fd6"

COLORS: dict[str, Any] = {
    "outside": "#d9d9d9",
    "wall": "#3b3b3b",
    "door": "#c08a3e",
    "door_frame": "#8b5a2b",
    "driven": DRIVEN_HEX,
    "reference": "#2ca02c",
    "goal": "#d62728",
    "goal_rgb": (0.84, 0.15, 0.16),
    "start": "#111111",
    "success": "#1a9641",
    "failure": "#d7191c",
    "waypoint": "#ff8c00",
    "backtrack": "#c2185b",
    "region": "#00838f",
    "region_rgb": (0.0, 0.51, 0.56),
    "collision": "#e31a1c",
}


def hex_rgb(color: str) -> tuple[int, int, int]:
    """'#rrggbb' -> (r, g, b) in 0..255."""
    c = color.lstrip("#")
    return (int(c[0:2], 16), int(c[2:4], 16), int(c[4:6], 16))


def lighten(rgb: Sequence[float], amount: float) -> tuple[float, float, float]:
    """Blend an RGB colour (0..1) toward white (amount > 0) or black (amount < 0)."""
    if amount >= 0:
        r, g, b = (c + (1.0 - c) * amount for c in rgb[:3])
    else:
        r, g, b = (c * (1.0 + amount) for c in rgb[:3])
    return (float(r), float(g), float(b))
