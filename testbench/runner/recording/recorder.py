"""Episode recording: one run.mcap with Foxglove well-known schemas, on simulated time.

Topics (design.md): /camera/color (foxglove.CompressedImage, jpeg), /camera/depth
(foxglove.RawImage, 16UC1 millimetres), /camera/calibration (foxglove.CameraCalibration), /tf
(foxglove.FrameTransforms: map -> odom -> base_link -> camera), /robot/pose (foxglove.PoseInFrame,
ground truth in map), /map (foxglove.Grid, the agent's occupancy: int8 -1 unknown, 0 free,
100 occupied), /objects and /plan (foxglove.SceneUpdate), /agent/events (foxglove.Log, JSON
text), /base/frames (JSON: stamp_s, direction, id, data hex), /cmd_vel (JSON: the velocity
command of each control step, base_link).

What replay needs is also written as JSON topics, so reading it back needs no protobuf:
/eval/pose (ground-truth pose in map and odometry pose per sample), /eval/collision (one
message per counted collision), /eval/plan (the agent's plan snapshots), /eval/stop (why the
episode ended). The scenario source, the --set overrides and the seed are metadata
("testbench.episode") plus the attachment scenario.yaml; the final result is the attachment
result.json and metadata "testbench.result".

Every log time is simulated time in nanoseconds (t_s * 1e9), never the wall clock.
"""

from __future__ import annotations

import json
import logging
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import cv2
import foxglove
import numpy as np
import numpy.typing as npt
from foxglove import channels as fch
from foxglove import messages as fm
from foxglove.mcap import MCAPCompression, MCAPWriteOptions

from gcvln.agent.views import occupancy_values
from gcvln.geometry.grid import GridFrame
from gcvln.types import CameraIntrinsics, Pose2D, RgbdFrame, Twist
from testbench.errors import BadInputError
from testbench.lifetime import ClosesOnExit
from testbench.runner.recording.foxglove_geometry import (
    color,
    depth_to_mm,
    frame_transform,
    log_time_ns,
    matrix_quaternion,
    pose2d_matrix,
    quaternion,
    timestamp,
    vector3,
    yaw_quaternion,
)
from testbench.runner.recording.messages import (
    Backtrack,
    BusFrame,
    ConstraintRegion,
    ObjectMark,
    PlanSnapshot,
    PlanWaypoint,
)
from testbench.runner.recording.topics import (
    BASE_FRAME,
    CAMERA_FRAME,
    EPISODE_METADATA,
    JSON_SCHEMAS,
    MAP_FRAME,
    OCCUPANCY_FREE,
    OCCUPANCY_OCCUPIED,
    OCCUPANCY_UNKNOWN,
    ODOM_FRAME,
    RECORDING_FORMAT,
    RESULT_ATTACHMENT,
    RESULT_METADATA,
    SCENARIO_ATTACHMENT,
    TOPIC_BASE_FRAMES,
    TOPIC_CALIBRATION,
    TOPIC_CMD_VEL,
    TOPIC_COLOR,
    TOPIC_DEPTH,
    TOPIC_EVAL_COLLISION,
    TOPIC_EVAL_FAULTS,
    TOPIC_EVAL_PLAN,
    TOPIC_EVAL_POSE,
    TOPIC_EVAL_STOP,
    TOPIC_EVENTS,
    TOPIC_MAP,
    TOPIC_OBJECTS,
    TOPIC_PLAN,
    TOPIC_POSE,
    TOPIC_TF,
)

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class RecorderConfig:
    """Rates and encoding. A rate of None records every sample given; depth and map are
    thinned by default to keep a run under 50 MB per simulated minute."""

    color_rate_hz: float | None = None
    depth_rate_hz: float | None = 1.0
    map_rate_hz: float | None = 0.5
    jpeg_quality: int = 80
    compression: str = "zstd"  # zstd | lz4 | none
    chunk_size_bytes: int = 4 << 20
    compression_threads: int = 0  # 0 = compress in the calling thread (deterministic, no pool)


@dataclass
class _RateGate:
    rate_hz: float | None
    next_due_s: float = -math.inf

    def due(self, t_s: float) -> bool:
        if self.rate_hz is None:
            return True
        if t_s + 1e-9 < self.next_due_s:
            return False
        period_s = 1.0 / self.rate_hz
        if math.isinf(self.next_due_s):
            self.next_due_s = t_s + period_s
        else:
            # Advance on the grid of due times so late samples do not drift the rate.
            steps = math.floor((t_s + 1e-9 - self.next_due_s) / period_s) + 1
            self.next_due_s += steps * period_s
        return True


@dataclass
class _Counts:
    by_topic: dict[str, int] = field(default_factory=dict)

    def add(self, topic: str) -> None:
        self.by_topic[topic] = self.by_topic.get(topic, 0) + 1


class EpisodeRecorder(ClosesOnExit):
    """Writes one episode to an MCAP file; use as a context manager or call close().

    path: the run.mcap to create (an existing file is replaced), or None to write no file (the
    channels then reach only other sinks on `context`, e.g. the live view). scenario_source: the
    scenario file's text, exactly as loaded; overrides: the --set key=value strings; seed: the
    episode's seed. Each record_* method takes t_s, simulated seconds since the episode start.
    """

    def __init__(
        self,
        path: Path | str | None,
        *,
        scenario_name: str,
        scenario_source: str,
        overrides: Sequence[str] = (),
        seed: int = 0,
        agent: str = "gcvln",
        scenario_file: str = "",
        options: RecorderConfig | None = None,
    ) -> None:
        self.path = Path(path) if path is not None else None
        self.options = options or RecorderConfig()
        if not 1 <= self.options.jpeg_quality <= 100:
            raise BadInputError(f"jpeg_quality must be 1..100, got {self.options.jpeg_quality}")
        compression = {
            "zstd": MCAPCompression.Zstd,
            "lz4": MCAPCompression.Lz4,
            "none": None,
        }.get(self.options.compression, "bad")
        if compression == "bad":
            raise BadInputError(
                f"unknown MCAP compression {self.options.compression!r} (zstd, lz4 or none)"
            )
        # A private context keeps two recorders in one process (a suite worker) apart.
        self._context = foxglove.Context()
        self._writer: Any = None
        if self.path is not None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._writer = foxglove.open_mcap(
                self.path,
                allow_overwrite=True,
                context=self._context,
                writer_options=MCAPWriteOptions(
                    compression=compression,  # type: ignore[arg-type]
                    profile="",
                    chunk_size=self.options.chunk_size_bytes,
                    compression_threads=self.options.compression_threads,
                ),
            )
        ctx = self._context
        self._color = fch.CompressedImageChannel(TOPIC_COLOR, context=ctx)
        self._depth = fch.RawImageChannel(TOPIC_DEPTH, context=ctx)
        self._calibration = fch.CameraCalibrationChannel(TOPIC_CALIBRATION, context=ctx)
        self._tf = fch.FrameTransformsChannel(TOPIC_TF, context=ctx)
        self._pose = fch.PoseInFrameChannel(TOPIC_POSE, context=ctx)
        self._map = fch.GridChannel(TOPIC_MAP, context=ctx)
        self._objects = fch.SceneUpdateChannel(TOPIC_OBJECTS, context=ctx)
        self._plan = fch.SceneUpdateChannel(TOPIC_PLAN, context=ctx)
        self._events = fch.LogChannel(TOPIC_EVENTS, context=ctx)
        self._json = {
            topic: foxglove.Channel(
                topic,
                schema=foxglove.Schema(
                    name=name, encoding="jsonschema", data=json.dumps(schema).encode()
                ),
                message_encoding="json",
                context=ctx,
            )
            for topic, (name, schema) in JSON_SCHEMAS.items()
        }
        self._gates = {
            TOPIC_COLOR: _RateGate(self.options.color_rate_hz),
            TOPIC_DEPTH: _RateGate(self.options.depth_rate_hz),
            TOPIC_MAP: _RateGate(self.options.map_rate_hz),
        }
        self.counts = _Counts()
        self._odom: Pose2D | None = None
        self._last_t_s = 0.0
        self._closed = False
        self._collisions = 0
        self._stop_reason: str | None = None
        if self._writer is None:
            return
        self._writer.write_metadata(
            EPISODE_METADATA,
            {
                "format": RECORDING_FORMAT,
                "scenario": scenario_name,
                "scenario_file": scenario_file,
                "overrides": json.dumps(list(overrides)),
                "seed": str(int(seed)),
                "agent": agent,
            },
        )
        self._writer.attach(
            log_time=0,
            create_time=0,
            name=SCENARIO_ATTACHMENT,
            media_type="application/yaml",
            data=scenario_source.encode("utf-8"),
        )

    @property
    def context(self) -> foxglove.Context:
        """The foxglove context every channel logs to (add a live server as another sink)."""
        return self._context

    # -- sensors -----------------------------------------------------------------------------

    def record_frame(self, t_s: float, frame: RgbdFrame) -> None:
        """A camera frame: colour as JPEG, depth as 16UC1 mm (thinned to depth_rate_hz), the
        calibration with each colour image, and base_link -> camera on /tf (from the frame's
        camera pose in odom and the latest odometry pose given to record_pose)."""
        t = self._tick(t_s)
        ns = log_time_ns(t)
        if self._gates[TOPIC_COLOR].due(t):
            bgr = cv2.cvtColor(np.ascontiguousarray(frame.rgb), cv2.COLOR_RGB2BGR)
            ok, jpeg = cv2.imencode(
                ".jpg", bgr, [cv2.IMWRITE_JPEG_QUALITY, self.options.jpeg_quality]
            )
            if not ok:
                raise ValueError("OpenCV could not encode the colour image as JPEG")
            self._color.log(
                fm.CompressedImage(
                    timestamp=timestamp(t),
                    frame_id=CAMERA_FRAME,
                    data=jpeg.tobytes(),
                    format="jpeg",
                ),
                log_time=ns,
            )
            self.counts.add(TOPIC_COLOR)
            self._log_calibration(t, frame.intrinsics)
            if self._odom is not None:
                base_from_camera = (
                    np.linalg.inv(pose2d_matrix(self._odom)) @ frame.camera_pose.matrix()
                )
                self._tf.log(
                    fm.FrameTransforms(
                        transforms=[frame_transform(t, BASE_FRAME, CAMERA_FRAME, base_from_camera)]
                    ),
                    log_time=ns,
                )
                self.counts.add(TOPIC_TF)
        if self._gates[TOPIC_DEPTH].due(t):
            mm = depth_to_mm(frame.depth_m)
            height, width = mm.shape
            self._depth.log(
                fm.RawImage(
                    timestamp=timestamp(t),
                    frame_id=CAMERA_FRAME,
                    width=width,
                    height=height,
                    encoding="16UC1",
                    step=width * 2,
                    data=mm.tobytes(),
                ),
                log_time=ns,
            )
            self.counts.add(TOPIC_DEPTH)

    def _log_calibration(self, t_s: float, k: CameraIntrinsics) -> None:
        self._calibration.log(
            fm.CameraCalibration(
                timestamp=timestamp(t_s),
                frame_id=CAMERA_FRAME,
                width=k.width,
                height=k.height,
                distortion_model="plumb_bob",
                D=[0.0] * 5,
                K=[k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0],
                R=[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
                P=[k.fx, 0.0, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0],
            ),
            log_time=log_time_ns(t_s),
        )
        self.counts.add(TOPIC_CALIBRATION)

    def record_pose(self, t_s: float, ground_truth: Pose2D, odom: Pose2D | None = None) -> None:
        """The robot's ground-truth pose in map and, if known, the odometry (pose source) pose in
        odom. Writes /robot/pose, /tf (map -> odom = ground_truth * odom^-1, odom -> base_link)
        and /eval/pose. Pass every sample the metrics are computed from: replay uses them."""
        t = self._tick(t_s)
        ns = log_time_ns(t)
        self._pose.log(
            fm.PoseInFrame(
                timestamp=timestamp(t),
                frame_id=MAP_FRAME,
                pose=fm.Pose(
                    position=vector3((ground_truth.x, ground_truth.y, 0.0)),
                    orientation=quaternion(yaw_quaternion(ground_truth.yaw)),
                ),
            ),
            log_time=ns,
        )
        self.counts.add(TOPIC_POSE)
        odom_pose = odom if odom is not None else ground_truth
        self._odom = odom_pose
        map_from_odom = pose2d_matrix(ground_truth) @ np.linalg.inv(pose2d_matrix(odom_pose))
        self._tf.log(
            fm.FrameTransforms(
                transforms=[
                    frame_transform(t, MAP_FRAME, ODOM_FRAME, map_from_odom),
                    frame_transform(t, ODOM_FRAME, BASE_FRAME, pose2d_matrix(odom_pose)),
                ]
            ),
            log_time=ns,
        )
        self.counts.add(TOPIC_TF)
        self._log_json(
            TOPIC_EVAL_POSE,
            t,
            {
                "t_s": t,
                "x": ground_truth.x,
                "y": ground_truth.y,
                "yaw_rad": ground_truth.yaw,
                "odom": None if odom is None else [odom.x, odom.y, odom.yaw],
            },
        )

    def record_base_frames(self, frames: Iterable[BusFrame]) -> None:
        """Raw CAN or serial frames, each logged at its own stamp_s (simulated seconds)."""
        for f in frames:
            self._log_json(
                TOPIC_BASE_FRAMES,
                f.stamp_s,
                {"stamp_s": f.stamp_s, "direction": f.direction, "id": f.id, "data": f.data},
            )

    def record_command(self, t_s: float, twist: Twist) -> None:
        """The velocity command sent to the base at t_s (base_link: m/s, rad/s; zero for a stop)."""
        self._log_json(
            TOPIC_CMD_VEL,
            t_s,
            {"t_s": float(t_s), "vx": twist.vx, "vy": twist.vy, "wz": twist.wz},
        )

    # -- the agent's state -------------------------------------------------------------------

    def record_map(
        self,
        t_s: float,
        occupancy: npt.NDArray[np.integer],
        grid: GridFrame,
        *,
        frame_id: str = ODOM_FRAME,
        force: bool = False,
    ) -> bool:
        """The agent's occupancy grid (values as occupancy_values: -1, 0, 100; row index grows
        with y, column with x) in frame_id, thinned to map_rate_hz unless force. Returns whether
        it was written."""
        t = self._tick(t_s)
        if not (self._gates[TOPIC_MAP].due(t) or force):
            return False
        cells = np.ascontiguousarray(occupancy, dtype=np.int8)
        if cells.shape != grid.shape:
            raise ValueError(f"occupancy shape {cells.shape} does not match the grid {grid.shape}")
        cols = cells.shape[1]
        self._map.log(
            fm.Grid(
                timestamp=timestamp(t),
                frame_id=frame_id,
                pose=fm.Pose(
                    position=vector3((grid.origin_xy[0], grid.origin_xy[1], 0.0)),
                    orientation=quaternion((0.0, 0.0, 0.0, 1.0)),
                ),
                column_count=cols,
                cell_size=fm.Vector2(x=grid.cell_m, y=grid.cell_m),
                row_stride=cols,
                cell_stride=1,
                fields=[
                    fm.PackedElementField(
                        name="occupancy", offset=0, type=fm.PackedElementFieldNumericType.Int8
                    )
                ],
                data=cells.tobytes(),
            ),
            log_time=log_time_ns(t),
        )
        self.counts.add(TOPIC_MAP)
        return True

    def record_objects(
        self, t_s: float, objects: Sequence[ObjectMark], *, frame_id: str = ODOM_FRAME
    ) -> None:
        """The semantic map's object instances (replacing the previous set) as labelled cubes."""
        t = self._tick(t_s)
        entities = []
        for obj in objects:
            pose = fm.Pose(
                position=vector3(obj.center_xyz),
                orientation=quaternion(yaw_quaternion(obj.yaw_rad)),
            )
            top = (
                obj.center_xyz[0],
                obj.center_xyz[1],
                obj.center_xyz[2] + obj.size_xyz[2] / 2 + 0.15,
            )
            entities.append(
                fm.SceneEntity(
                    timestamp=timestamp(t),
                    frame_id=frame_id,
                    id=f"object/{obj.instance}",
                    metadata=[
                        fm.KeyValuePair(key="label", value=obj.label),
                        fm.KeyValuePair(key="confidence", value=f"{obj.confidence:.3f}"),
                    ],
                    cubes=[
                        fm.CubePrimitive(
                            pose=pose,
                            size=vector3(obj.size_xyz),
                            color=color(
                                (0.2, 0.5, 0.9, 0.25 + 0.5 * min(max(obj.confidence, 0.0), 1.0))
                            ),
                        )
                    ],
                    texts=[
                        fm.TextPrimitive(
                            pose=fm.Pose(
                                position=vector3(top), orientation=quaternion((0, 0, 0, 1))
                            ),
                            billboard=True,
                            font_size=14.0,
                            scale_invariant=True,
                            color=color((1.0, 1.0, 1.0, 1.0)),
                            text=f"{obj.label} ({obj.instance})",
                        )
                    ],
                )
            )
        self._objects.log(
            fm.SceneUpdate(
                deletions=[
                    fm.SceneEntityDeletion(
                        timestamp=timestamp(t), type=fm.SceneEntityDeletionType.All
                    )
                ],
                entities=entities,
            ),
            log_time=log_time_ns(t),
        )
        self.counts.add(TOPIC_OBJECTS)

    def record_plan(self, t_s: float, plan: PlanSnapshot) -> None:
        """The agent's plan (replacing the previous one): waypoints as numbered spheres joined in
        tree order, backtracks as red arrows, constraint regions as outlines; also /eval/plan."""
        t = self._tick(t_s)
        stamp = timestamp(t)
        identity = quaternion((0.0, 0.0, 0.0, 1.0))
        entities = []
        ordered = sorted(plan.waypoints, key=lambda w: w.order)
        if ordered:
            entities.append(
                fm.SceneEntity(
                    timestamp=stamp,
                    frame_id=plan.frame_id,
                    id="plan/waypoints",
                    lines=[
                        fm.LinePrimitive(
                            type=fm.LinePrimitiveLineType.LineStrip,
                            pose=fm.Pose(position=vector3((0, 0, 0)), orientation=identity),
                            thickness=0.05,
                            points=[fm.Point3(x=w.xy[0], y=w.xy[1], z=0.05) for w in ordered],
                            color=color((1.0, 0.6, 0.0, 0.8)),
                        )
                    ],
                    spheres=[
                        fm.SpherePrimitive(
                            pose=fm.Pose(
                                position=vector3((w.xy[0], w.xy[1], 0.1)), orientation=identity
                            ),
                            size=vector3((0.3, 0.3, 0.3)),
                            color=color(_STATUS_RGBA.get(w.status, _STATUS_RGBA["planned"])),
                        )
                        for w in ordered
                    ],
                    texts=[
                        fm.TextPrimitive(
                            pose=fm.Pose(
                                position=vector3((w.xy[0], w.xy[1], 0.45)), orientation=identity
                            ),
                            billboard=True,
                            font_size=16.0,
                            scale_invariant=True,
                            color=color((1.0, 1.0, 1.0, 1.0)),
                            text=f"{w.order} {w.node}".strip(),
                        )
                        for w in ordered
                    ],
                )
            )
        for i, b in enumerate(plan.backtracks):
            dx, dy = b.to_xy[0] - b.from_xy[0], b.to_xy[1] - b.from_xy[1]
            length = math.hypot(dx, dy)
            if length < 1e-6:
                continue
            head = min(0.4, 0.4 * length)
            entities.append(
                fm.SceneEntity(
                    timestamp=stamp,
                    frame_id=plan.frame_id,
                    id=f"plan/backtrack/{i}",
                    arrows=[
                        fm.ArrowPrimitive(
                            pose=fm.Pose(
                                position=vector3((b.from_xy[0], b.from_xy[1], 0.15)),
                                orientation=quaternion(yaw_quaternion(math.atan2(dy, dx))),
                            ),
                            shaft_length=length - head,
                            shaft_diameter=0.05,
                            head_length=head,
                            head_diameter=0.15,
                            color=color((0.9, 0.1, 0.1, 0.9)),
                        )
                    ],
                )
            )
        for i, region in enumerate(plan.regions):
            if len(region.polygon_xy) < 3:
                continue
            entities.append(
                fm.SceneEntity(
                    timestamp=stamp,
                    frame_id=plan.frame_id,
                    id=f"plan/region/{i}",
                    metadata=[fm.KeyValuePair(key="node", value=region.node)],
                    lines=[
                        fm.LinePrimitive(
                            type=fm.LinePrimitiveLineType.LineLoop,
                            pose=fm.Pose(position=vector3((0, 0, 0)), orientation=identity),
                            thickness=0.03,
                            points=[fm.Point3(x=p[0], y=p[1], z=0.02) for p in region.polygon_xy],
                            color=color((0.3, 0.8, 0.3, 0.8)),
                        )
                    ],
                )
            )
        self._plan.log(
            fm.SceneUpdate(
                deletions=[
                    fm.SceneEntityDeletion(timestamp=stamp, type=fm.SceneEntityDeletionType.All)
                ],
                entities=entities,
            ),
            log_time=log_time_ns(t),
        )
        self.counts.add(TOPIC_PLAN)
        self._log_json(TOPIC_EVAL_PLAN, t, {"t_s": t, **plan.to_json_dict()})

    def record_event(
        self,
        t_s: float,
        event: str,
        data: Mapping[str, Any] | None = None,
        *,
        level: str = "info",
    ) -> None:
        """One of the agent's structured decision events; the Log message is JSON
        {"event": event, ...data}. level: debug, info, warning, error."""
        t = self._tick(t_s)
        payload = {"event": event, **(dict(data) if data else {})}
        self._events.log(
            fm.Log(
                timestamp=timestamp(t),
                level=_LOG_LEVELS.get(level, fm.LogLevel.Info),
                message=json.dumps(payload, default=_json_default, sort_keys=True),
                name="agent",
            ),
            log_time=log_time_ns(t),
        )
        self.counts.add(TOPIC_EVENTS)

    # -- evaluation --------------------------------------------------------------------------

    def record_collision(self, t_s: float, at: Pose2D | None = None, other: str = "") -> None:
        """One counted collision (replay counts these messages)."""
        t = self._tick(t_s)
        self._collisions += 1
        body: dict[str, Any] = {"t_s": t, "other": other}
        if at is not None:
            body.update(x=at.x, y=at.y)
        self._log_json(TOPIC_EVAL_COLLISION, t, body)

    def record_fault(self, t_s: float, event: str, index: int, fault_type: str) -> None:
        """A scenario fault began (event "start") or ended ("end") at t_s (file order index)."""
        body = {"t_s": self._tick(t_s), "event": event, "index": index, "type": fault_type}
        self._log_json(TOPIC_EVAL_FAULTS, t_s, body)

    def record_fault_summary(self, t_s: float, faults: list[dict[str, Any]]) -> None:
        """What each scenario fault did (result.json's `faults`), once at the end."""
        self._log_json(TOPIC_EVAL_FAULTS, t_s, {"t_s": t_s, "event": "summary", "faults": faults})

    def record_stop(
        self,
        t_s: float,
        reason: str,
        *,
        agent_stopped: bool | None = None,
        collisions: int | None = None,
    ) -> None:
        """Why the episode ended: a stop_reason of the evaluation (stopped, search_bound,
        time_limit, distance_limit, fault). agent_stopped: whether the agent itself stopped
        (default: reason is stopped or search_bound). collisions: the run's collision count, if
        it counts them itself (replay then uses it instead of counting record_collision calls)."""
        t = self._tick(t_s)
        self._stop_reason = reason
        stopped = reason in ("stopped", "search_bound") if agent_stopped is None else agent_stopped
        body = {"t_s": t, "reason": reason, "agent_stopped": bool(stopped)}
        body["collisions"] = None if collisions is None else int(collisions)
        self._log_json(TOPIC_EVAL_STOP, t, body)

    def close(self, result: Mapping[str, Any] | None = None) -> None:
        """Finish the file; `result` (the result.json dict) is stored for replay. Idempotent."""
        if self._closed:
            return
        self._closed = True
        if self._writer is None:
            return
        if result is not None:
            text = json.dumps(dict(result), indent=2, sort_keys=True, default=_json_default)
            self._writer.attach(
                log_time=log_time_ns(self._last_t_s),
                create_time=log_time_ns(self._last_t_s),
                name=RESULT_ATTACHMENT,
                media_type="application/json",
                data=text.encode("utf-8"),
            )
            self._writer.write_metadata(RESULT_METADATA, {"json": text})
        self._writer.close()
        log.info("recorded %s (%s)", self.path, dict(sorted(self.counts.by_topic.items())))

    # -- internals ---------------------------------------------------------------------------

    def _tick(self, t_s: float) -> float:
        if self._closed:
            raise RuntimeError(f"recording {self.path} is already closed")
        t = float(t_s)
        log_time_ns(t)  # validates
        self._last_t_s = max(self._last_t_s, t)
        return t

    def _log_json(self, topic: str, t_s: float, body: Mapping[str, Any]) -> None:
        t = self._tick(t_s)
        self._json[topic].log(
            json.dumps(body, default=_json_default, allow_nan=False).encode("utf-8"),
            log_time=log_time_ns(t),
        )
        self.counts.add(topic)


_STATUS_RGBA = {
    "planned": (1.0, 0.6, 0.0, 0.9),
    "current": (1.0, 1.0, 0.0, 1.0),
    "reached": (0.1, 0.8, 0.2, 1.0),
    "abandoned": (0.6, 0.6, 0.6, 0.7),
}

_LOG_LEVELS = {
    "debug": fm.LogLevel.Debug,
    "info": fm.LogLevel.Info,
    "warning": fm.LogLevel.Warning,
    "error": fm.LogLevel.Error,
}


def _json_default(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (set, frozenset, tuple)):
        return list(value)
    if isinstance(value, Path):
        return str(value)
    if hasattr(value, "__dataclass_fields__"):
        return asdict(value)
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


# The names from recording_topics, recording_messages and foxglove_geometry are re-exported:
# they were defined here first and replay, the agent views and tests import them from here.
__all__ = [
    "BASE_FRAME",
    "CAMERA_FRAME",
    "EPISODE_METADATA",
    "MAP_FRAME",
    "OCCUPANCY_FREE",
    "OCCUPANCY_OCCUPIED",
    "OCCUPANCY_UNKNOWN",
    "ODOM_FRAME",
    "RECORDING_FORMAT",
    "RESULT_ATTACHMENT",
    "RESULT_METADATA",
    "SCENARIO_ATTACHMENT",
    "TOPIC_BASE_FRAMES",
    "TOPIC_CALIBRATION",
    "TOPIC_CMD_VEL",
    "TOPIC_COLOR",
    "TOPIC_DEPTH",
    "TOPIC_EVAL_COLLISION",
    "TOPIC_EVAL_PLAN",
    "TOPIC_EVAL_POSE",
    "TOPIC_EVAL_STOP",
    "TOPIC_EVENTS",
    "TOPIC_MAP",
    "TOPIC_OBJECTS",
    "TOPIC_PLAN",
    "TOPIC_POSE",
    "TOPIC_TF",
    "Backtrack",
    "BusFrame",
    "ConstraintRegion",
    "EpisodeRecorder",
    "ObjectMark",
    "PlanSnapshot",
    "PlanWaypoint",
    "RecorderConfig",
    "depth_to_mm",
    "matrix_quaternion",
    "occupancy_values",
    "pose2d_matrix",
    "yaw_quaternion",
]
