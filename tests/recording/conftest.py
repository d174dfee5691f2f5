"""Shared synthetic recordings (made once per test session, they take a second or two)."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.recording.synthetic import SyntheticEpisode, record_synthetic


@pytest.fixture(scope="session")
def short_recording(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, SyntheticEpisode]:
    path = tmp_path_factory.mktemp("rec") / "run.mcap"
    episode = record_synthetic(
        path,
        12.0,
        collisions_at_s=(3.0, 7.5),
        result={"scenario": "synthetic_hall", "seed": 3, "success": True, "collisions": 2},
    )
    return path, episode
