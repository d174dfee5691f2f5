"""The layers are contracts (pyproject.toml, import-linter): gcvln runs without the testbench,
the simulator, the bus drivers or plotting; gcvln's and testbench's layers import nothing
above them. import-linter reads the sources, so imports inside functions count too."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from tests.conftest import REPO_ROOT

FORBIDDEN = ("testbench", "pybullet", "can", "serial")
LINT_IMPORTS = (
    "import sys; from importlinter.cli import lint_imports_command; "
    "sys.exit(lint_imports_command())"
)


def _lint_imports(root: Path) -> subprocess.CompletedProcess[str]:
    """lint-imports over the gcvln and testbench sources under `root`, with its pyproject."""
    env = {**os.environ, "PYTHONPATH": str(root)}
    return subprocess.run(
        [sys.executable, "-c", LINT_IMPORTS, "--no-cache"],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )


def _copy_of_the_sources(dest: Path) -> Path:
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    for package in ("gcvln", "testbench"):
        shutil.copytree(REPO_ROOT / package, dest / package, ignore=ignore)
    shutil.copy(REPO_ROOT / "pyproject.toml", dest / "pyproject.toml")
    return dest


def _inject(module: Path, statement: str) -> None:
    """An import inside a function, which importing the module alone would never run."""
    module.write_text(
        module.read_text() + f"\n\ndef _injected() -> None:\n    {statement}  # noqa\n"
    )


def test_the_import_contracts_hold() -> None:
    out = _lint_imports(REPO_ROOT)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "0 broken" in out.stdout


def test_a_gcvln_module_importing_testbench_breaks_the_contract(tmp_path: Path) -> None:
    root = _copy_of_the_sources(tmp_path)
    _inject(root / "gcvln" / "geometry" / "grid.py", "import testbench.runner.api")
    out = _lint_imports(root)
    assert out.returncode != 0
    assert "gcvln runs without the testbench" in out.stdout and "BROKEN" in out.stdout
    assert "gcvln.geometry.grid -> testbench.runner.api" in out.stdout


def test_an_upward_import_in_testbench_breaks_its_layers(tmp_path: Path) -> None:
    root = _copy_of_the_sources(tmp_path)
    _inject(root / "testbench" / "world" / "layout.py", "from testbench.runner import api")
    out = _lint_imports(root)
    assert out.returncode != 0
    assert "testbench.world is not allowed to import testbench.runner" in out.stdout


def test_the_runner_evaluation_importing_a_suite_breaks_the_runner_layers(tmp_path: Path) -> None:
    root = _copy_of_the_sources(tmp_path)
    metrics = root / "testbench" / "runner" / "evaluation" / "metrics.py"
    _inject(metrics, "from testbench.runner.suite import run")
    out = _lint_imports(root)
    assert out.returncode != 0 and "runner layers" in out.stdout
    assert "testbench.runner.evaluation is not allowed to import testbench.runner.suite" in (
        out.stdout
    )


def test_importing_gcvln_loads_no_simulator_or_driver() -> None:
    """At run time too (a dynamic import would escape import-linter)."""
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
