"""The GC-VLN agent on a scripted synthetic world (no simulator), and the hall end to end."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from gcvln.agent import Budget, GcvlnAgent, LandmarkAgent
from gcvln.config import AgentConfig
from gcvln.errors import InstructionError, PerceptionError
from gcvln.mapping.synthetic import Box
from gcvln.types import Stop
from tests.agent.harness import ROBOT, SegDetector, box_at, room, run

SOFA = 7
LABELS = {SOFA: "sofa"}


def _agent(text: str, time_s: float = 200.0, **params: object) -> GcvlnAgent:
    config = AgentConfig().with_params(params)
    return GcvlnAgent(text, ROBOT, SegDetector(LABELS), config, budget=Budget(time_s, 60.0))


def test_no_stage_is_an_error_at_construction() -> None:
    with pytest.raises(InstructionError):
        _agent("hello there")


def test_scan_turns_full_circle_in_place_before_solving() -> None:
    world = [*room(8, 6), box_at(4.0, 0.0, 1.8, 0.8, 0.8, SOFA)]
    agent = _agent("Stop next to the sofa.")
    ep = run(agent, world, max_steps=400)
    done = [e for e in ep.events if e["kind"] == "scan_done"]
    assert done, [e["kind"] for e in ep.events]
    assert done[0]["fields"]["turned_deg"] >= 355.0
    first_solve = next(i for i, e in enumerate(ep.events) if e["kind"] == "solved")
    assert first_solve > ep.events.index(done[0])
    # The scan happens in place.
    n_scan = int(done[0]["t_s"] * 20)
    assert max(math.hypot(p.x, p.y) for p in ep.poses[:n_scan]) < 0.05
    assert agent.perception.map.frames_integrated >= agent.config.scan.views


def test_reaches_the_sofa_and_stops() -> None:
    world = [*room(8, 6), box_at(4.0, 0.0, 1.8, 0.8, 0.8, SOFA)]
    ep = run(_agent("Walk forward and stop next to the sofa."), world, max_steps=2400)
    assert ep.action == Stop("stopped")
    end = ep.poses[-1]
    # Within a scenario goal radius (1.5 m) of the sofa's footprint (x 3.1..4.9, y -0.4..0.4).
    gap_x = max(3.1 - end.x, 0.0, end.x - 4.9)
    gap_y = max(abs(end.y) - 0.4, 0.0)
    assert math.hypot(gap_x, gap_y) < 1.5


def test_a_drive_that_ends_short_where_the_waypoint_holds_counts_as_arrived() -> None:
    """ "Walk forward" down a hall whose end (a block 5.1 m ahead) is beyond perception range at
    the start: w1 is solved in unknown space behind it; the drive ends before the block, still
    straight ahead of the start, so w1 moves there instead of being re-solved or backtracked."""
    world = [*room(10, 4.0), Box((5.1, -2.0, 0.0), (9.0, 2.0, 1.0))]
    text = "Walk forward, then turn left and walk forward."
    ep = run(_agent(text, time_s=120.0), world, max_steps=2400)
    kinds = [e["kind"] for e in ep.events]
    assert "drive_failed" in kinds, kinds
    accepted = [e for e in ep.events if e["kind"] == "accepted"]
    assert accepted and accepted[0]["fields"]["node"] == "w1"
    x, y = accepted[0]["fields"]["xy"]
    assert 3.5 < x < 5.1 and abs(y) < 0.7
    assert "tree_backtrack" not in kinds[: kinds.index("accepted")]
    assert ep.action == Stop("stopped")
    # Without the rule the same drive ends in a re-solve or a backtrack.
    ep_off = run(_agent(text, time_s=120.0, accept_drive_end=False), world, max_steps=2400)
    assert "accepted" not in [e["kind"] for e in ep_off.events]


def _backtrack_world() -> list:
    # The sofa stands to the right of the hall: "turn left ... sofa" has no solution from the
    # first waypoints, so the tree backtracks.
    return [*room(9, 7), box_at(3.0, -2.6, 1.6, 0.7, 0.8, SOFA)]


@pytest.mark.slow
def test_node_without_solution_backtracks() -> None:
    text = "Walk forward. Turn left and stop next to the sofa."
    ep = run(_agent(text, time_s=150.0), _backtrack_world(), max_steps=3600)
    kinds = [e["kind"] for e in ep.events]
    assert "tree_dead_end" in kinds
    assert "tree_backtrack" in kinds
    backtrack = next(e for e in ep.events if e["kind"] == "tree_backtrack")
    assert "no solution" in backtrack["fields"]["reason"] or "failed" in backtrack["message"]


@pytest.mark.slow
def test_same_seed_same_decisions() -> None:
    text = "Walk forward. Turn left and stop next to the sofa."

    def decisions() -> list[tuple[str, str]]:
        ep = run(_agent(text, time_s=60.0), _backtrack_world(), max_steps=900)
        return [(e["kind"], e["message"]) for e in ep.events if e["kind"] != "arrived"]

    a, b = decisions(), decisions()
    assert len(a) > 5
    assert a == b


def test_missing_object_ends_on_the_search_bound() -> None:
    world = room(8, 6)
    agent = _agent("Go to the piano.", time_s=30.0)
    max_steps = int(30.0 / 0.8 * 20) + 200  # the budget plus the final drive's margin
    ep = run(agent, world, max_steps=max_steps)
    assert ep.action == Stop("search_bound")
    assert ep.steps < max_steps


def test_landmark_baseline_stops_near_the_last_object() -> None:
    world = [*room(8, 6), box_at(4.5, 1.0, 1.8, 0.8, 0.8, SOFA)]
    agent = LandmarkAgent("Walk forward and stop next to the sofa.", ROBOT, SegDetector(LABELS))
    ep = run(agent, world, max_steps=1600)
    assert ep.action == Stop("stopped")
    end = ep.poses[-1]
    assert math.hypot(end.x - 4.5, end.y - 1.0) < 2.2


@pytest.mark.slow
def test_hall_end_to_end() -> None:
    from testbench.runner.api import run as run_scenario

    hall = Path(__file__).resolve().parents[2] / "scenarios" / "hall.yaml"
    result = run_scenario(hall, agent__kind="gcvln", record=False, out_dir="/tmp/gcvln-hall-test")
    assert result.success, (result.ne, result.stop_reason)
    assert result.stop_reason == "stopped"


class _FlakyDetector(SegDetector):
    """Raises PerceptionError (an HTTP detector's failure) on every other frame."""

    def __init__(self, labels: dict[int, str]) -> None:
        super().__init__(labels)
        self.calls = 0

    def detect(self, frame, prompts):
        self.calls += 1
        if self.calls % 2 == 0:
            raise PerceptionError("detector server answered 503")
        return super().detect(frame, prompts)


def test_a_failing_detector_frame_loses_its_detections_not_the_run(
    caplog: pytest.LogCaptureFixture,
) -> None:
    world = [*room(8, 6), box_at(4.0, 0.0, 1.8, 0.8, 0.8, SOFA)]
    detector = _FlakyDetector(LABELS)
    agent = GcvlnAgent("Stop next to the sofa.", ROBOT, detector, AgentConfig(),
                       budget=Budget(200.0, 60.0))  # fmt: skip
    with caplog.at_level("WARNING", logger="gcvln.agent.perception"):
        run(agent, world, max_steps=300)
    assert detector.calls >= 4
    assert agent.perception.map.frames_integrated == detector.calls
    assert any("detector failed" in r.getMessage() for r in caplog.records)


class _DeadDetector(SegDetector):
    """A detection server that stopped answering for good."""

    def detect(self, frame, prompts):
        raise PerceptionError("detector server answered 503")


def test_a_detector_failing_longer_than_the_sensor_timeout_is_a_fault() -> None:
    world = [*room(8, 6), box_at(4.0, 0.0, 1.8, 0.8, 0.8, SOFA)]
    agent = GcvlnAgent("Stop next to the sofa.", ROBOT, _DeadDetector(LABELS),
                       AgentConfig(sensor_timeout_s=2.0), budget=Budget(200.0, 60.0))  # fmt: skip
    with pytest.raises(PerceptionError, match=r"failing for 2\.\d s \(limit 2 s\).*503"):
        run(agent, world, max_steps=300)
