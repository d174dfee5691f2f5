"""Episode recording: one run.mcap with Foxglove well-known schemas, on simulated time.

Topics (design.md): /camera/color (foxglove.CompressedImage, jpeg), /camera/depth
(foxglove.RawImage, 16UC1 millimetres), /camera/calibration (foxglove.CameraCalibration), /tf
(foxglove.FrameTransforms: map -> odom -> base_link -> camera), /robot/pose (foxglove.PoseInFrame,
ground truth in map), /map (foxglove.Grid, the agent's occupancy: int8 -1 unknown, 0 free,
100 occupied), /objects and /plan (foxglove.SceneUpdate), /agent/events (foxglove.Log, JSON
text), /base/frames (JSON: stamp_s, direction, id, data hex).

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
from typing import Any, Protocol

import cv2
import foxglove
import numpy as np
import numpy.typing as npt
from foxglove import channels as fch
from foxglove import messages as fm
from foxglove.mcap import MCAPCompression, MCAPWriteOptions

from gcvln.geometry.grid import GridFrame
from gcvln.types import CameraIntrinsics, Pose2D, RgbdFrame
from testbench.errors import BadInputError
from testbench.lifetime import ClosesOnExit

log = logging.getLogger(__name__)

RECORDING_FORMAT = "testbench-recording/1"
EPISODE_METADATA = "testbench.episode"
RESULT_METADATA = "testbench.result"
SCENARIO_ATTACHMENT = "scenario.yaml"
RESULT_ATTACHMENT = "result.json"

MAP_FRAME = "map"
ODOM_FRAME = "odom"
BASE_FRAME = "base_link"
CAMERA_FRAME = "camera"  # the colour camera's optical frame (x right, y down, z forward)

TOPIC_COLOR = "/camera/color"
TOPIC_DEPTH = "/camera/depth"
TOPIC_CALIBRATION = "/camera/calibration"
TOPIC_TF = "/tf"
TOPIC_POSE = "/robot/pose"
TOPIC_MAP = "/map"
TOPIC_OBJECTS = "/objects"
TOPIC_PLAN = "/plan"
TOPIC_EVENTS = "/agent/events"
TOPIC_BASE_FRAMES = "/base/frames"
TOPIC_EVAL_POSE = "/eval/pose"
TOPIC_EVAL_COLLISION = "/eval/collision"
TOPIC_EVAL_PLAN = "/eval/plan"
TOPIC_EVAL_STOP = "/eval/stop"

OCCUPANCY_UNKNOWN = -1
OCCUPANCY_FREE = 0
OCCUPANCY_OCCUPIED = 100

_NUMBER = {"type": "number"}
_JSON_SCHEMAS: dict[str, tuple[str, dict[str, Any]]] = {
    TOPIC_BASE_FRAMES: (
        "testbench.BusFrame",
        {
            "type": "object",
            "properties": {
                "stamp_s": _NUMBER,
                "direction": {"type": "string", "enum": ["tx", "rx"]},
                "id": {"type": "integer"},
                "data": {"type": "string", "description": "payload bytes, lower-case hex"},
            },
            "required": ["stamp_s", "direction", "id", "data"],
        },
    ),
    TOPIC_EVAL_POSE: (
        "testbench.PoseSample",
        {
            "type": "object",
            "description": "ground-truth pose in map (x, y m; yaw_rad), odometry pose in odom",
            "properties": {
                "t_s": _NUMBER,
                "x": _NUMBER,
                "y": _NUMBER,
                "yaw_rad": _NUMBER,
                "odom": {"type": ["array", "null"], "items": _NUMBER},
            },
            "required": ["t_s", "x", "y", "yaw_rad"],
        },
    ),
    TOPIC_EVAL_COLLISION: (
        "testbench.Collision",
        {
            "type": "object",
            "properties": {"t_s": _NUMBER, "x": _NUMBER, "y": _NUMBER, "other": {"type": "string"}},
            "required": ["t_s"],
        },
    ),
    TOPIC_EVAL_PLAN: (
        "testbench.PlanSnapshot",
        {
            "type": "object",
            "properties": {
                "t_s": _NUMBER,
                "frame_id": {"type": "string"},
                "waypoints": {"type": "array"},
                "backtracks": {"type": "array"},
                "regions": {"type": "array"},
            },
            "required": ["t_s", "waypoints"],
        },
    ),
    TOPIC_EVAL_STOP: (
        "testbench.Stop",
        {
            "type": "object",
            "properties": {
                "t_s": _NUMBER,
                "reason": {"type": "string"},
                "agent_stopped": {"type": "boolean"},
                "collisions": {"type": ["integer", "null"]},
            },
            "required": ["t_s", "reason", "agent_stopped"],
        },
    ),
}


# ---------------------------------------------------------------------------------------------
# What the agent and the runner hand the recorder (plain data, also read back by replay)


@dataclass(frozen=True)
class ObjectMark:
    """An object instance to draw: centre (x, y, z) and size (x, y, z) in metres, yaw in rad."""

    instance: str
    label: str
    center_xyz: tuple[float, float, float]
    size_xyz: tuple[float, float, float] = (0.5, 0.5, 0.5)
    yaw_rad: float = 0.0
    confidence: float = 1.0


@dataclass(frozen=True)
class PlanWaypoint:
    """A solved waypoint: `order` is its 1-based position in the tree's visiting order, `level`
    its depth in the navigation tree, `node` the graph node it solves; status is one of
    planned, current, reached, abandoned."""

    order: int
    xy: tuple[float, float]
    node: str = ""
    level: int = 0
    status: str = "planned"


@dataclass(frozen=True)
class Backtrack:
    """A backtrack in the navigation tree: the robot went back from from_xy to to_xy."""

    from_xy: tuple[float, float]
    to_xy: tuple[float, float]
    level: int = 0


@dataclass(frozen=True)
class ConstraintRegion:
    """The feasible region of one node's constraints, as a polygon (x, y) in metres."""

    node: str
    polygon_xy: tuple[tuple[float, float], ...]
    kind: str = ""


@dataclass(frozen=True)
class PlanSnapshot:
    """The agent's whole plan at one time (each snapshot replaces the previous one)."""

    waypoints: tuple[PlanWaypoint, ...] = ()
    backtracks: tuple[Backtrack, ...] = ()
    regions: tuple[ConstraintRegion, ...] = ()
    frame_id: str = ODOM_FRAME

    def to_json_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_json_dict(cls, data: Mapping[str, Any]) -> PlanSnapshot:
        def xy(value: Sequence[float]) -> tuple[float, float]:
            return (float(value[0]), float(value[1]))

        return cls(
            waypoints=tuple(
                PlanWaypoint(
                    order=int(w["order"]),
                    xy=xy(w["xy"]),
                    node=str(w.get("node", "")),
                    level=int(w.get("level", 0)),
                    status=str(w.get("status", "planned")),
                )
                for w in data.get("waypoints", ())
            ),
            backtracks=tuple(
                Backtrack(xy(b["from_xy"]), xy(b["to_xy"]), int(b.get("level", 0)))
                for b in data.get("backtracks", ())
            ),
            regions=tuple(
                ConstraintRegion(
                    str(r["node"]), tuple(xy(p) for p in r["polygon_xy"]), str(r.get("kind", ""))
                )
                for r in data.get("regions", ())
            ),
            frame_id=str(data.get("frame_id", ODOM_FRAME)),
        )


class BusFrame(Protocol):
    """A raw bus frame (testbench.hal.framelog.FrameRecord has this shape)."""

    @property
    def stamp_s(self) -> float: ...
    @property
    def direction(self) -> str: ...
    @property
    def id(self) -> int: ...
    @property
    def data(self) -> str: ...


@dataclass(frozen=True)
class RecorderOptions:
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


# ---------------------------------------------------------------------------------------------
# Geometry helpers (REP-103 frames, quaternions x, y, z, w)


def yaw_quaternion(yaw_rad: float) -> tuple[float, float, float, float]:
    return (0.0, 0.0, math.sin(yaw_rad / 2.0), math.cos(yaw_rad / 2.0))


def matrix_quaternion(rotation: npt.ArrayLike) -> tuple[float, float, float, float]:
    """A 3x3 rotation matrix as a unit quaternion (x, y, z, w) with w >= 0."""
    r = np.asarray(rotation, dtype=float)
    trace = r[0, 0] + r[1, 1] + r[2, 2]
    if trace > 0.0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = ((r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s, s / 4)
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        q = (s / 4, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s, (r[2, 1] - r[1, 2]) / s)
    elif r[1, 1] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        q = ((r[0, 1] + r[1, 0]) / s, s / 4, (r[1, 2] + r[2, 1]) / s, (r[0, 2] - r[2, 0]) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        q = ((r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, s / 4, (r[1, 0] - r[0, 1]) / s)
    norm = math.sqrt(sum(c * c for c in q))
    sign = -1.0 if q[3] < 0 else 1.0
    x, y, z, w = (sign * c / norm for c in q)
    return (x, y, z, w)


def pose2d_matrix(pose: Pose2D) -> npt.NDArray[np.float64]:
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    out = np.eye(4)
    out[:2, :2] = [[c, -s], [s, c]]
    out[:2, 3] = [pose.x, pose.y]
    return out


def occupancy_values(
    occupied: npt.NDArray[np.bool_], free: npt.NDArray[np.bool_]
) -> npt.NDArray[np.int8]:
    """Boolean layers -> the /map cell values: 100 occupied, 0 free, -1 unknown."""
    out = np.full(occupied.shape, OCCUPANCY_UNKNOWN, dtype=np.int8)
    out[free] = OCCUPANCY_FREE
    out[occupied] = OCCUPANCY_OCCUPIED
    return out


def depth_to_mm(depth_m: npt.NDArray[np.floating]) -> npt.NDArray[np.uint16]:
    """Metres -> 16UC1 millimetres; 0 stays 0 (no return), non-finite -> 0, clipped at 65.535 m."""
    d = np.asarray(depth_m, dtype=np.float64)
    mm = np.where(np.isfinite(d), np.rint(d * 1000.0), 0.0)
    return np.clip(mm, 0, 65535).astype("<u2")


def _ns(t_s: float) -> int:
    if not math.isfinite(t_s) or t_s < 0.0:
        raise ValueError(f"recording time must be finite and >= 0 s, got {t_s!r}")
    return round(t_s * 1e9)


def _stamp(t_s: float) -> fm.Timestamp:
    ns = _ns(t_s)
    return fm.Timestamp(ns // 1_000_000_000, ns % 1_000_000_000)


def _vec(xyz: Sequence[float] | npt.NDArray[np.float64]) -> fm.Vector3:
    return fm.Vector3(x=float(xyz[0]), y=float(xyz[1]), z=float(xyz[2]))


def _quat(q: Sequence[float]) -> fm.Quaternion:
    return fm.Quaternion(x=float(q[0]), y=float(q[1]), z=float(q[2]), w=float(q[3]))


def _color(rgba: Sequence[float]) -> fm.Color:
    return fm.Color(r=rgba[0], g=rgba[1], b=rgba[2], a=rgba[3])


def _transform(t_s: float, parent: str, child: str, matrix: npt.ArrayLike) -> fm.FrameTransform:
    m = np.asarray(matrix, dtype=float)
    return fm.FrameTransform(
        timestamp=_stamp(t_s),
        parent_frame_id=parent,
        child_frame_id=child,
        translation=_vec(m[:3, 3]),
        rotation=_quat(matrix_quaternion(m[:3, :3])),
    )


# ---------------------------------------------------------------------------------------------


class EpisodeRecorder(ClosesOnExit):
    """Writes one episode to an MCAP file; use as a context manager or call close().

    path: the run.mcap to create (an existing file is replaced). scenario_source: the scenario
    file's text, exactly as loaded; overrides: the --set key=value strings; seed: the episode's
    seed. Each record_* method takes t_s, simulated seconds since the episode start.
    """

    def __init__(
        self,
        path: Path | str,
        *,
        scenario_name: str,
        scenario_source: str,
        overrides: Sequence[str] = (),
        seed: int = 0,
        agent: str = "gcvln",
        scenario_file: str = "",
        options: RecorderOptions | None = None,
    ) -> None:
        self.path = Path(path)
        self.options = options or RecorderOptions()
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
        self.path.parent.mkdir(parents=True, exist_ok=True)
        # A private context keeps two recorders in one process (a suite worker) apart.
        self._context = foxglove.Context()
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
            for topic, (name, schema) in _JSON_SCHEMAS.items()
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

    # -- sensors -----------------------------------------------------------------------------

    def record_frame(self, t_s: float, frame: RgbdFrame) -> None:
        """A camera frame: colour as JPEG, depth as 16UC1 mm (thinned to depth_rate_hz), the
        calibration with each colour image, and base_link -> camera on /tf (from the frame's
        camera pose in odom and the latest odometry pose given to record_pose)."""
        t = self._tick(t_s)
        ns = _ns(t)
        if self._gates[TOPIC_COLOR].due(t):
            bgr = cv2.cvtColor(np.ascontiguousarray(frame.rgb), cv2.COLOR_RGB2BGR)
            ok, jpeg = cv2.imencode(
                ".jpg", bgr, [cv2.IMWRITE_JPEG_QUALITY, self.options.jpeg_quality]
            )
            if not ok:
                raise ValueError("OpenCV could not encode the colour image as JPEG")
            self._color.log(
                fm.CompressedImage(
                    timestamp=_stamp(t), frame_id=CAMERA_FRAME, data=jpeg.tobytes(), format="jpeg"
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
                        transforms=[_transform(t, BASE_FRAME, CAMERA_FRAME, base_from_camera)]
                    ),
                    log_time=ns,
                )
                self.counts.add(TOPIC_TF)
        if self._gates[TOPIC_DEPTH].due(t):
            mm = depth_to_mm(frame.depth_m)
            height, width = mm.shape
            self._depth.log(
                fm.RawImage(
                    timestamp=_stamp(t),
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
                timestamp=_stamp(t_s),
                frame_id=CAMERA_FRAME,
                width=k.width,
                height=k.height,
                distortion_model="plumb_bob",
                D=[0.0] * 5,
                K=[k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0],
                R=[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
                P=[k.fx, 0.0, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0],
            ),
            log_time=_ns(t_s),
        )
        self.counts.add(TOPIC_CALIBRATION)

    def record_pose(self, t_s: float, ground_truth: Pose2D, odom: Pose2D | None = None) -> None:
        """The robot's ground-truth pose in map and, if known, the odometry (pose source) pose in
        odom. Writes /robot/pose, /tf (map -> odom = ground_truth * odom^-1, odom -> base_link)
        and /eval/pose. Pass every sample the metrics are computed from: replay uses them."""
        t = self._tick(t_s)
        ns = _ns(t)
        self._pose.log(
            fm.PoseInFrame(
                timestamp=_stamp(t),
                frame_id=MAP_FRAME,
                pose=fm.Pose(
                    position=_vec((ground_truth.x, ground_truth.y, 0.0)),
                    orientation=_quat(yaw_quaternion(ground_truth.yaw)),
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
                    _transform(t, MAP_FRAME, ODOM_FRAME, map_from_odom),
                    _transform(t, ODOM_FRAME, BASE_FRAME, pose2d_matrix(odom_pose)),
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
                timestamp=_stamp(t),
                frame_id=frame_id,
                pose=fm.Pose(
                    position=_vec((grid.origin_xy[0], grid.origin_xy[1], 0.0)),
                    orientation=_quat((0.0, 0.0, 0.0, 1.0)),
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
            log_time=_ns(t),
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
                position=_vec(obj.center_xyz), orientation=_quat(yaw_quaternion(obj.yaw_rad))
            )
            top = (
                obj.center_xyz[0],
                obj.center_xyz[1],
                obj.center_xyz[2] + obj.size_xyz[2] / 2 + 0.15,
            )
            entities.append(
                fm.SceneEntity(
                    timestamp=_stamp(t),
                    frame_id=frame_id,
                    id=f"object/{obj.instance}",
                    metadata=[
                        fm.KeyValuePair(key="label", value=obj.label),
                        fm.KeyValuePair(key="confidence", value=f"{obj.confidence:.3f}"),
                    ],
                    cubes=[
                        fm.CubePrimitive(
                            pose=pose,
                            size=_vec(obj.size_xyz),
                            color=_color(
                                (0.2, 0.5, 0.9, 0.25 + 0.5 * min(max(obj.confidence, 0.0), 1.0))
                            ),
                        )
                    ],
                    texts=[
                        fm.TextPrimitive(
                            pose=fm.Pose(position=_vec(top), orientation=_quat((0, 0, 0, 1))),
                            billboard=True,
                            font_size=14.0,
                            scale_invariant=True,
                            color=_color((1.0, 1.0, 1.0, 1.0)),
                            text=f"{obj.label} ({obj.instance})",
                        )
                    ],
                )
            )
        self._objects.log(
            fm.SceneUpdate(
                deletions=[
                    fm.SceneEntityDeletion(timestamp=_stamp(t), type=fm.SceneEntityDeletionType.All)
                ],
                entities=entities,
            ),
            log_time=_ns(t),
        )
        self.counts.add(TOPIC_OBJECTS)

    def record_plan(self, t_s: float, plan: PlanSnapshot) -> None:
        """The agent's plan (replacing the previous one): waypoints as numbered spheres joined in
        tree order, backtracks as red arrows, constraint regions as outlines; also /eval/plan."""
        t = self._tick(t_s)
        stamp = _stamp(t)
        identity = _quat((0.0, 0.0, 0.0, 1.0))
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
                            pose=fm.Pose(position=_vec((0, 0, 0)), orientation=identity),
                            thickness=0.05,
                            points=[fm.Point3(x=w.xy[0], y=w.xy[1], z=0.05) for w in ordered],
                            color=_color((1.0, 0.6, 0.0, 0.8)),
                        )
                    ],
                    spheres=[
                        fm.SpherePrimitive(
                            pose=fm.Pose(
                                position=_vec((w.xy[0], w.xy[1], 0.1)), orientation=identity
                            ),
                            size=_vec((0.3, 0.3, 0.3)),
                            color=_color(_STATUS_RGBA.get(w.status, _STATUS_RGBA["planned"])),
                        )
                        for w in ordered
                    ],
                    texts=[
                        fm.TextPrimitive(
                            pose=fm.Pose(
                                position=_vec((w.xy[0], w.xy[1], 0.45)), orientation=identity
                            ),
                            billboard=True,
                            font_size=16.0,
                            scale_invariant=True,
                            color=_color((1.0, 1.0, 1.0, 1.0)),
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
                                position=_vec((b.from_xy[0], b.from_xy[1], 0.15)),
                                orientation=_quat(yaw_quaternion(math.atan2(dy, dx))),
                            ),
                            shaft_length=length - head,
                            shaft_diameter=0.05,
                            head_length=head,
                            head_diameter=0.15,
                            color=_color((0.9, 0.1, 0.1, 0.9)),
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
                            pose=fm.Pose(position=_vec((0, 0, 0)), orientation=identity),
                            thickness=0.03,
                            points=[fm.Point3(x=p[0], y=p[1], z=0.02) for p in region.polygon_xy],
                            color=_color((0.3, 0.8, 0.3, 0.8)),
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
            log_time=_ns(t),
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
                timestamp=_stamp(t),
                level=_LOG_LEVELS.get(level, fm.LogLevel.Info),
                message=json.dumps(payload, default=_json_default, sort_keys=True),
                name="agent",
            ),
            log_time=_ns(t),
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
        if result is not None:
            text = json.dumps(dict(result), indent=2, sort_keys=True, default=_json_default)
            self._writer.attach(
                log_time=_ns(self._last_t_s),
                create_time=_ns(self._last_t_s),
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
        _ns(t)  # validates
        self._last_t_s = max(self._last_t_s, t)
        return t

    def _log_json(self, topic: str, t_s: float, body: Mapping[str, Any]) -> None:
        t = self._tick(t_s)
        self._json[topic].log(
            json.dumps(body, default=_json_default, allow_nan=False).encode("utf-8"),
            log_time=_ns(t),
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


__all__ = [
    "Backtrack",
    "BusFrame",
    "ConstraintRegion",
    "EpisodeRecorder",
    "ObjectMark",
    "PlanSnapshot",
    "PlanWaypoint",
    "RecorderOptions",
    "depth_to_mm",
    "occupancy_values",
]
