"""Every pybullet call in the simulator names its physics client (several worlds per process)."""

from __future__ import annotations

import ast
from pathlib import Path

import testbench.sim

# Calls that take no client id (they create one) or are constants.
NO_CLIENT = {"connect"}


def test_every_pybullet_call_passes_physics_client_id() -> None:
    missing = []
    for path in sorted(Path(testbench.sim.__file__).parent.glob("*.py")):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Attribute)
                and isinstance(node.func.value, ast.Name)
                and node.func.value.id == "p"
                and node.func.attr not in NO_CLIENT
                and not any(k.arg == "physicsClientId" for k in node.keywords)
            ):
                missing.append(f"{path.name}:{node.lineno} p.{node.func.attr}")
    assert missing == []
    assert len(list(Path(testbench.sim.__file__).parent.glob("*.py"))) >= 8
