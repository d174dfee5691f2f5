"""`testbench plan`: the JSON contract, exit statuses, plan.png, --graph and bad input."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from testbench.cli import main
from tests.conftest import SCENARIOS_DIR

CORRIDOR = SCENARIOS_DIR / "corridor.yaml"
HALL = SCENARIOS_DIR / "hall.yaml"
KEYS = {"graph", "order", "waypoints", "final", "goal_distance", "success", "tree"}


def _plan(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, dict]:
    status = main(["plan", *argv, "--json"])
    out = capsys.readouterr().out
    return status, json.loads(out) if out.strip() else {}


@pytest.mark.skipif(not CORRIDOR.exists(), reason="scenario library not present")
def test_json_contract_and_picture(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from testbench.scenario import load_scenario

    status, data = _plan(capsys, str(CORRIDOR), "--out", str(tmp_path))
    assert set(data) >= KEYS
    assert data["final"] == data["waypoints"][-1]
    assert data["order"][0] == "w0" and data["order"][-1].startswith("w")
    scenario = load_scenario(CORRIDOR)
    assert data["waypoints"][0] == pytest.approx(list(scenario.robot.start.at))
    expected = scenario.ground_truth().geodesic_distance(data["final"], scenario.goal.at)
    assert data["goal_distance"] == pytest.approx(expected, abs=1e-3)
    assert data["goal_distance_kind"] == "geodesic"
    assert data["success"] == (data["goal_distance"] <= scenario.goal.radius)
    assert status == (0 if data["success"] else 1)
    events = [e["kind"] for e in data["tree"]["events"]]
    assert events[-1] == "done" and "advance" in events
    png = (tmp_path / "plan.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000


@pytest.mark.skipif(not HALL.exists(), reason="scenario library not present")
def test_graph_file_is_used_and_a_miss_exits_1(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    graph = tmp_path / "g.json"
    graph.write_text(json.dumps({"stage 1": {"waypoint position": "back", "connected nodes": []}}))
    status, data = _plan(capsys, str(HALL), "--graph", str(graph), "--out", str(tmp_path))
    assert status == 1 and data["success"] is False
    assert data["order"] == ["w0", "w1"]
    assert data["graph"] == {"stage 1": {"waypoint position": "back", "connected nodes": []}}
    start = (1.0, 2.0)
    # Stage "back" from yaw 0: the only waypoint lies behind the start (the hall's west end).
    assert data["final"][0] < start[0] and math.dist(data["final"], start) < 1.5
    assert (tmp_path / "plan.png").exists()


@pytest.mark.skipif(not HALL.exists(), reason="scenario library not present")
def test_bad_input_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text('{"stage 1": {"waypoint position": "sideways"}}')
    assert main(["plan", str(HALL), "--graph", str(bad), "--out", str(tmp_path)]) == 2
    assert "sideways" in capsys.readouterr().err
    assert main(["plan", str(HALL), "--graph", str(tmp_path / "missing.json")]) == 2
    assert main(["plan", str(tmp_path / "missing.yaml")]) == 2
    assert not (tmp_path / "plan.png").exists()


@pytest.mark.skipif(not HALL.exists(), reason="scenario library not present")
def test_a_node_nothing_looks_like_is_relaxed_not_fatal(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    graph = tmp_path / "g.json"
    graph.write_text(
        json.dumps(
            {
                "stage 1": {"waypoint position": "front"},
                "stage 2": {
                    "waypoint position": "front",
                    "connected nodes": [{"node": "door", "object position": "through"}],
                },
                "stage 3": {
                    "waypoint position": "left",
                    "connected nodes": [{"node": "globe", "object position": "near"}],
                },
            }
        )
    )
    status, data = _plan(capsys, str(HALL), "--graph", str(graph), "--out", str(tmp_path))
    assert data["unseen"] == ["o3.1"]
    assert data["order"] == ["w0", "w1", "o2.1", "w2", "o3.1", "w3"]
    assert data["tree"]["result"]["reason"] == "reached_goal"
    # Down the hall, through the door at x = 12, then left in the lounge: the globe, relaxed to
    # type 4, constrains nothing.
    assert len(data["waypoints"]) == 4  # start, w1, w2, w3
    assert data["waypoints"][1][0] < 12.0 < data["waypoints"][2][0]
    assert data["waypoints"][3][1] > data["waypoints"][2][1]
    assert status in (0, 1)


def _door_beyond_r_max(tmp_path: Path) -> Path:
    graph = tmp_path / "g.json"
    graph.write_text(
        json.dumps(
            {
                "stage 1": {
                    "waypoint position": "front",
                    "connected nodes": [{"node": "door", "object position": "through"}],
                }
            }
        )
    )
    return graph


@pytest.mark.skipif(not HALL.exists(), reason="scenario library not present")
def test_a_door_beyond_r_max_is_explored_toward_and_passed_by_a_stretched_stage(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The door (x = 12) is 11 m from the start, beyond r_max: the tree explores ahead and finds
    it; P1 has no solution within r_max of the stage's start, so it is solved again with r_max
    reaching the door (solver.stretch_to_landmarks) and w1 lies beyond it."""
    graph = _door_beyond_r_max(tmp_path)
    status, data = _plan(capsys, str(HALL), "--graph", str(graph), "--out", str(tmp_path))
    kinds = [e["kind"] for e in data["tree"]["events"]]
    assert "explore" in kinds and kinds.index("explore") < kinds.index("advance")
    doors = [n for n in data["tree"]["nodes"] if n["node"] == "o1.1" and n["kind"] == "solution"]
    assert doors and all(n["xy"] == [12.0, 2.0] for n in doors)
    w1 = [n for n in data["tree"]["nodes"] if n["node"] == "w1"]
    assert w1 and all(n["xy"][0] > 12.0 for n in w1)
    assert data["tree"]["result"]["reason"] == "reached_goal"
    assert status in (0, 1)  # w1 reached; whether it is the scenario's goal is not asked here


@pytest.mark.skipif(not HALL.exists(), reason="scenario library not present")
def test_without_stretching_a_door_beyond_r_max_is_not_passed_from_the_start(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The paper's fixed r_max: "through the door" places w1 within r_max of its stage's
    start, so there is no w1 and the search ends exhausted."""
    graph = _door_beyond_r_max(tmp_path)
    status, data = _plan(
        capsys, str(HALL), "--graph", str(graph), "--out", str(tmp_path),
        "--set", "agent.params.solver.stretch_to_landmarks=false",
    )  # fmt: skip
    assert not [n for n in data["tree"]["nodes"] if n["node"] == "w1"]
    assert data["tree"]["result"]["reason"] == "exhausted"
    assert status == 1


@pytest.mark.slow
def test_solver_bench_reports_both_solvers() -> None:
    from testbench.bench.figures_solver import measure

    figures = measure(quick=True)
    for name in ("raster", "slsqp"):
        assert figures[f"solver_{name}_ms_median"] > 0
        assert figures[f"solver_{name}_ms_p95"] >= figures[f"solver_{name}_ms_median"]
    assert figures["solver_ms_median"] == figures[f"solver_{figures['solver_default']}_ms_median"]
    # Both solvers agree on which problems are feasible, and on the optimum within 5 %.
    assert (
        figures["solver_raster_solved_fraction"]
        == figures["solver_raster_exhaustive_solved_fraction"]
    )
    assert abs(figures["solver_slsqp_objective_gap_mean"]) < 0.05


def test_decompose_output_feeds_plan_graph_as_it_is(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["decompose", "go through the door and stop by the sofa", "--pretty"]) == 0
    printed = capsys.readouterr().out
    assert printed.startswith('{\n  "instruction"')  # indented
    graph_file = tmp_path / "graph.json"
    graph_file.write_text(printed)
    status, data = _plan(capsys, str(HALL), "--graph", str(graph_file), "--out", str(tmp_path))
    assert status in (0, 1)
    assert data["graph"] == json.loads(printed)["graph"]


def test_a_failed_decomposition_file_is_bad_input(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    graph_file = tmp_path / "graph.json"
    graph_file.write_text(json.dumps({"instruction": "", "graph": None, "error": "empty"}))
    assert main(["plan", str(HALL), "--graph", str(graph_file)]) == 2
    assert "the decomposition failed: empty" in capsys.readouterr().err


def test_plan_takes_set_overrides(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    status, data = _plan(capsys, str(HALL), "--out", str(tmp_path))
    status_tight, tight = _plan(
        capsys, str(HALL), "--set", "goal.radius=0.01", "--out", str(tmp_path / "tight")
    )
    assert data["waypoints"] == tight["waypoints"]
    assert data["goal_distance"] > 0.01
    assert (status, status_tight) == (0, 1) and tight["success"] is False


def test_a_room_without_a_prior_is_relaxed_quietly_and_said_once(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], caplog: pytest.LogCaptureFixture
) -> None:
    """'down the hall': hall has no marker objects by design. Located by its shape
    (rooms.locate_passages), it is the region the robot walks in, so it is relaxed at INFO
    (nothing for a user to change); not located at all, it has no prior. Either way the plan's
    summary says it once, with the same reason."""
    import logging

    for extra, reason in (
        ((), "no other region is the hall"),
        (("--set", "agent.params.rooms.locate_passages=false"), "room 'hall' has no object prior"),
    ):
        caplog.clear()
        with caplog.at_level(logging.INFO, logger="gcvln"):
            assert main(["plan", str(HALL), "--out", str(tmp_path), *extra]) == 0
        out = capsys.readouterr().out
        relaxed = [r for r in caplog.records if "relaxed" in r.getMessage()]
        assert relaxed and all(r.levelno == logging.INFO for r in relaxed)
        assert out.count(reason) == 1
        assert f"relaxed     o1.1: {reason}: type 4 (by design)" in out
