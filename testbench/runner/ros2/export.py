"""A run.mcap as a ROS 2 bag (rosbag2 directory: metadata.yaml + MCAP storage, CDR messages).

`ros2 bag play OUT_DIR` publishes, on simulated time from 0 (play with --clock for rviz):

    /camera/color/image_raw     sensor_msgs/msg/Image (rgb8, from the recorded JPEG)
    /camera/color/camera_info   sensor_msgs/msg/CameraInfo (with each colour image)
    /camera/depth/image_raw     sensor_msgs/msg/Image (16UC1 mm, REP-118; registered to colour)
    /camera/depth/camera_info   sensor_msgs/msg/CameraInfo (with each depth image)
    /tf                         tf2_msgs/msg/TFMessage: map -> odom -> base_link (per pose sample)
    /tf_static                  base_link -> camera_link -> camera_color_optical_frame (latched)
    /robot/pose                 geometry_msgs/msg/PoseStamped (ground truth in map)
    /odom                       nav_msgs/msg/Odometry (the pose source, odom -> base_link)
    /cmd_vel                    geometry_msgs/msg/Twist (the commands, when recorded)
    /map                        nav_msgs/msg/OccupancyGrid (the agent's map, latched)
    /objects, /plan             visualization_msgs/msg/MarkerArray (object instances; waypoints,
                                backtracks and constraint regions)
    /path/driven                nav_msgs/msg/Path (ground truth in map, 1 Hz and at the end)
    /path/reference             nav_msgs/msg/Path (the scenario's reference path, latched)
    /rosout                     rcl_interfaces/msg/Log (the agent's decision events)
    /base/frames/tx, .../rx     can_msgs/msg/Frame (HEX-STD frames, when the run had a bus)

The camera mount is rigid, so base_link -> camera goes to /tf_static (from the first recorded
mount) rather than /tf. Bag timestamps and header stamps are the recording's log times.
"""

from __future__ import annotations

import json
import logging
import math
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from testbench.errors import BadInputError
from testbench.recording import check_mcap_file, read_messages
from testbench.runner.recording.topics import (
    TOPIC_BASE_FRAMES,
    TOPIC_CALIBRATION,
    TOPIC_CMD_VEL,
    TOPIC_COLOR,
    TOPIC_DEPTH,
    TOPIC_EVAL_POSE,
    TOPIC_EVENTS,
    TOPIC_MAP,
    TOPIC_OBJECTS,
    TOPIC_PLAN,
    TOPIC_POSE,
    TOPIC_TF,
)
from testbench.runner.ros2 import convert as conv
from testbench.runner.ros2.message_types import DEFAULT_DISTRO, MessageBuilder, typestore

log = logging.getLogger(__name__)

BAG_FORMAT_VERSION: Literal[8] = 8  # rosbag2 metadata version 8 (read by Iron, Jazzy and later)
DRIVEN_PATH_PERIOD_S = 1.0
DRIVEN_PATH_STEP_M = 0.05  # a driven-path pose every 5 cm or 0.1 rad, so paths stay small
DRIVEN_PATH_STEP_RAD = 0.1

ROS2_TOPICS: dict[str, str] = {
    "/camera/color/image_raw": "sensor_msgs/msg/Image",
    "/camera/color/camera_info": "sensor_msgs/msg/CameraInfo",
    "/camera/depth/image_raw": "sensor_msgs/msg/Image",
    "/camera/depth/camera_info": "sensor_msgs/msg/CameraInfo",
    "/tf": "tf2_msgs/msg/TFMessage",
    "/tf_static": "tf2_msgs/msg/TFMessage",
    "/robot/pose": "geometry_msgs/msg/PoseStamped",
    "/odom": "nav_msgs/msg/Odometry",
    "/cmd_vel": "geometry_msgs/msg/Twist",
    "/map": "nav_msgs/msg/OccupancyGrid",
    "/objects": "visualization_msgs/msg/MarkerArray",
    "/plan": "visualization_msgs/msg/MarkerArray",
    "/path/driven": "nav_msgs/msg/Path",
    "/path/reference": "nav_msgs/msg/Path",
    "/rosout": "rcl_interfaces/msg/Log",
    "/base/frames/tx": "can_msgs/msg/Frame",
    "/base/frames/rx": "can_msgs/msg/Frame",
}
LATCHED_TOPICS = ("/tf_static", "/map", "/path/reference")  # transient local, keep last 1


@dataclass(frozen=True)
class Ros2Export:
    """What export_ros2 wrote: the bag directory, messages per bag topic, their types, and
    how many source messages had no ROS counterpart (by reason)."""

    out_dir: Path
    message_counts: dict[str, int]
    types: dict[str, str]
    skipped: dict[str, int] = field(default_factory=dict)


def export_ros2(
    recording: Path | str,
    out_dir: Path | str,
    *,
    distro: str = DEFAULT_DISTRO,
    reference_path: bool = True,
) -> Ros2Export:
    """Write the ROS 2 bag of a run.mcap into out_dir (which must not exist, or be empty).

    distro: whose message definitions the bag carries (humble or jazzy). reference_path:
    rebuild the scenario's reference path from the embedded scenario (skipped with a warning
    when the recording has no world to build it from). BadInputError for a missing or
    non-MCAP file, or an out_dir that holds files."""
    from mcap.exceptions import McapError
    from rosbags.rosbag2 import Writer
    from rosbags.rosbag2.enums import CompressionFormat, CompressionMode, StoragePlugin

    src = Path(recording)
    check_mcap_file(src)
    out = Path(out_dir)
    if out.exists():
        if not out.is_dir() or any(out.iterdir()):
            raise BadInputError(f"{out}: already exists and is not an empty folder")
        out.rmdir()  # the writer creates it
    store = typestore(distro)
    writer = Writer(out, version=BAG_FORMAT_VERSION, storage_plugin=StoragePlugin.MCAP)
    writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
    writer.open()
    bag = _BagTopics(writer, store)
    try:
        converter = _Converter(bag, MessageBuilder(store))
        converter.episode(src, reference_path=reference_path)
        try:
            for topic, ns, message in read_messages(src):
                converter.convert(topic, ns, message)
        except (McapError, EOFError) as exc:
            raise BadInputError(f"{src}: cannot be read to its end ({exc})") from exc
        converter.finish()
        for key, value in converter.custom_data.items():
            writer.set_custom_data(key, value)
        writer.close()
    except BaseException:
        writer.abort()
        shutil.rmtree(out, ignore_errors=True)
        raise
    log.info("wrote the ROS 2 bag %s (%s)", out, bag.counts)
    return Ros2Export(out, dict(bag.counts), dict(bag.types), dict(converter.skipped))


class _BagTopics:
    """Adds each bag topic's connection when its first message comes, and counts messages."""

    def __init__(self, writer: Any, store: Any) -> None:
        self.writer = writer
        self.store = store
        self.connections: dict[str, Any] = {}
        self.counts: dict[str, int] = {}
        self.types: dict[str, str] = {}

    def write(self, topic: str, ns: int, message: Any) -> None:
        msgtype = ROS2_TOPICS[topic]
        connection = self.connections.get(topic)
        if connection is None:
            connection = self.writer.add_connection(
                topic,
                msgtype,
                typestore=self.store,
                offered_qos_profiles=[_qos(latched=topic in LATCHED_TOPICS)],
            )
            self.connections[topic] = connection
            self.types[topic] = msgtype
        self.writer.write(connection, ns, self.store.serialize_cdr(message, msgtype))
        self.counts[topic] = self.counts.get(topic, 0) + 1


def _qos(*, latched: bool) -> Any:
    from rosbags.interfaces import (
        Qos,
        QosDurability,
        QosHistory,
        QosLiveliness,
        QosReliability,
        QosTime,
    )

    unset = QosTime(0, 0)
    return Qos(
        history=QosHistory.KEEP_LAST,
        depth=1 if latched else 10,
        reliability=QosReliability.RELIABLE,
        durability=QosDurability.TRANSIENT_LOCAL if latched else QosDurability.VOLATILE,
        deadline=unset,
        lifespan=unset,
        liveliness=QosLiveliness.AUTOMATIC,
        liveliness_lease_duration=unset,
        avoid_ros_namespace_conventions=False,
    )


class _Converter:
    """The per-topic conversions, with the little state they need (the camera mount, the last
    calibration, the previous odometry sample, the driven path so far)."""

    def __init__(self, bag: _BagTopics, b: MessageBuilder) -> None:
        self.bag = bag
        self.b = b
        self.skipped: dict[str, int] = {}
        self.custom_data: dict[str, str] = {}
        self._mount_written = False
        self._calibration: Any = None
        self._previous_odom: tuple[int, list[float]] | None = None
        self._driven: list[tuple[int, float, float, float]] = []  # thinned (ns, x, y, yaw)
        self._latest: tuple[int, float, float, float] | None = None
        self._next_path_ns = 0
        self._path_written_ns = -1
        self._handlers = {
            TOPIC_COLOR: self._color,
            TOPIC_CALIBRATION: self._calibration_info,
            TOPIC_DEPTH: self._depth,
            TOPIC_TF: self._tf,
            TOPIC_POSE: self._pose,
            TOPIC_EVAL_POSE: self._eval_pose,
            TOPIC_CMD_VEL: self._cmd_vel,
            TOPIC_MAP: self._map,
            TOPIC_OBJECTS: self._objects,
            TOPIC_PLAN: self._plan,
            TOPIC_EVENTS: self._event,
            TOPIC_BASE_FRAMES: self._bus_frame,
        }

    def convert(self, topic: str, ns: int, message: Any) -> None:
        handler = self._handlers.get(topic)
        if handler is not None:
            handler(ns, message)

    def _skip(self, reason: str) -> None:
        self.skipped[reason] = self.skipped.get(reason, 0) + 1

    # -- camera

    def _color(self, ns: int, msg: Any) -> None:
        self.bag.write("/camera/color/image_raw", ns, conv.image_from_jpeg(self.b, msg))

    def _calibration_info(self, ns: int, msg: Any) -> None:
        self._calibration = msg
        self.bag.write("/camera/color/camera_info", ns, conv.camera_info(self.b, msg))

    def _depth(self, ns: int, msg: Any) -> None:
        self.bag.write("/camera/depth/image_raw", ns, conv.image_from_raw(self.b, msg))
        if self._calibration is None:
            self._skip("depth camera_info before any calibration")
            return
        info = conv.camera_info(self.b, self._calibration, conv.source_ns(msg.timestamp))
        self.bag.write("/camera/depth/camera_info", ns, info)

    # -- transforms and poses

    def _tf(self, ns: int, msg: Any) -> None:
        moving = []
        for tf in msg.transforms:
            if tf.parent_frame_id == "base_link" and tf.child_frame_id == "camera":
                if not self._mount_written:
                    self._mount_written = True
                    static = conv.camera_static_transforms(self.b, ns, conv.transform_matrix(tf))
                    self.bag.write("/tf_static", ns, static)
                continue
            moving.append(conv.frame_transform(self.b, tf))
        if moving:
            self.bag.write("/tf", ns, self.b("tf2_msgs/msg/TFMessage", transforms=moving))

    def _pose(self, ns: int, msg: Any) -> None:
        self.bag.write("/robot/pose", ns, conv.pose_stamped(self.b, msg))

    def _eval_pose(self, ns: int, body: dict[str, Any]) -> None:
        odom = body.get("odom")
        if odom is None:
            self._skip("pose sample without odometry")
        else:
            pose = [float(v) for v in odom[:3]]
            self.bag.write("/odom", ns, conv.odometry(self.b, ns, pose, self._previous_odom))
            self._previous_odom = (ns, pose)
        sample = (ns, float(body["x"]), float(body["y"]), float(body["yaw_rad"]))
        self._latest = sample
        last = self._driven[-1] if self._driven else None
        if (
            last is None
            or math.hypot(sample[1] - last[1], sample[2] - last[2]) >= DRIVEN_PATH_STEP_M
            or abs(math.remainder(sample[3] - last[3], math.tau)) >= DRIVEN_PATH_STEP_RAD
        ):
            self._driven.append(sample)
        if ns >= self._next_path_ns:
            self._write_driven(ns)

    def _write_driven(self, ns: int) -> None:
        """The driven path so far (thinned, ending at the latest sample) stamped ns."""
        poses = list(self._driven)
        if self._latest is not None and poses[-1] != self._latest:
            poses.append(self._latest)
        self.bag.write("/path/driven", ns, conv.path(self.b, ns, "map", poses))
        self._next_path_ns = ns + round(DRIVEN_PATH_PERIOD_S * 1e9)
        self._path_written_ns = ns

    def _cmd_vel(self, ns: int, body: dict[str, Any]) -> None:
        self.bag.write("/cmd_vel", ns, conv.twist(self.b, body))

    # -- the agent

    def _map(self, ns: int, msg: Any) -> None:
        try:
            grid = conv.occupancy_grid(self.b, msg)
        except ValueError:
            self._skip("map not one int8 value per cell")
            return
        self.bag.write("/map", ns, grid)

    def _objects(self, ns: int, msg: Any) -> None:
        self.bag.write("/objects", ns, conv.marker_array(self.b, msg, "odom"))

    def _plan(self, ns: int, msg: Any) -> None:
        self.bag.write("/plan", ns, conv.marker_array(self.b, msg, "odom"))

    def _event(self, ns: int, msg: Any) -> None:
        self.bag.write("/rosout", ns, conv.rosout(self.b, msg))

    def _bus_frame(self, ns: int, body: dict[str, Any]) -> None:
        frame = conv.can_frame(self.b, ns, body)
        if frame is None:
            self._skip("bus frame longer than 8 bytes")
            return
        direction = "rx" if body.get("direction") == "rx" else "tx"
        self.bag.write(f"/base/frames/{direction}", ns, frame)

    # -- once per bag

    def episode(self, src: Path, *, reference_path: bool) -> None:
        """The bag's custom data (scenario, seed, agent, result) and, if asked, /path/reference
        at t = 0, rebuilt from the embedded scenario as replay does."""
        from testbench.runner.recording.replay import read_recording, truth_from_recording

        recording = read_recording(src)
        self.custom_data = {
            "testbench.scenario": recording.scenario_name,
            "testbench.seed": str(recording.seed),
            "testbench.agent": recording.agent,
        }
        if recording.result is not None:
            self.custom_data["testbench.result"] = json.dumps(recording.result, sort_keys=True)
        if not reference_path:
            return
        try:
            truth = truth_from_recording(recording)
        except BadInputError as exc:
            log.warning("no /path/reference: %s", exc)
            self._skip("reference path (no ground truth)")
            return
        xy = [(float(p[0]), float(p[1])) for p in truth.reference_xy]
        poses = []
        for i, (x, y) in enumerate(xy):
            ahead, behind = xy[min(i + 1, len(xy) - 1)], xy[max(i - 1, 0)]
            toward = ahead if ahead != (x, y) else (2 * x - behind[0], 2 * y - behind[1])
            yaw = math.atan2(toward[1] - y, toward[0] - x) if toward != (x, y) else 0.0
            poses.append((0, x, y, yaw))
        self.bag.write("/path/reference", 0, conv.path(self.b, 0, "map", poses))

    def finish(self) -> None:
        """The driven path once more at the last sample, unless it was just written."""
        if self._latest is not None and self._latest[0] > self._path_written_ns:
            self._write_driven(self._latest[0])
