"""The files a run leaves behind: result.json, run.mcap (unless --no-record), topdown.png, and
with --record-format ros2 a ROS 2 bag of run.mcap in ros2/. With a live view (--live) the
recorder's channels are also served over the Foxglove WebSocket protocol while the run goes on.

The recording adapter moves what the runner sees each control step (ground-truth and odometry
poses, camera frames, velocity commands, collisions, bus frames) and what the agent exposes
(decision events, its map, object instances and plan, when it offers those views) into the
episode recorder.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from gcvln.types import Pose2D, PoseStamped, RgbdFrame, Twist
from testbench.runner.episode.context import EpisodeContext
from testbench.runner.episode.run import EpisodeTrace, RunConfig
from testbench.runner.evaluation.result import Result
from testbench.runner.recording.live import LiveConfig
from testbench.scenario import Scenario
from testbench.sim.simulation import Simulation

log = logging.getLogger(__name__)

AGENT_VIEW_PERIOD_S = 1.0  # plan and objects snapshots; the map is thinned by the recorder
RECORD_FORMATS = ("mcap", "ros2")
ROS2_BAG_DIR = "ros2"  # beside run.mcap, with --record-format ros2


class EpisodeRecording:
    """Feeds one episode into an EpisodeRecorder (the runner calls camera/control/finish)."""

    def __init__(
        self, recorder: Any, sim: Simulation, base: Any, start: Pose2D, live: Any = None
    ) -> None:
        self.recorder = recorder
        self.live = live  # a LiveServer on the recorder's context, told the simulated time
        self.sim = sim
        self.base = base
        self._collisions = 0
        self._next_view_s = 0.0
        self._samples = 1
        self._last = start
        self.plan: Any = None
        self._active_faults: frozenset[int] = frozenset()
        recorder.record_pose(0.0, start, Pose2D())  # the trace starts at the start pose

    def camera(self, t_s: float, frame: RgbdFrame) -> None:
        self.recorder.record_frame(t_s, frame)

    def control(
        self, t_s: float, sim: Simulation, pose: PoseStamped | None, action: Any, agent: Any
    ) -> None:
        rec = self.recorder
        true_pose = sim.true_pose()
        rec.record_pose(t_s, true_pose, pose.pose if pose is not None else None)
        if self.live is not None:
            self.live.broadcast_time(round(t_s * 1e9))
        # what the runner sends: the agent's twist, zero for a stop (the base is zeroed then)
        rec.record_command(t_s, action if isinstance(action, Twist) else Twist())
        self._samples += 1
        self._last = true_pose
        while self._collisions < sim.collisions:
            _, hit_pose, other = sim.collision(self._collisions)
            self._collisions += 1
            rec.record_collision(t_s, at=hit_pose, other=other)
        self._fault_changes(t_s, sim)
        frames = self.base.drain_frames()
        if frames:
            rec.record_base_frames(frames)
        drain = getattr(agent, "drain_events", None)
        if drain is not None:
            for event in drain():
                data = {k: v for k, v in event.items() if k not in ("kind", "t_s", "level")}
                rec.record_event(
                    float(event.get("t_s", t_s)),
                    str(event.get("kind", "event")),
                    data,
                    level=str(event.get("level", "info")),
                )
        if t_s >= self._next_view_s:
            self._next_view_s = t_s + AGENT_VIEW_PERIOD_S
            self._record_views(t_s, agent)

    def _fault_changes(self, t_s: float, sim: Simulation) -> None:
        """Faults that began or ended since the last control step: /eval/faults and the
        decision log, so a reader sees a camera stop where it happened."""
        active = sim.faults.active_indices(t_s)
        if active == self._active_faults:
            return
        ended, began = self._active_faults - active, active - self._active_faults
        for event, indices in (("end", ended), ("start", began)):
            for index in sorted(indices):
                fault = sim.faults.faults[index]
                self.recorder.record_fault(t_s, event, index, fault.type)
                params = {k: v for k, v in fault.params.items() if k != "force"}
                self.recorder.record_event(
                    t_s,
                    f"fault_{event}",
                    {"fault": fault.type, "index": index, **params},
                    level="warning" if event == "start" else "info",
                )
        self._active_faults = active

    def _record_views(self, t_s: float, agent: Any) -> None:
        from testbench.runner.recording.agent_views import map_of, objects_of, plan_of

        grid = map_of(agent)
        if grid is not None:
            self.recorder.record_map(t_s, grid[0], grid[1])
        objects = objects_of(agent)
        if objects is not None:
            self.recorder.record_objects(t_s, objects)
        plan = plan_of(agent)
        if plan is not None:
            self.plan = plan
            self.recorder.record_plan(t_s, plan)

    def finish(self, result: Result, trace: EpisodeTrace) -> None:
        # A run that ended between taking a sample and the agent's step (a fault) still
        # records every trace sample, so replay measures exactly the path the run measured.
        for i in range(self._samples, min(len(trace.path_xy), len(trace.stamps_s))):
            x, y = trace.path_xy[i]
            self.recorder.record_pose(trace.stamps_s[i], Pose2D(x, y, self._last.yaw))
        frames = self.base.drain_frames()  # the zero and brake frames sent while closing
        if frames:
            self.recorder.record_base_frames(frames)
        t_end = trace.stamps_s[-1] if trace.stamps_s else 0.0
        self.recorder.record_fault_summary(t_end, result.faults)
        self.recorder.record_stop(
            t_end,
            result.stop_reason,
            agent_stopped=trace.agent_stopped,
            collisions=result.collisions,
        )
        self.recorder.close(result.to_json_dict())


class ArtefactWriter:
    """Creates the episode's recorder and writes the artefacts when the episode ends."""

    def __init__(
        self,
        out_dir: Path,
        scenario: Scenario,
        source_text: str | None,
        overrides: Sequence[str],
        options: RunConfig,
        record: bool,
        record_format: str = "mcap",
        live: LiveConfig | None = None,
    ) -> None:
        from testbench.errors import BadInputError

        if record_format not in RECORD_FORMATS:
            raise BadInputError(
                f"unknown record format {record_format!r} ({', '.join(RECORD_FORMATS)})"
            )
        self.record_format = record_format
        self.out_dir = out_dir
        self.scenario = scenario
        self.source_text = source_text
        self.overrides = list(overrides)
        self.options = options
        self.record = record
        self.recording: EpisodeRecording | None = None
        self.agent: Any = None
        self.live = live
        self.live_server: Any = None

    def recorder_factory(self, ctx: EpisodeContext, sim: Simulation, base: Any, agent: Any) -> Any:
        self.agent = agent
        if not self.record and self.live is None:
            return None
        from testbench.runner.recording.recorder import EpisodeRecorder

        if self.live is not None:
            from testbench.runner.recording.live import check_port_free

            check_port_free(self.live.host, self.live.port)  # before run.mcap is created

        source = self.source_text
        if source is None:
            path = getattr(self.scenario, "_source_path", None)
            source = Path(path).read_text(encoding="utf-8") if path else ""
        recorder = EpisodeRecorder(
            self.out_dir / "run.mcap" if self.record else None,
            scenario_name=self.scenario.name,
            scenario_source=source,
            overrides=self.overrides,
            seed=ctx.seed,
            agent=self.scenario.agent.kind,
            scenario_file=str(getattr(self.scenario, "_source_path", "") or ""),
        )
        if self.live is not None:
            from testbench.runner.recording.live import LiveServer

            try:
                self.live_server = LiveServer(
                    recorder.context, self.live, name=f"testbench {self.scenario.name}"
                )
            except BaseException:
                recorder.close()
                raise
        self.recording = EpisodeRecording(recorder, sim, base, ctx.start, self.live_server)
        return self.recording

    def close(self) -> None:
        """Stop the live view, if one is serving (the run has ended, or failed)."""
        if self.live_server is not None:
            self.live_server.stop()

    def finish(self, result: Result, trace: EpisodeTrace, ctx: EpisodeContext) -> None:
        result.write(self.out_dir / "result.json")
        try:
            self._draw(result, trace, ctx)
        except Exception:  # a picture must never cost the user the run's result
            log.exception("could not draw topdown.png")
        if self.record and self.record_format == "ros2":
            self._write_bag()

    def _write_bag(self) -> None:
        from testbench.runner.ros2.export import export_ros2

        try:
            export_ros2(self.out_dir / "run.mcap", self.out_dir / ROS2_BAG_DIR)
        except Exception as exc:  # the bag is a copy: run.mcap and result.json stand
            log.error("could not write the ROS 2 bag: %s: %s", type(exc).__name__, exc)

    def _draw(self, result: Result, trace: EpisodeTrace, ctx: EpisodeContext) -> None:
        from testbench.report.topdown import Outcome, TopdownData, draw_topdown
        from testbench.runner.recording.agent_views import plan_of
        from testbench.runner.recording.replay import plan_in_map

        plan = plan_of(self.agent) if self.agent is not None else None
        if plan is not None:
            plan = plan_in_map(plan, _map_from_odom(ctx))
        robot_radius = ctx.truth.footprint_radius_m
        data = TopdownData(
            scenario=self.scenario.name,
            agent=self.scenario.agent.kind,
            layout=ctx.layout,
            start=ctx.start,
            goal_xy=(float(ctx.goal_xy[0]), float(ctx.goal_xy[1])),
            goal_radius_m=self.scenario.goal.radius,
            reference_xy=np.asarray(ctx.reference_path_xy, dtype=float),
            path_xy=np.asarray(trace.path_xy, dtype=float),
            plan=plan,
            collisions_xy=[(x, y) for x, y, _ in trace.collisions],
            collision_names=[name for _, _, name in trace.collisions],
            outcome=Outcome.of(result.to_json_dict()),
            instruction=" ".join(self.scenario.instruction.split()),
            robot_radius_m=robot_radius,
        )
        draw_topdown(data, self.out_dir / "topdown.png")


def _map_from_odom(ctx: EpisodeContext) -> Any:
    """4x4 map <- odom: the odom frame is the start pose (drift is not known to the plan)."""
    from testbench.runner.recording.foxglove_geometry import pose2d_matrix

    return pose2d_matrix(ctx.start)
