"""What a run.mcap holds: format and metadata names, frames, topics and the JSON topics' schemas.

Topic and frame names follow design.md; the /eval/*, /base/frames and /cmd_vel topics are JSON
with the schemas in JSON_SCHEMAS (so replay reads them back without protobuf).
"""

from __future__ import annotations

from typing import Any

from gcvln.agent.views import FREE, OCCUPIED, UNKNOWN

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
TOPIC_CMD_VEL = "/cmd_vel"  # the velocity commanded each control step (base_link, m/s, rad/s)
TOPIC_EVAL_POSE = "/eval/pose"
TOPIC_EVAL_COLLISION = "/eval/collision"
TOPIC_EVAL_PLAN = "/eval/plan"
TOPIC_EVAL_STOP = "/eval/stop"
TOPIC_EVAL_FAULTS = "/eval/faults"  # a scenario fault began or ended; at the end, what each did

# /map cell values: the agent's map view's own (gcvln.agent.views).
OCCUPANCY_UNKNOWN = UNKNOWN
OCCUPANCY_FREE = FREE
OCCUPANCY_OCCUPIED = OCCUPIED

NUMBER_SCHEMA = {"type": "number"}
JSON_SCHEMAS: dict[str, tuple[str, dict[str, Any]]] = {
    TOPIC_BASE_FRAMES: (
        "testbench.BusFrame",
        {
            "type": "object",
            "properties": {
                "stamp_s": NUMBER_SCHEMA,
                "direction": {"type": "string", "enum": ["tx", "rx"]},
                "id": {"type": "integer"},
                "data": {"type": "string", "description": "payload bytes, lower-case hex"},
            },
            "required": ["stamp_s", "direction", "id", "data"],
        },
    ),
    TOPIC_CMD_VEL: (
        "testbench.Twist",
        {
            "type": "object",
            "description": "velocity command in base_link: vx, vy in m/s, wz in rad/s",
            "properties": {
                "t_s": NUMBER_SCHEMA,
                "vx": NUMBER_SCHEMA,
                "vy": NUMBER_SCHEMA,
                "wz": NUMBER_SCHEMA,
            },
            "required": ["t_s", "vx", "vy", "wz"],
        },
    ),
    TOPIC_EVAL_POSE: (
        "testbench.PoseSample",
        {
            "type": "object",
            "description": "ground-truth pose in map (x, y m; yaw_rad), odometry pose in odom",
            "properties": {
                "t_s": NUMBER_SCHEMA,
                "x": NUMBER_SCHEMA,
                "y": NUMBER_SCHEMA,
                "yaw_rad": NUMBER_SCHEMA,
                "odom": {"type": ["array", "null"], "items": NUMBER_SCHEMA},
            },
            "required": ["t_s", "x", "y", "yaw_rad"],
        },
    ),
    TOPIC_EVAL_FAULTS: (
        "testbench.Fault",
        {
            "type": "object",
            "properties": {
                "t_s": NUMBER_SCHEMA,
                "event": {"type": "string", "enum": ["start", "end", "summary"]},
                "index": {"type": "integer"},
                "type": {"type": "string"},
                "faults": {"type": "array"},
            },
            "required": ["t_s", "event"],
        },
    ),
    TOPIC_EVAL_COLLISION: (
        "testbench.Collision",
        {
            "type": "object",
            "properties": {
                "t_s": NUMBER_SCHEMA,
                "x": NUMBER_SCHEMA,
                "y": NUMBER_SCHEMA,
                "other": {"type": "string"},
            },
            "required": ["t_s"],
        },
    ),
    TOPIC_EVAL_PLAN: (
        "testbench.PlanSnapshot",
        {
            "type": "object",
            "properties": {
                "t_s": NUMBER_SCHEMA,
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
                "t_s": NUMBER_SCHEMA,
                "reason": {"type": "string"},
                "agent_stopped": {"type": "boolean"},
                "collisions": {"type": ["integer", "null"]},
            },
            "required": ["t_s", "reason", "agent_stopped"],
        },
    ),
}
