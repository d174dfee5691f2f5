"""A scenario's `expect` block checked against a result, and the exit status that follows."""

from __future__ import annotations

from typing import Any

from testbench.runner.evaluation.result import Result

EXIT_OK, EXIT_EXPECTATION_FAILED, EXIT_FAULT = 0, 1, 3


def _get(expect: Any, key: str) -> Any:
    if expect is None:
        return None
    if isinstance(expect, dict):
        return expect.get(key)
    return getattr(expect, key, None)


def unmet_expectations(expect: Any, result: Result) -> list[str]:
    """Human-readable reasons for every `expect` key that does not hold (empty: all hold)."""
    failures: list[str] = []
    success = _get(expect, "success")
    if success is not None and bool(success) != result.success:
        failures.append(
            f"expected success={str(success).lower()}, got {str(result.success).lower()} "
            f"(ne {result.ne:.2f} m, radius {result.goal_radius_m:.2f} m, "
            f"stop {result.stop_reason})"
        )
    min_spl = _get(expect, "min_spl")
    if min_spl is not None and result.spl < float(min_spl):
        failures.append(f"expected spl >= {min_spl}, got {result.spl:.3f}")
    max_ne = _get(expect, "max_ne")
    if max_ne is not None and not result.ne <= float(max_ne):
        failures.append(f"expected ne <= {max_ne} m, got {result.ne:.2f} m")
    max_collisions = _get(expect, "max_collisions")
    if max_collisions is not None and result.collisions > int(max_collisions):
        failures.append(f"expected collisions <= {max_collisions}, got {result.collisions}")
    stop_reason = _get(expect, "stop_reason")
    if stop_reason is not None and str(stop_reason) != result.stop_reason:
        failures.append(f"expected stop_reason {stop_reason}, got {result.stop_reason}")
    return failures


def exit_status(expect: Any, result: Result) -> int:
    """0 when every expectation held, 1 when one failed, 3 for a fault the scenario did not
    expect."""
    if result.stop_reason == "fault" and _get(expect, "stop_reason") != "fault":
        return EXIT_FAULT
    return EXIT_OK if result.expect_met else EXIT_EXPECTATION_FAILED
