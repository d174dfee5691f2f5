"""The runner's module paths from before its subpackages still import, as the same modules."""

from __future__ import annotations

import importlib

import pytest

from testbench.runner.moved_modules import MOVED


@pytest.mark.parametrize("old", sorted(MOVED))
def test_an_old_module_path_is_the_module_it_moved_to(old: str) -> None:
    assert importlib.import_module(old) is importlib.import_module(MOVED[old])


def test_names_from_old_paths_and_the_packages_that_replaced_modules() -> None:
    from testbench.runner.evaluation.failure import classify_failure
    from testbench.runner.suite import run_suite
    from testbench.runner.suite.run import run_suite as moved

    # docs/failures.md named it testbench.runner.failure.classify_failure
    documented = importlib.import_module("testbench.runner.failure").classify_failure
    assert documented is classify_failure and run_suite is moved
    episode = importlib.import_module("testbench.runner.episode")
    assert (
        episode.run_episode is importlib.import_module("testbench.runner.episode.run").run_episode
    )
    with pytest.raises(AttributeError, match="no attribute 'no_such_name'"):
        _ = episode.no_such_name


def test_a_path_that_never_existed_is_still_not_found() -> None:
    with pytest.raises(ModuleNotFoundError):
        importlib.import_module("testbench.runner.no_such_module")
