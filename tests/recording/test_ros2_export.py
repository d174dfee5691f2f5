"""ROS 2 export: the flagship's recording as a rosbag2 folder that rosbags reads back, topic by
topic against the source run.mcap (counts, types, stamps, frames, camera model, payloads)."""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import pytest

from testbench.cli import main
from testbench.recording import read_messages
from testbench.robot_model import find_robot
from testbench.runner.api import run
from testbench.runner.ros2.convert import LINK_FROM_OPTICAL, transform_matrix
from testbench.runner.ros2.message_types import MessageBuilder, typestore
from testbench.scenario import load_scenario

HALL = Path(__file__).resolve().parents[2] / "scenarios" / "hall.yaml"
pytestmark = pytest.mark.slow

BAG_TYPES = {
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


class Bag:
    """A bag read back with rosbags' AnyReader (types from the bag's own definitions)."""

    def __init__(self, path: Path) -> None:
        from rosbags.highlevel import AnyReader

        self.messages: dict[str, list[tuple[int, Any]]] = {}
        self.types: dict[str, str] = {}
        with AnyReader([path]) as reader:
            for connection in reader.connections:
                self.types[connection.topic] = connection.msgtype
            for connection, t_ns, raw in reader.messages():
                msg = reader.deserialize(raw, connection.msgtype)
                self.messages.setdefault(connection.topic, []).append((t_ns, msg))

    def count(self, topic: str) -> int:
        return len(self.messages.get(topic, []))


@pytest.fixture(scope="module")
def hall_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """20 s of the flagship with the GC-VLN agent over the CAN driver, run.mcap and ros2/."""
    out = tmp_path_factory.mktemp("hall_ros2")
    run(HALL, limits__time_s=25, base="can", out_dir=out, record_format="ros2")
    return out


@pytest.fixture(scope="module")
def source(hall_run: Path) -> dict[str, list[tuple[int, Any]]]:
    by_topic: dict[str, list[tuple[int, Any]]] = {}
    for topic, t_ns, msg in read_messages(hall_run / "run.mcap"):
        by_topic.setdefault(topic, []).append((t_ns, msg))
    return by_topic


@pytest.fixture(scope="module")
def bag(hall_run: Path) -> Bag:
    return Bag(hall_run / "ros2")


def _stamp_ns(header_or_time: Any) -> int:
    stamp = getattr(header_or_time, "stamp", header_or_time)
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def test_a_rosbag2_folder_with_every_topic_and_type(hall_run: Path, bag: Bag) -> None:
    folder = hall_run / "ros2"
    assert (folder / "metadata.yaml").is_file()
    assert [p.suffix for p in folder.iterdir() if p.name != "metadata.yaml"] == [".mcap"]
    assert "storage_identifier: mcap" in (folder / "metadata.yaml").read_text()
    assert bag.types == BAG_TYPES


def test_message_counts_match_the_source(source: dict[str, Any], bag: Bag) -> None:
    n = {topic: len(messages) for topic, messages in source.items()}
    assert bag.count("/camera/color/image_raw") == n["/camera/color"] > 50
    assert bag.count("/camera/color/camera_info") == n["/camera/calibration"]
    assert bag.count("/camera/depth/image_raw") == n["/camera/depth"] > 5
    assert bag.count("/camera/depth/camera_info") == n["/camera/depth"]
    assert bag.count("/robot/pose") == n["/robot/pose"]
    with_odom = sum(1 for _, m in source["/eval/pose"] if m["odom"] is not None)
    assert bag.count("/odom") == with_odom > 300
    assert bag.count("/cmd_vel") == n["/cmd_vel"]
    assert bag.count("/map") == n["/map"]
    assert bag.count("/objects") == n["/objects"]
    assert bag.count("/plan") == n["/plan"]
    assert bag.count("/rosout") == n["/agent/events"]
    directions = Counter(m["direction"] for _, m in source["/base/frames"])
    assert bag.count("/base/frames/tx") == directions["tx"] > 100
    assert bag.count("/base/frames/rx") == directions["rx"] > 100
    # /tf keeps the moving transforms; the rigid camera mount moved to /tf_static
    moving = sum(
        1 for _, m in source["/tf"] if any(tf.child_frame_id != "camera" for tf in m.transforms)
    )
    assert bag.count("/tf") == moving == n["/robot/pose"]
    assert bag.count("/tf_static") == 1
    assert bag.count("/path/reference") == 1


def test_tf_frames_follow_rep_105(source: dict[str, Any], bag: Bag) -> None:
    pairs = {
        (tf.header.frame_id, tf.child_frame_id)
        for _, m in bag.messages["/tf"]
        for tf in m.transforms
    }
    assert pairs == {("map", "odom"), ("odom", "base_link")}
    ((_, static),) = bag.messages["/tf_static"]
    chain = [(tf.header.frame_id, tf.child_frame_id) for tf in static.transforms]
    assert chain == [("base_link", "camera_link"), ("camera_link", "camera_color_optical_frame")]
    for topic in (
        "/camera/color/image_raw",
        "/camera/depth/image_raw",
        "/camera/color/camera_info",
    ):
        assert {m.header.frame_id for _, m in bag.messages[topic]} == {"camera_color_optical_frame"}
    # base_link -> camera_link -> optical composes to the recorded mount
    recorded = next(
        tf for _, m in source["/tf"] for tf in m.transforms if tf.child_frame_id == "camera"
    )

    def matrix(tf: Any) -> Any:
        t, q = tf.transform.translation, tf.transform.rotation

        class _Tf:
            translation = t
            rotation = q

        return transform_matrix(_Tf)

    composed = matrix(static.transforms[0]) @ matrix(static.transforms[1])
    np.testing.assert_allclose(composed, transform_matrix(recorded), atol=1e-9)
    np.testing.assert_allclose(matrix(static.transforms[1]), LINK_FROM_OPTICAL, atol=1e-12)
    # camera_link is REP-103 body-like: its x axis is the optical z (forward, level for a
    # camera that is not pitched far), pointing ahead of the robot
    link_x = matrix(static.transforms[0])[:3, 0]
    assert link_x[0] > 0.9


def test_image_stamps_are_the_source_log_times(source: dict[str, Any], bag: Bag) -> None:
    color = bag.messages["/camera/color/image_raw"]
    assert [_stamp_ns(m.header) for _, m in color] == [t for t, _ in source["/camera/color"]]
    assert [t for t, _ in color] == [t for t, _ in source["/camera/color"]]
    depth = bag.messages["/camera/depth/image_raw"]
    assert [_stamp_ns(m.header) for _, m in depth] == [t for t, _ in source["/camera/depth"]]


def test_images_carry_the_recorded_pixels(source: dict[str, Any], bag: Bag) -> None:
    _, image = bag.messages["/camera/color/image_raw"][3]
    _, jpeg = source["/camera/color"][3]
    assert (image.encoding, image.width, image.height, image.step) == ("rgb8", 320, 200, 960)
    bgr = cv2.imdecode(np.frombuffer(jpeg.data, np.uint8), cv2.IMREAD_COLOR)
    rgb = np.asarray(image.data, np.uint8).reshape(200, 320, 3)
    np.testing.assert_array_equal(rgb, bgr[:, :, ::-1])
    _, depth = bag.messages["/camera/depth/image_raw"][2]
    _, raw = source["/camera/depth"][2]
    assert (depth.encoding, depth.is_bigendian, depth.step) == ("16UC1", 0, 640)
    assert bytes(np.asarray(depth.data, np.uint8)) == raw.data
    mm = np.frombuffer(raw.data, "<u2")
    assert 200 < int(np.median(mm[mm > 0])) < 10_000  # millimetres (REP-118)


def test_camera_info_k_is_the_camera_model(bag: Bag) -> None:
    scenario = load_scenario(HALL)
    cam = scenario.sensors.camera
    k = find_robot(scenario.robot.model).sensors.camera.intrinsics(cam.width, cam.height)
    expected = [k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0]
    for topic in ("/camera/color/camera_info", "/camera/depth/camera_info"):
        _, info = bag.messages[topic][0]
        assert (info.width, info.height) == (cam.width, cam.height)
        assert list(info.k) == pytest.approx(expected, rel=1e-12)
        assert info.distortion_model == "plumb_bob" and list(info.d) == [0.0] * 5


def test_odometry_commands_and_poses(source: dict[str, Any], bag: Bag) -> None:
    samples = [m for _, m in source["/eval/pose"] if m["odom"] is not None]
    odom = [m for _, m in bag.messages["/odom"]]
    assert odom[-1].pose.pose.position.x == pytest.approx(samples[-1]["odom"][0])
    assert {(m.header.frame_id, m.child_frame_id) for m in odom} == {("odom", "base_link")}
    assert max(m.twist.twist.linear.x for m in odom) > 0.2  # it drove forward
    commands = [m for _, m in source["/cmd_vel"]]
    twists = [m for _, m in bag.messages["/cmd_vel"]]
    assert [t.linear.x for t in twists] == pytest.approx([c["vx"] for c in commands])
    assert [t.angular.z for t in twists] == pytest.approx([c["wz"] for c in commands])
    _, last_pose = bag.messages["/robot/pose"][-1]
    _, last_source = source["/robot/pose"][-1]
    assert last_pose.header.frame_id == "map"
    assert last_pose.pose.position.x == pytest.approx(last_source.pose.position.x)


def test_map_markers_paths_and_log(source: dict[str, Any], bag: Bag) -> None:
    _, grid = bag.messages["/map"][-1]
    _, recorded = source["/map"][-1]
    assert grid.header.frame_id == recorded.frame_id == "odom"
    assert grid.info.width == recorded.column_count
    assert grid.info.resolution == pytest.approx(recorded.cell_size.x)
    assert bytes(np.asarray(grid.data, np.int8).tobytes()) == recorded.data
    _, plan = bag.messages["/plan"][-1]
    _, snapshot = source["/eval/plan"][-1]
    assert plan.markers[0].action == 3  # DELETEALL, then this snapshot
    spheres = [m for m in plan.markers if m.type == 2]
    assert len(spheres) == len(snapshot["waypoints"]) > 0
    for (_, markers), (_, update) in zip(bag.messages["/objects"], source["/objects"], strict=True):
        primitives = sum(len(e.cubes) + len(e.texts) for e in update.entities)
        assert len(markers.markers) == 1 + primitives  # DELETEALL + one marker per primitive
    ((_, reference),) = bag.messages["/path/reference"]
    assert [(p.pose.position.x, p.pose.position.y) for p in reference.poses] == [
        (1, 2),
        (12, 2),
        (15.5, 4.5),
        (16, 5.5),
    ]
    _, driven = bag.messages["/path/driven"][-1]
    last = source["/eval/pose"][-1][1]
    assert driven.header.frame_id == "map"
    assert driven.poses[-1].pose.position.x == pytest.approx(last["x"])
    logs = [m for _, m in bag.messages["/rosout"]]
    assert [m.msg for m in logs] == [m.message for _, m in source["/agent/events"]]
    assert {m.level for m in logs} <= {10, 20, 30, 40, 50} and logs[0].name == "agent"


def test_can_frames_keep_id_and_payload(source: dict[str, Any], bag: Bag) -> None:
    tx = [m for _, m in source["/base/frames"] if m["direction"] == "tx"]
    frames = [m for _, m in bag.messages["/base/frames/tx"]]
    for body, frame in zip(tx[:50], frames[:50], strict=True):
        payload = bytes.fromhex(body["data"])
        assert frame.id == body["id"] and frame.dlc == len(payload)
        assert bytes(np.asarray(frame.data[: frame.dlc], np.uint8)) == payload
        assert frame.is_extended == (body["id"] > 0x7FF)


def test_export_command_writes_a_bag_and_refuses_a_used_folder(
    hall_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "bag"
    args = ["export", str(hall_run / "run.mcap"), "--ros2", str(out), "--no-reference-path"]
    assert main(args) == 0
    assert "/camera/color/image_raw" in capsys.readouterr().out
    assert "/path/reference" not in Bag(out).types
    assert main(args) == 2  # the folder now holds a bag
    assert "already exists" in capsys.readouterr().err
    not_mcap = tmp_path / "x.mcap"
    not_mcap.write_text("no")
    assert main(["export", str(not_mcap), "--ros2", str(tmp_path / "b2")]) == 2


def test_object_instances_become_labelled_cubes(
    short_recording: tuple[Path, Any], tmp_path: Path
) -> None:
    from testbench.runner.ros2.export import export_ros2

    path, _ = short_recording
    export_ros2(path, tmp_path / "bag", distro="humble", reference_path=False)
    _, objects = Bag(tmp_path / "bag").messages["/objects"][0]
    delete_all, cube, text = objects.markers
    assert delete_all.action == 3
    assert (cube.type, cube.ns, cube.header.frame_id) == (1, "object/3", "odom")
    assert (cube.scale.x, cube.scale.y, cube.scale.z) == pytest.approx((2.0, 0.9, 0.8))
    assert (cube.pose.position.x, cube.pose.position.y) == pytest.approx((15.0, 4.5))
    assert (text.type, text.text) == (9, "sofa (3)")


def test_can_frame_definition_and_extended_ids() -> None:
    from testbench.runner.ros2.convert import can_frame

    store = typestore("humble")
    b = MessageBuilder(store)
    standard = can_frame(b, 5, {"id": 0x123, "data": "0102"})
    extended = can_frame(b, 5, {"id": 0x01110112, "data": "00" * 8})
    assert standard is not None and extended is not None
    assert (standard.is_extended, standard.dlc, list(standard.data)) == (
        False,
        2,
        [1, 2, 0, 0, 0, 0, 0, 0],
    )
    assert extended.is_extended
    raw = store.serialize_cdr(standard, "can_msgs/msg/Frame")
    assert store.deserialize_cdr(raw, "can_msgs/msg/Frame").id == 0x123
    assert can_frame(b, 5, {"id": 1, "data": "00" * 9}) is None  # not a classic CAN frame
