"""Reading a run.mcap back: the embedded scenario, the driven path, and metrics recomputed from it.

Replay reads the JSON evaluation topics the recorder writes (/eval/pose, /eval/collision,
/eval/plan, /eval/stop) plus the metadata and attachments, so it needs no protobuf; the Foxglove
topics can be decoded too (read_topic, through testbench.recording.read_messages) for
inspection. Paths are in the map frame, metres.
"""

from __future__ import annotations

import json
import logging
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from gcvln.types import FloatArray, Pose2D
from testbench.errors import BadInputError
from testbench.recording import check_mcap_file, read_messages
from testbench.runner.evaluation.metrics import (
    METRIC_KEYS,
    EpisodeMetrics,
    GoalDistance,
    episode_metrics,
)
from testbench.runner.recording.foxglove_geometry import pose2d_matrix
from testbench.runner.recording.messages import PlanSnapshot
from testbench.runner.recording.topics import (
    EPISODE_METADATA,
    RESULT_ATTACHMENT,
    SCENARIO_ATTACHMENT,
    TOPIC_EVAL_COLLISION,
    TOPIC_EVAL_PLAN,
    TOPIC_EVAL_POSE,
    TOPIC_EVAL_STOP,
)

if TYPE_CHECKING:
    from testbench.report.topdown import TopdownData
    from testbench.scenario import Scenario
    from testbench.world.layout import Layout

log = logging.getLogger(__name__)

AGENT_STOPS = ("stopped", "search_bound")  # the agent's own stop (method.md section 8)


@dataclass(frozen=True)
class PoseSample:
    """Ground-truth pose in map at t_s; odom is the pose source's pose in odom, if recorded."""

    t_s: float
    pose: Pose2D
    odom: Pose2D | None = None


@dataclass(frozen=True)
class Recording:
    """What replay needs from one run.mcap."""

    path: Path
    scenario_name: str
    scenario_source: str
    scenario_file: str
    overrides: tuple[str, ...]
    seed: int
    agent: str
    poses: tuple[PoseSample, ...]
    collision_times_s: tuple[float, ...]
    collision_xy: tuple[tuple[float, float], ...]
    stop_reason: str | None
    stop_t_s: float | None
    stop_by_agent: bool | None  # None: no /eval/stop (the run died before it ended)
    collisions_total: int | None  # the run's own count, when it gave one
    plans: tuple[tuple[float, PlanSnapshot], ...]
    result: dict[str, Any] | None
    message_counts: dict[str, int] = field(default_factory=dict)
    schema_names: dict[str, str] = field(default_factory=dict)
    complete: bool = True  # False when the file ended early (a crashed run)
    collision_names: tuple[str, ...] = ()  # what each located collision hit ("" unknown)

    @property
    def path_xy(self) -> FloatArray:
        """The driven ground-truth path (N, 2) in map, metres."""
        return np.array([[p.pose.x, p.pose.y] for p in self.poses], dtype=float).reshape(-1, 2)

    @property
    def sim_time_s(self) -> float:
        ends = [p.t_s for p in self.poses[-1:]] + ([self.stop_t_s] if self.stop_t_s else [])
        return max(ends, default=0.0)

    @property
    def agent_stopped(self) -> bool:
        if self.stop_by_agent is not None:
            return self.stop_by_agent
        return self.stop_reason in AGENT_STOPS

    @property
    def collisions(self) -> int:
        """The run's collision count, else the number of recorded collision events."""
        if self.collisions_total is not None:
            return self.collisions_total
        return len(self.collision_times_s)

    def final_plan(self) -> PlanSnapshot | None:
        """The last plan snapshot, its points moved into map using map -> odom at that time."""
        if not self.plans:
            return None
        t_s, plan = self.plans[-1]
        return plan_in_map(plan, self._map_from_odom(t_s))

    def _map_from_odom(self, t_s: float) -> FloatArray:
        with_odom = [p for p in self.poses if p.odom is not None]
        if not with_odom:
            return np.eye(4)
        sample = min(with_odom, key=lambda p: abs(p.t_s - t_s))
        assert sample.odom is not None
        return pose2d_matrix(sample.pose) @ np.linalg.inv(pose2d_matrix(sample.odom))


def plan_in_map(plan: PlanSnapshot, map_from_odom: FloatArray) -> PlanSnapshot:
    """A plan given in odom expressed in map (a plan already in map is returned as is)."""
    if plan.frame_id == "map":
        return plan
    m = map_from_odom

    def tf(xy: tuple[float, float]) -> tuple[float, float]:
        p = m @ np.array([xy[0], xy[1], 0.0, 1.0])
        return (float(p[0]), float(p[1]))

    from dataclasses import replace

    return PlanSnapshot(
        waypoints=tuple(replace(w, xy=tf(w.xy)) for w in plan.waypoints),
        backtracks=tuple(
            replace(b, from_xy=tf(b.from_xy), to_xy=tf(b.to_xy)) for b in plan.backtracks
        ),
        regions=tuple(
            replace(r, polygon_xy=tuple(tf(p) for p in r.polygon_xy)) for r in plan.regions
        ),
        frame_id="map",
    )


# ---------------------------------------------------------------------------------------------
# reading


def read_recording(path: Path | str) -> Recording:
    """Read a run.mcap written by EpisodeRecorder. Raises BadInputError for a missing file, a
    file that is not MCAP, or a recording without the embedded scenario. A file cut short (the
    process died) is read up to where it ends, with complete=False."""
    from mcap.exceptions import McapError
    from mcap.records import Attachment, Channel, Message, Metadata, Schema
    from mcap.stream_reader import StreamReader

    path = Path(path)
    check_mcap_file(path)
    schemas: dict[int, str] = {}
    channels: dict[int, tuple[str, int]] = {}
    counts: dict[str, int] = {}
    metadata: dict[str, dict[str, str]] = {}
    attachments: dict[str, bytes] = {}
    poses: list[PoseSample] = []
    collisions: list[float] = []
    collision_xy: list[tuple[float, float]] = []
    collision_names: list[str] = []
    plans: list[tuple[float, PlanSnapshot]] = []
    stop: dict[str, Any] | None = None
    complete = True
    with path.open("rb") as handle:
        try:
            for record in StreamReader(handle).records:
                if isinstance(record, Message):
                    topic = channels.get(record.channel_id, ("?", 0))[0]
                    counts[topic] = counts.get(topic, 0) + 1
                    if topic == TOPIC_EVAL_POSE:
                        poses.append(_pose_sample(json.loads(record.data)))
                    elif topic == TOPIC_EVAL_COLLISION:
                        body = json.loads(record.data)
                        collisions.append(float(body["t_s"]))
                        if "x" in body and "y" in body:
                            collision_xy.append((float(body["x"]), float(body["y"])))
                            collision_names.append(str(body.get("other", "")))
                    elif topic == TOPIC_EVAL_PLAN:
                        body = json.loads(record.data)
                        plans.append((float(body["t_s"]), PlanSnapshot.from_json_dict(body)))
                    elif topic == TOPIC_EVAL_STOP:
                        stop = json.loads(record.data)
                elif isinstance(record, Channel):
                    channels[record.id] = (record.topic, record.schema_id)
                elif isinstance(record, Schema):
                    schemas[record.id] = record.name
                elif isinstance(record, Metadata):
                    metadata[record.name] = dict(record.metadata)
                elif isinstance(record, Attachment):
                    attachments[record.name] = bytes(record.data)
        except (McapError, EOFError, ValueError, KeyError) as exc:
            # A run that died leaves no summary or footer; what was written is still usable.
            complete = False
            log.warning(
                "%s ends early (%s %s): reading what is there", path, type(exc).__name__, exc
            )
    episode = metadata.get(EPISODE_METADATA)
    if episode is None or SCENARIO_ATTACHMENT not in attachments:
        raise BadInputError(
            f"{path}: an MCAP file without the embedded scenario (not written by testbench run)"
        )
    result = None
    if RESULT_ATTACHMENT in attachments:
        result = json.loads(attachments[RESULT_ATTACHMENT].decode("utf-8"))
    poses.sort(key=lambda p: p.t_s)
    return Recording(
        path=path,
        scenario_name=episode.get("scenario", ""),
        scenario_source=attachments[SCENARIO_ATTACHMENT].decode("utf-8"),
        scenario_file=episode.get("scenario_file", ""),
        overrides=tuple(json.loads(episode.get("overrides", "[]"))),
        seed=int(episode.get("seed", "0")),
        agent=episode.get("agent", ""),
        poses=tuple(poses),
        collision_times_s=tuple(collisions),
        collision_xy=tuple(collision_xy),
        stop_reason=str(stop["reason"]) if stop else None,
        stop_t_s=float(stop["t_s"]) if stop else None,
        stop_by_agent=bool(stop["agent_stopped"]) if stop and "agent_stopped" in stop else None,
        collisions_total=(
            int(stop["collisions"]) if stop and stop.get("collisions") is not None else None
        ),
        plans=tuple(plans),
        result=result,
        message_counts=counts,
        schema_names={topic: schemas.get(schema_id, "") for topic, schema_id in channels.values()},
        complete=complete,
        collision_names=tuple(collision_names),
    )


def _pose_sample(body: Mapping[str, Any]) -> PoseSample:
    odom = body.get("odom")
    return PoseSample(
        float(body["t_s"]),
        Pose2D(float(body["x"]), float(body["y"]), float(body["yaw_rad"])),
        None if odom is None else Pose2D(float(odom[0]), float(odom[1]), float(odom[2])),
    )


def read_topic(path: Path | str, topic: str) -> Iterator[tuple[float, Any]]:
    """(t_s, message) of one topic in log-time order: protobuf topics decoded into protobuf
    messages (mcap-protobuf-support), JSON topics into dicts."""
    for _, log_time_ns, message in read_messages(path, [topic]):
        yield log_time_ns / 1e9, message


# ---------------------------------------------------------------------------------------------
# ground truth and metrics


@dataclass(frozen=True)
class EpisodeTruth:
    """What the metrics compare against, in map, metres: the geodesic distance to the goal, the
    reference path and the geodesic shortest path length; layout for the picture."""

    goal_distance: GoalDistance
    reference_xy: FloatArray
    shortest_path_m: float
    success_radius_m: float
    goal_xy: tuple[float, float]
    start: Pose2D
    scenario_name: str = ""
    layout: Layout | None = None
    instruction: str = ""
    robot_radius_m: float = 0.37


def recompute_metrics(recording: Recording, truth: EpisodeTruth) -> EpisodeMetrics:
    """The episode's metrics from the recorded ground-truth path, stop and collisions."""
    if not recording.poses:
        raise BadInputError(f"{recording.path}: the recording has no /eval/pose samples")
    return episode_metrics(
        recording.path_xy,
        truth.reference_xy,
        truth.goal_distance,
        truth.shortest_path_m,
        truth.success_radius_m,
        recording.agent_stopped,
        recording.collisions,
    )


def episode_truth(scenario: Scenario, seed: int | None = None) -> EpisodeTruth:
    """The ground truth a scenario's episode is measured against, built exactly as the episode
    runner builds it (testbench.runner.episode.context.build_context), so replayed metrics equal the
    run's: the 5 cm grid inflated by the robot's footprint, the geodesic distance to the goal,
    the geodesic shortest path length and the reference path."""
    from testbench.robot_model import find_robot
    from testbench.runner.episode.context import build_context

    if scenario.world is None:
        raise BadInputError(
            f"scenario '{scenario.name}' has no world: there is no ground truth to measure against"
        )
    robot = find_robot(scenario.robot.model)
    ctx = build_context(scenario, robot, scenario.seed if seed is None else seed)
    if len(ctx.reference_path_xy) == 0:
        raise BadInputError(
            f"scenario '{scenario.name}': the goal cannot be reached from the start"
        )
    return EpisodeTruth(
        goal_distance=ctx.goal_distance,
        reference_xy=np.asarray(ctx.reference_path_xy, dtype=float),
        shortest_path_m=float(ctx.shortest_path_m),
        success_radius_m=float(scenario.goal.radius),
        goal_xy=(float(ctx.goal_xy[0]), float(ctx.goal_xy[1])),
        start=ctx.start,
        scenario_name=scenario.name,
        layout=ctx.layout,
        instruction=" ".join(scenario.instruction.split()),
        robot_radius_m=robot.geometry.footprint_radius_m,
    )


def truth_from_recording(recording: Recording) -> EpisodeTruth:
    """Re-load the embedded scenario (with its --set overrides) and rebuild the ground truth."""
    from testbench.scenario import parse_scenario

    name = recording.scenario_file or f"{recording.scenario_name or 'scenario'}.yaml"
    # a world.map is relative to the scenario file the run read
    base_dir = Path(recording.scenario_file).parent if recording.scenario_file else None
    scenario = parse_scenario(
        recording.scenario_source,
        f"{recording.path}:{name}",
        list(recording.overrides),
        base_dir=base_dir,
    )
    return episode_truth(scenario, recording.seed)


def replay_result(
    recording: Recording, truth: EpisodeTruth, metrics: EpisodeMetrics
) -> dict[str, Any]:
    """result.json for the replay: the recorded result (if any) with the metric fields
    recomputed, or one built from the recording alone."""
    out: dict[str, Any] = dict(recording.result or {})
    out.setdefault("scenario", recording.scenario_name)
    out.setdefault("seed", recording.seed)
    out.setdefault("agent", recording.agent)
    out.setdefault("sim_time_s", recording.sim_time_s)
    final = recording.path_xy[-1]
    out.update(
        {key: _finite(value) for key, value in metrics.as_dict().items()},
        stop_reason=recording.stop_reason or "unknown",
        shortest_path_m=truth.shortest_path_m,
        goal_radius_m=truth.success_radius_m,
        final_xy=[float(final[0]), float(final[1])],
        replayed_from=str(recording.path),
        recording_complete=recording.complete,
    )
    return out


def metrics_differences(recorded: Mapping[str, Any], replayed: Mapping[str, Any]) -> list[str]:
    """The metric keys whose recorded and replayed values differ (floats to 1e-9)."""
    out = []
    for key in METRIC_KEYS:
        if key not in recorded:
            continue
        a, b = recorded[key], replayed.get(key)
        if isinstance(a, float) or isinstance(b, float):
            if a is None or b is None:
                if a is not b:
                    out.append(key)
            elif not math.isclose(float(a), float(b), rel_tol=1e-9, abs_tol=1e-9):
                out.append(key)
        elif a != b:
            out.append(key)
    return out


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None


# ---------------------------------------------------------------------------------------------
# the whole replay


@dataclass(frozen=True)
class ReplayOutput:
    """What `replay` computed and wrote."""

    recording: Recording
    truth: EpisodeTruth
    metrics: EpisodeMetrics
    result: dict[str, Any]
    result_path: Path
    topdown_path: Path
    differences: tuple[str, ...]  # metric keys that differ from the recorded result


def topdown_data(recording: Recording, truth: EpisodeTruth, metrics: EpisodeMetrics) -> TopdownData:
    """The picture's content for a recorded episode."""
    from testbench.report.topdown import Outcome, TopdownData

    return TopdownData(
        scenario=recording.scenario_name or truth.scenario_name,
        agent=recording.agent,
        layout=truth.layout,
        start=truth.start,
        goal_xy=truth.goal_xy,
        goal_radius_m=truth.success_radius_m,
        reference_xy=truth.reference_xy,
        path_xy=recording.path_xy,
        plan=recording.final_plan(),
        collisions_xy=recording.collision_xy,
        collision_names=recording.collision_names,
        outcome=Outcome.of(
            {**metrics.as_dict(), "stop_reason": recording.stop_reason or "unknown"}
        ),
        instruction=truth.instruction,
        robot_radius_m=truth.robot_radius_m,
    )


REPLAY_DIR = "replay"


def default_replay_dir(recording_path: Path | str) -> Path:
    """Where a replay writes when not told: `replay/` in the recording's folder."""
    return Path(recording_path).parent / REPLAY_DIR


def replay(
    path: Path | str,
    out_dir: Path | str | None = None,
    *,
    truth: EpisodeTruth | None = None,
) -> ReplayOutput:
    """Recompute an episode's metrics from its recording and redraw its picture.

    Writes OUT/result.json and OUT/topdown.png; OUT defaults to `replay/` beside the recording
    (REPLAY_DIR), so the run's own result.json and topdown.png stay as they were.
    `truth` replaces the ground truth rebuilt from the embedded scenario (for tests).
    """
    from testbench.report.topdown import draw_topdown

    recording = read_recording(path)
    truth = truth if truth is not None else truth_from_recording(recording)
    metrics = recompute_metrics(recording, truth)
    result = replay_result(recording, truth, metrics)
    out = Path(out_dir) if out_dir is not None else default_replay_dir(recording.path)
    out.mkdir(parents=True, exist_ok=True)
    result_path = out / "result.json"
    result_path.write_text(
        json.dumps({k: _json_value(v) for k, v in result.items()}, indent=2, sort_keys=True) + "\n"
    )
    topdown_path = draw_topdown(topdown_data(recording, truth, metrics), out / "topdown.png")
    differences = metrics_differences(recording.result or {}, result)
    if differences:
        log.warning("replayed metrics differ from the recorded result: %s", ", ".join(differences))
    return ReplayOutput(
        recording, truth, metrics, result, result_path, topdown_path, tuple(differences)
    )


def _json_value(value: Any) -> Any:
    """JSON has no inf/nan: such a float is written as null (as result.json does)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
