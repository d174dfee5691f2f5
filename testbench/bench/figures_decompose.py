"""Decomposer figures: rule-decomposer throughput on the project's own sample instructions."""

from __future__ import annotations

import time
from typing import Any

from gcvln.instruction import RuleDecomposer
from gcvln.instruction.samples import SAMPLE_INSTRUCTIONS


def measure(quick: bool) -> dict[str, Any]:
    """decompose_per_s: instructions per second, one core, over a fixed wall-time budget."""
    decomposer = RuleDecomposer()
    budget_s = 0.3 if quick else 1.5
    for text in SAMPLE_INSTRUCTIONS:  # warm-up, and proves every sample decomposes
        decomposer.decompose(text)
    done = 0
    start = time.perf_counter()
    elapsed_s = 0.0
    while elapsed_s < budget_s:
        for text in SAMPLE_INSTRUCTIONS:
            decomposer.decompose(text)
        done += len(SAMPLE_INSTRUCTIONS)
        elapsed_s = time.perf_counter() - start
    stages = sum(len(decomposer.decompose(t).stages) for t in SAMPLE_INSTRUCTIONS)
    return {
        "decompose_per_s": round(done / elapsed_s, 1),
        "decompose_ms_mean": round(1000.0 * elapsed_s / done, 3),
        "decompose_sample_stages_mean": round(stages / len(SAMPLE_INSTRUCTIONS), 2),
    }
