"""run.mcap messages (Foxglove protobuf, testbench JSON) -> ROS 2 messages, one pure function each.

`b` is a ros2_types.MessageBuilder. Frames follow REP-105 (map, odom, base_link) and REP-103
(camera_link x forward, y left, z up; the optical frame x right, y down, z forward); the
recording's `camera` frame is the colour optical frame. Stamps are simulated time.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt

from testbench.runner.recording.foxglove_geometry import matrix_quaternion

CAMERA_LINK_FRAME = "camera_link"
OPTICAL_FRAME = "camera_color_optical_frame"
FRAME_NAMES = {"camera": OPTICAL_FRAME}  # recording frame -> ROS frame; others keep their name

# camera_link <- optical: the optical z (forward) is camera_link x, x (right) is -y, y (down) -z.
LINK_FROM_OPTICAL = np.array(
    [[0.0, 0.0, 1.0, 0.0], [-1.0, 0.0, 0.0, 0.0], [0.0, -1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]]
)

ROS_LOG_LEVELS = {1: 10, 2: 20, 3: 30, 4: 40, 5: 50}  # foxglove.LogLevel -> rcl_interfaces/Log
TEXT_HEIGHT_M = 0.25  # rviz sizes text in metres; Foxglove's scale-invariant text is in pixels
_SCENE_DELETE_ALL = 1  # foxglove.SceneEntityDeletion.Type.ALL
_LINE_LOOP, _LINE_LIST = 1, 2  # foxglove.LinePrimitive.Type
# visualization_msgs/Marker types
ARROW, CUBE, SPHERE, CYLINDER, LINE_STRIP, LINE_LIST, TEXT_VIEW_FACING = 0, 1, 2, 3, 4, 5, 9


def ros_frame(frame_id: str) -> str:
    return FRAME_NAMES.get(frame_id, frame_id)


def stamp(b: Any, ns: int) -> Any:
    return b("builtin_interfaces/msg/Time", sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def header(b: Any, ns: int, frame_id: str) -> Any:
    return b("std_msgs/msg/Header", stamp=stamp(b, ns), frame_id=ros_frame(frame_id))


def source_ns(timestamp: Any) -> int:
    """A Foxglove (google.protobuf) Timestamp in nanoseconds."""
    return int(timestamp.seconds) * 1_000_000_000 + int(timestamp.nanos)


# -- camera ---------------------------------------------------------------------------------


def image_from_jpeg(b: Any, msg: Any) -> Any:
    """foxglove.CompressedImage (jpeg) -> sensor_msgs/Image rgb8."""
    bgr = cv2.imdecode(np.frombuffer(msg.data, np.uint8), cv2.IMREAD_COLOR)
    if bgr is None:
        raise ValueError("the colour image is not a JPEG OpenCV can decode")
    rgb = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
    height, width = rgb.shape[:2]
    return b(
        "sensor_msgs/msg/Image",
        header=header(b, source_ns(msg.timestamp), msg.frame_id),
        height=height,
        width=width,
        encoding="rgb8",
        is_bigendian=0,
        step=width * 3,
        data=np.ascontiguousarray(rgb).reshape(-1),
    )


def image_from_raw(b: Any, msg: Any) -> Any:
    """foxglove.RawImage (16UC1 mm, little-endian) -> sensor_msgs/Image 16UC1 (REP-118)."""
    return b(
        "sensor_msgs/msg/Image",
        header=header(b, source_ns(msg.timestamp), msg.frame_id),
        height=msg.height,
        width=msg.width,
        encoding=msg.encoding,
        is_bigendian=0,
        step=msg.step,
        data=np.frombuffer(msg.data, np.uint8).copy(),
    )


def camera_info(b: Any, msg: Any, ns: int | None = None) -> Any:
    """foxglove.CameraCalibration -> sensor_msgs/CameraInfo (stamped ns, else its own stamp)."""
    return b(
        "sensor_msgs/msg/CameraInfo",
        header=header(b, source_ns(msg.timestamp) if ns is None else ns, msg.frame_id),
        height=msg.height,
        width=msg.width,
        distortion_model=msg.distortion_model,
        d=np.asarray(list(msg.D), dtype=np.float64),
        k=np.asarray(list(msg.K), dtype=np.float64),
        r=np.asarray(list(msg.R), dtype=np.float64),
        p=np.asarray(list(msg.P), dtype=np.float64),
    )


# -- transforms and poses -------------------------------------------------------------------


def vector3(b: Any, xyz: Sequence[float] | npt.NDArray[np.float64]) -> Any:
    return b("geometry_msgs/msg/Vector3", x=float(xyz[0]), y=float(xyz[1]), z=float(xyz[2]))


def quaternion(b: Any, q: Sequence[float]) -> Any:
    return b(
        "geometry_msgs/msg/Quaternion", x=float(q[0]), y=float(q[1]), z=float(q[2]), w=float(q[3])
    )


def pose(b: Any, msg: Any) -> Any:
    """A foxglove.Pose -> geometry_msgs/Pose."""
    p, q = msg.position, msg.orientation
    return b(
        "geometry_msgs/msg/Pose",
        position=b("geometry_msgs/msg/Point", x=p.x, y=p.y, z=p.z),
        orientation=quaternion(b, (q.x, q.y, q.z, q.w)),
    )


def planar_pose(b: Any, x: float, y: float, yaw_rad: float) -> Any:
    return b(
        "geometry_msgs/msg/Pose",
        position=b("geometry_msgs/msg/Point", x=float(x), y=float(y), z=0.0),
        orientation=quaternion(b, (0.0, 0.0, math.sin(yaw_rad / 2), math.cos(yaw_rad / 2))),
    )


def transform_stamped(b: Any, ns: int, parent: str, child: str, matrix: npt.ArrayLike) -> Any:
    m = np.asarray(matrix, dtype=float)
    return b(
        "geometry_msgs/msg/TransformStamped",
        header=header(b, ns, parent),
        child_frame_id=ros_frame(child),
        transform=b(
            "geometry_msgs/msg/Transform",
            translation=vector3(b, m[:3, 3]),
            rotation=quaternion(b, matrix_quaternion(m[:3, :3])),
        ),
    )


def frame_transform(b: Any, tf: Any) -> Any:
    """A foxglove.FrameTransform -> geometry_msgs/TransformStamped (frame names mapped)."""
    t, q = tf.translation, tf.rotation
    return b(
        "geometry_msgs/msg/TransformStamped",
        header=header(b, source_ns(tf.timestamp), tf.parent_frame_id),
        child_frame_id=ros_frame(tf.child_frame_id),
        transform=b(
            "geometry_msgs/msg/Transform",
            translation=vector3(b, (t.x, t.y, t.z)),
            rotation=quaternion(b, (q.x, q.y, q.z, q.w)),
        ),
    )


def transform_matrix(tf: Any) -> npt.NDArray[np.float64]:
    """A foxglove.FrameTransform as a 4x4 parent <- child matrix."""
    x, y, z, w = tf.rotation.x, tf.rotation.y, tf.rotation.z, tf.rotation.w
    m = np.eye(4)
    m[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    m[:3, 3] = [tf.translation.x, tf.translation.y, tf.translation.z]
    return m


def camera_static_transforms(b: Any, ns: int, base_from_optical: npt.ArrayLike) -> Any:
    """/tf_static for a rigid camera mount: base_link -> camera_link -> the optical frame."""
    base_from_link = np.asarray(base_from_optical, dtype=float) @ np.linalg.inv(LINK_FROM_OPTICAL)
    return b(
        "tf2_msgs/msg/TFMessage",
        transforms=[
            transform_stamped(b, ns, "base_link", CAMERA_LINK_FRAME, base_from_link),
            transform_stamped(b, ns, CAMERA_LINK_FRAME, OPTICAL_FRAME, LINK_FROM_OPTICAL),
        ],
    )


def pose_stamped(b: Any, msg: Any) -> Any:
    """foxglove.PoseInFrame -> geometry_msgs/PoseStamped."""
    return b(
        "geometry_msgs/msg/PoseStamped",
        header=header(b, source_ns(msg.timestamp), msg.frame_id),
        pose=pose(b, msg.pose),
    )


def odometry(
    b: Any, ns: int, odom: Sequence[float], previous: tuple[int, Sequence[float]] | None
) -> Any:
    """nav_msgs/Odometry odom -> base_link from an odometry pose (x, y, yaw_rad); the twist, in
    base_link, is the difference to the previous sample (ns, pose), zero for the first."""
    vx = vy = wz = 0.0
    if previous is not None and ns > previous[0]:
        dt_s = (ns - previous[0]) / 1e9
        px, py, pyaw = previous[1]
        dx, dy = odom[0] - px, odom[1] - py
        c, s = math.cos(pyaw), math.sin(pyaw)
        vx, vy = (c * dx + s * dy) / dt_s, (-s * dx + c * dy) / dt_s
        wz = math.remainder(odom[2] - pyaw, math.tau) / dt_s
    return b(
        "nav_msgs/msg/Odometry",
        header=header(b, ns, "odom"),
        child_frame_id="base_link",
        pose=b("geometry_msgs/msg/PoseWithCovariance", pose=planar_pose(b, *odom[:3])),
        twist=b(
            "geometry_msgs/msg/TwistWithCovariance",
            twist=b(
                "geometry_msgs/msg/Twist",
                linear=vector3(b, (vx, vy, 0.0)),
                angular=vector3(b, (0.0, 0.0, wz)),
            ),
        ),
    )


def twist(b: Any, body: Mapping[str, Any]) -> Any:
    """/cmd_vel JSON {vx, vy, wz} -> geometry_msgs/Twist (base_link, m/s and rad/s)."""
    return b(
        "geometry_msgs/msg/Twist",
        linear=vector3(b, (float(body["vx"]), float(body["vy"]), 0.0)),
        angular=vector3(b, (0.0, 0.0, float(body["wz"]))),
    )


def path(
    b: Any, ns: int, frame_id: str, poses_xy_yaw: Sequence[tuple[int, float, float, float]]
) -> Any:
    """nav_msgs/Path from (ns, x, y, yaw_rad) samples, stamped ns."""
    return b(
        "nav_msgs/msg/Path",
        header=header(b, ns, frame_id),
        poses=[
            b(
                "geometry_msgs/msg/PoseStamped",
                header=header(b, t, frame_id),
                pose=planar_pose(b, x, y, yaw),
            )
            for t, x, y, yaw in poses_xy_yaw
        ],
    )


# -- the agent's map, objects and plan ------------------------------------------------------


def occupancy_grid(b: Any, msg: Any) -> Any:
    """foxglove.Grid (one int8 field: -1 unknown, 0 free, 100 occupied; rows grow with y) ->
    nav_msgs/OccupancyGrid, which has the same cell order and values."""
    if msg.cell_stride != 1 or len(msg.fields) != 1 or msg.row_stride != msg.column_count:
        raise ValueError("the grid is not one int8 value per cell")
    cells = np.frombuffer(msg.data, np.int8)
    rows = cells.size // max(msg.column_count, 1)
    ns = source_ns(msg.timestamp)
    return b(
        "nav_msgs/msg/OccupancyGrid",
        header=header(b, ns, msg.frame_id),
        info=b(
            "nav_msgs/msg/MapMetaData",
            map_load_time=stamp(b, ns),
            resolution=float(msg.cell_size.x),
            width=msg.column_count,
            height=rows,
            origin=pose(b, msg.pose),
        ),
        data=cells[: rows * msg.column_count].copy(),
    )


def _color(b: Any, c: Any) -> Any:
    return b("std_msgs/msg/ColorRGBA", r=c.r, g=c.g, b=c.b, a=c.a)


def _point(b: Any, p: Any) -> Any:
    return b("geometry_msgs/msg/Point", x=p.x, y=p.y, z=p.z)


def _marker(b: Any, hdr: Any, ns: str, index: int, kind: int, **fields: Any) -> Any:
    return b("visualization_msgs/msg/Marker", header=hdr, ns=ns, id=index, type=kind, **fields)


def entity_markers(b: Any, entity: Any) -> list[Any]:
    """One foxglove.SceneEntity -> Markers (namespace = the entity's id, ids 0, 1, ...): cubes,
    spheres, cylinders, arrows, lines and texts."""
    hdr = header(b, source_ns(entity.timestamp), entity.frame_id)
    ns = entity.id
    out: list[Any] = []

    def add(kind: int, **fields: Any) -> None:
        out.append(_marker(b, hdr, ns, len(out), kind, frame_locked=entity.frame_locked, **fields))

    # cubes, spheres and cylinders are alike: a pose, a size, a colour
    for kind, solids in (
        (CUBE, entity.cubes),
        (SPHERE, entity.spheres),
        (CYLINDER, entity.cylinders),
    ):
        for solid in solids:
            add(
                kind,
                pose=pose(b, solid.pose),
                scale=vector3(b, _xyz(solid.size)),
                color=_color(b, solid.color),
            )
    for arrow in entity.arrows:
        add(
            ARROW,
            pose=pose(b, arrow.pose),
            scale=vector3(
                b,
                (arrow.shaft_length + arrow.head_length, arrow.shaft_diameter, arrow.head_diameter),
            ),
            color=_color(b, arrow.color),
        )
    for line in entity.lines:
        points = [_point(b, p) for p in line.points]
        if line.type == _LINE_LOOP and points:
            points.append(points[0])
        add(
            LINE_LIST if line.type == _LINE_LIST else LINE_STRIP,
            pose=pose(b, line.pose),
            scale=vector3(b, (line.thickness, 0.0, 0.0)),
            color=_color(b, line.color),
            points=points,
            colors=[_color(b, c) for c in line.colors],
        )
    for text in entity.texts:
        height_m = TEXT_HEIGHT_M if text.scale_invariant else float(text.font_size)
        add(
            TEXT_VIEW_FACING,
            pose=pose(b, text.pose),
            scale=vector3(b, (0.0, 0.0, height_m)),
            color=_color(b, text.color),
            text=text.text,
        )
    return out


def marker_array(b: Any, msg: Any, frame_id: str) -> Any:
    """foxglove.SceneUpdate -> visualization_msgs/MarkerArray: a DELETEALL first when the update
    deletes everything (the recorder's snapshots do), then every entity's markers."""
    markers: list[Any] = []
    for deletion in msg.deletions:
        if deletion.type == _SCENE_DELETE_ALL:
            markers.append(
                b(
                    "visualization_msgs/msg/Marker",
                    header=header(b, source_ns(deletion.timestamp), frame_id),
                    action=3,
                )
            )
    for entity in msg.entities:
        markers.extend(entity_markers(b, entity))
    return b("visualization_msgs/msg/MarkerArray", markers=markers)


def _xyz(v: Any) -> tuple[float, float, float]:
    return (v.x, v.y, v.z)


# -- logs and bus frames --------------------------------------------------------------------


def rosout(b: Any, msg: Any) -> Any:
    """foxglove.Log -> rcl_interfaces/Log (levels DEBUG 10 ... FATAL 50)."""
    return b(
        "rcl_interfaces/msg/Log",
        stamp=stamp(b, source_ns(msg.timestamp)),
        level=ROS_LOG_LEVELS.get(int(msg.level), 20),
        name=msg.name,
        msg=msg.message,
        file=msg.file,
        line=msg.line,
    )


CAN_STANDARD_ID_MAX = 0x7FF
CAN_MAX_DATA_BYTES = 8


def can_frame(b: Any, ns: int, body: Mapping[str, Any]) -> Any | None:
    """/base/frames JSON {id, data hex} -> can_msgs/Frame (extended when the id needs 29 bits);
    None for a payload longer than a classic CAN frame holds."""
    payload = bytes.fromhex(str(body["data"]))
    if len(payload) > CAN_MAX_DATA_BYTES:
        return None
    data = np.zeros(CAN_MAX_DATA_BYTES, dtype=np.uint8)
    data[: len(payload)] = np.frombuffer(payload, np.uint8)
    frame_id = int(body["id"])
    return b(
        "can_msgs/msg/Frame",
        header=header(b, ns, "base_link"),
        id=frame_id,
        is_extended=frame_id > CAN_STANDARD_ID_MAX,
        dlc=len(payload),
        data=data,
    )
