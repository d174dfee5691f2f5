"""The method must run without the simulator, the testbench or bus drivers."""

from __future__ import annotations

import subprocess
import sys

FORBIDDEN = ("testbench", "pybullet", "can", "serial")


def test_gcvln_imports_no_simulator_or_drivers() -> None:
    code = (
        "import importlib, pkgutil, sys\n"
        "import gcvln\n"
        "for m in pkgutil.walk_packages(gcvln.__path__, 'gcvln.'):\n"
        "    importlib.import_module(m.name)\n"
        f"bad = [m for m in {FORBIDDEN!r} if m in sys.modules]\n"
        "print(','.join(bad))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "", f"gcvln imported {out.stdout.strip()}"


def test_cli_version() -> None:
    out = subprocess.run(
        [sys.executable, "-m", "testbench", "--version"], capture_output=True, text=True, check=True
    )
    assert out.stdout.startswith("testbench ")
