"""The failure taxonomy: each cause from hand-made agent events and trees, a CLI run that fails
for a known reason, and the counts in the suite summary."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from testbench.runner.evaluation.failure import (
    FAILURE_CAUSES,
    FailureFacts,
    TruthObject,
    classify_failure,
    failure_counts,
)
from testbench.runner.suite.run import SuiteJob, error_row, summarise, summary_markdown

HALL = Path(__file__).resolve().parents[2] / "scenarios" / "hall.yaml"

ORDER = ["w0", "o1.1", "w1", "o2.1", "w2"]
KINDS = {"w0": "waypoint", "o1.1": "room", "w1": "waypoint", "o2.1": "object", "w2": "waypoint"}
STAGES = {"w0": 0, "o1.1": 1, "w1": 1, "o2.1": 2, "w2": 2}
LABELS = {"w0": "w0", "o1.1": "lounge", "w1": "w1", "o2.1": "chair", "w2": "w2"}
GOAL = (6.0, 1.0)
CHAIRS = (TruthObject("chair", (2.0, 0.0), 0.4), TruthObject("chair", (6.0, 0.0), 0.4))
FACTS = FailureFacts(GOAL, CHAIRS)
EMPTY_FACTS = FailureFacts((0.0, 0.0))


def node(
    id_: int,
    level: int,
    status: str = "visited",
    kind: str = "solution",
    parent: int | None = None,
    xy: tuple[float, float] = (0.0, 0.0),
) -> dict[str, Any]:
    parent = id_ - 1 if parent is None and id_ > 0 else parent
    name = ORDER[level]
    return {"id": id_, "level": level, "node": name, "kind": kind, "status": status,
            "parent": parent, "xy": list(xy)}  # fmt: skip


def solved(level: int, solutions: int, explorations: int = 0) -> dict[str, Any]:
    return {"kind": "solved", "level": level, "node": ORDER[level], "solutions": solutions,
            "explorations": explorations}  # fmt: skip


def tree(
    nodes: list[dict[str, Any]], events: list[dict[str, Any]], done: int | None = None
) -> dict[str, Any]:
    return {
        "order": ORDER,
        "nodes": [node(0, 0, kind="root"), *nodes],
        "events": events,
        "result": None if done is None else {"reason": "reached_goal", "node": done},
        "node_kinds": KINDS,
        "node_stages": STAGES,
        "node_labels": LABELS,
    }


def result(stop: str, agent: str = "gcvln", success: bool = False) -> dict[str, Any]:
    return {"success": success, "stop_reason": stop, "agent": agent}


def event(kind: str, message: str = "", **fields: Any) -> dict[str, Any]:
    return {"t_s": 0.0, "kind": kind, "message": message, "fields": fields}


def test_success_has_no_failure() -> None:
    assert classify_failure(result("stopped", success=True), [], None, FACTS) is None


def test_fault() -> None:
    got = classify_failure(result("fault"), [], tree([], []), FACTS)
    assert got == {"cause": "fault", "stage": None, "node": None}
    got = classify_failure(result("interrupted"), [], tree([], []), FACTS)
    assert got is not None and got["cause"] == "fault"


def test_room_not_located() -> None:
    state = tree([], [solved(1, 0)])
    got = classify_failure(result("search_bound"), [], state, FACTS)
    assert got == {"cause": "room_not_located", "stage": 1, "node": "o1.1"}


def test_no_waypoint_solution() -> None:
    state = tree([node(1, 1)], [solved(1, 1), solved(2, 0)])
    got = classify_failure(result("time_limit"), [], state, FACTS)
    assert got == {"cause": "no_waypoint_solution", "stage": 1, "node": "w1"}


def test_landmark_not_found_after_exploring() -> None:
    explorations = [
        node(3, 3, kind="exploration", parent=2),
        node(4, 3, "dead_end", "exploration", 2),
    ]
    state = tree([node(1, 1), node(2, 2), *explorations], [solved(3, 0, 2), solved(3, 0)])
    got = classify_failure(result("search_bound"), [], state, FACTS)
    assert got == {"cause": "landmark_not_found", "stage": 2, "node": "o2.1"}


def test_a_landmark_found_on_exploring_is_not_missing() -> None:
    state = tree(
        [node(1, 1), node(2, 2), node(3, 3, kind="exploration"), node(4, 3)],
        [solved(3, 0, 1), solved(3, 1)],
    )
    got = classify_failure(result("search_bound"), [], state, FACTS)
    assert got == {"cause": "search_budget_exhausted", "stage": 2, "node": "w2"}


def test_budget_exhausted_before_the_node_was_solved() -> None:
    state = tree([node(1, 1), node(2, 2)], [solved(1, 1), solved(2, 1)])
    got = classify_failure(result("distance_limit"), [], state, FACTS)
    assert got == {"cause": "search_budget_exhausted", "stage": 2, "node": "o2.1"}


def test_stuck_when_the_last_drive_got_stuck() -> None:
    state = tree([node(1, 1), node(2, 2, "failed")], [solved(2, 1)])
    events = [event("arrived", "at w0"), event("drive_failed", "w1: stuck, 2.10 m short")]
    got = classify_failure(result("time_limit"), events, state, FACTS)
    assert got == {"cause": "stuck", "stage": 1, "node": "w1"}
    unreachable = [event("drive_failed", "w1: unreachable, 2.10 m short")]
    got = classify_failure(result("time_limit"), unreachable, state, FACTS)
    assert got is not None and got["cause"] == "search_budget_exhausted"


def test_stuck_when_the_robot_stopped_moving_after_a_stuck_report() -> None:
    state = tree([node(1, 1), node(2, 2, "failed")], [solved(2, 1)])
    events = [event("drive_failed", "w1: stuck, 2.10 m short"), event("arrived", "at w0")]
    still = tuple((float(t), 3.0, 1.0 + 0.001 * t) for t in range(0, 40))
    moving = tuple((float(t), 0.2 * t, 1.0) for t in range(0, 40))
    facts = FailureFacts(GOAL, CHAIRS, still)
    got = classify_failure(result("time_limit"), events, state, facts)
    assert got is not None and got["cause"] == "stuck"
    facts = FailureFacts(GOAL, CHAIRS, moving)
    got = classify_failure(result("time_limit"), events, state, facts)
    assert got is not None and got["cause"] == "search_budget_exhausted"


def finished_tree(chair_xy: tuple[float, float]) -> dict[str, Any]:
    nodes = [node(1, 1), node(2, 2), node(3, 3, xy=chair_xy), node(4, 4, xy=(4.0, 1.0))]
    return tree(nodes, [solved(3, 1), solved(4, 1)], done=4)


def test_wrong_instance() -> None:
    got = classify_failure(result("stopped"), [], finished_tree((2.1, 0.1)), FACTS)
    assert got == {"cause": "wrong_instance", "stage": 2, "node": "o2.1"}


def test_stopped_short_at_the_right_instance() -> None:
    got = classify_failure(result("stopped"), [], finished_tree((6.1, 0.1)), FACTS)
    assert got == {"cause": "stopped_short", "stage": 2, "node": "w2"}


def test_stopped_short_when_the_bound_object_is_no_real_one() -> None:
    got = classify_failure(result("stopped"), [], finished_tree((20.0, 9.0)), FACTS)
    assert got is not None and got["cause"] == "stopped_short"


def test_landmark_agent_causes() -> None:
    landmark = {"target": "chair"}
    wrong = [event("target", "chair at (2.00, 0.00)", xy=(2.0, 0.0)), event("stop", "near")]
    right = [event("target", "chair at (6.00, 0.00)", xy=(6.0, 0.0))]
    assert classify_failure(result("stopped", "landmark"), wrong, landmark, FACTS) == {
        "cause": "wrong_instance", "stage": None, "node": "chair"
    }  # fmt: skip
    got = classify_failure(result("stopped", "landmark"), right, landmark, FACTS)
    assert got is not None and got["cause"] == "stopped_short"
    got = classify_failure(result("search_bound", "landmark"), [], landmark, FACTS)
    assert got == {"cause": "landmark_not_found", "stage": None, "node": "chair"}
    got = classify_failure(result("time_limit", "landmark"), right, landmark, FACTS)
    assert got is not None and got["cause"] == "search_budget_exhausted"


@pytest.mark.parametrize("agent", ["gcvln", "landmark", "reference"])
@pytest.mark.parametrize(
    "stop", ["stopped", "search_bound", "time_limit", "distance_limit", "fault", "unheard_of"]
)
def test_every_failed_run_has_a_cause(agent: str, stop: str) -> None:
    for state in (None, {}, tree([], [])):
        got = classify_failure(result(stop, agent), [], state, EMPTY_FACTS)
        assert got is not None and got["cause"] in FAILURE_CAUSES
        assert set(got) == {"cause", "stage", "node"}


def test_summary_counts_failures_by_cause(tmp_path: Path) -> None:
    base = {"seed": 0, "agent": "gcvln", "spl": 0.0, "ne": 3.0, "stop_reason": "search_bound"}
    lost = {"cause": "landmark_not_found", "stage": 2, "node": "o2.1"}
    runs = [
        {**base, "scenario": "a", "success": True, "spl": 0.9, "ne": 0.4, "failure": None},
        {**base, "scenario": "b", "success": False, "failure": lost},
        {**base, "scenario": "c", "success": False, "failure": lost},
        {**base, "scenario": "d", "success": False,
         "failure": {"cause": "stuck", "stage": 1, "node": "w1"}},
    ]  # fmt: skip
    job = SuiteJob(str(tmp_path / "e.yaml"), "e", 0, (), str(tmp_path / "e"), False)
    runs.append(error_row(job, "run crashed: boom"))
    summary = summarise(runs)
    assert summary.to_json_dict()["failures_by_cause"] == {
        "landmark_not_found": 2, "stuck": 1, "fault": 1
    }  # fmt: skip
    text = summary_markdown(summary)
    table = text.split("Failures by cause:")[1].split("\n\n")[1]
    assert table.splitlines()[2:] == [
        "| landmark_not_found | 2 |",
        "| stuck | 1 |",
        "| fault | 1 |",
    ]
    assert "landmark_not_found (o2.1, stage 2)" in text
    assert failure_counts([runs[0]]) == {}
    assert "Failures by cause" not in summary_markdown(summarise([runs[0]]))


@pytest.mark.slow
def test_run_naming_an_absent_object_reports_it(tmp_path: Path) -> None:
    out = tmp_path / "run"
    done = subprocess.run(
        [
            sys.executable, "-m", "testbench", "run", str(HALL), "--no-record", "--out", str(out),
            "--set", "instruction=Walk down the hall and stop next to the piano.",
            "--set", "limits.time_s=60",
        ],
        capture_output=True, text=True, timeout=240,
    )  # fmt: skip
    assert done.returncode in (0, 1), done.stderr
    written = json.loads((out / "result.json").read_text())
    assert written["success"] is False
    assert written["failure"] == {"cause": "landmark_not_found", "stage": 2, "node": "o2.1"}
