"""Exit statuses from a scenario's expect block."""

from __future__ import annotations

from testbench.runner.evaluation.expectations import exit_status, unmet_expectations
from testbench.runner.evaluation.result import Result


def result(**kw: object) -> Result:
    base: dict[str, object] = dict(
        scenario="s",
        seed=0,
        success=True,
        ne=0.5,
        osr=True,
        spl=0.8,
        ndtw=0.9,
        sdtw=0.9,
        path_length=10.0,
        collisions=0,
        stop_reason="stopped",
        sim_time_s=10.0,
        wall_time_s=1.0,
        planning_ms_median=1.0,
        planning_ms_p95=2.0,
        goal_radius_m=1.0,
    )
    base.update(kw)
    r = Result(**base)  # type: ignore[arg-type]
    return r


def test_every_key_is_checked() -> None:
    r = result(success=False, spl=0.1, ne=4.0, collisions=3, stop_reason="time_limit")
    failures = unmet_expectations(
        {
            "success": True,
            "min_spl": 0.5,
            "max_ne": 2.0,
            "max_collisions": 1,
            "stop_reason": "stopped",
        },
        r,
    )
    assert len(failures) == 5
    assert unmet_expectations({"success": True, "min_spl": 0.5}, result()) == []
    assert unmet_expectations(None, result(success=False)) == []


def test_fault_exit_codes() -> None:
    faulted = result(success=False, stop_reason="fault")
    faulted.expect_met = not unmet_expectations({"success": True}, faulted)
    assert exit_status({"success": True}, faulted) == 3
    expected = result(success=False, stop_reason="fault")
    expected.expect_met = not unmet_expectations({"stop_reason": "fault"}, expected)
    assert exit_status({"stop_reason": "fault"}, expected) == 0
    failed = result(success=False)
    failed.expect_met = False
    assert exit_status({"success": True}, failed) == 1
