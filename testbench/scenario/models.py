"""Strict pydantic models of every key of scenario format testbench/v1 (docs/scenario-format.md).

Files give angles in degrees and everything else in SI units (metres, seconds, newtons); the
world frame is x east, y north, z up, yaw counter-clockwise from +x (REP-103).
"""

from __future__ import annotations

import zlib
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    PrivateAttr,
    Strict,
    field_validator,
    model_validator,
)
from pydantic_core import PydanticCustomError

from gcvln.config import Ablation, AgentConfig
from gcvln.instruction.base import MAX_INSTRUCTION_CHARS
from testbench.scenario.issues import did_you_mean, show
from testbench.world.assets import default_catalogue

if TYPE_CHECKING:
    from testbench.robot_model import RobotModel
    from testbench.world.ground_truth import GroundTruth
    from testbench.world.layout import Layout

FORMAT = "testbench/v1"

# Bounds of values `run` would refuse or choke on (docs/scenario-format.md, "Bounds").
NAME_MAX_CHARS = 100  # the name starts the run's folder name
CAMERA_MIN_PX = (16, 10)  # width, height
CAMERA_MAX_PX = (1920, 1200)
CAMERA_MAX_RATE_HZ = 240.0  # the physics rate: a camera rate must divide it
MAX_HEIGHT_M = 100.0  # walls and objects
MAX_TIME_S = 3600.0  # limits.time_s: one simulated hour
MAX_DISTANCE_M = 10_000.0  # limits.distance_m
MAX_DRIFT_PER_M = 1.0  # pose drift, nominal or as a fault: a metre of error per metre driven
MAX_DEPTH_SIGMA_M = 1.0  # extra depth noise at 2 m
MAX_FALSE_POSITIVES_PER_FRAME = 10.0
MAX_LATENCY_S = 10.0
MAX_PUSH_N = 2000.0  # per component of a push's force

Num = Annotated[float, Strict()]
Int = Annotated[int, Strict()]
Bool = Annotated[bool, Strict()]
Str = Annotated[str, Strict()]
Unit = Annotated[float, Strict(), Field(ge=0.0, le=1.0)]
Positive = Annotated[float, Strict(), Field(gt=0.0)]
NonNegative = Annotated[float, Strict(), Field(ge=0.0)]
Height = Annotated[float, Strict(), Field(gt=0.0, le=MAX_HEIGHT_M)]
Probability = Unit
Drift = Annotated[float, Strict(), Field(ge=0.0, le=MAX_DRIFT_PER_M)]
Force = Annotated[float, Strict(), Field(ge=-MAX_PUSH_N, le=MAX_PUSH_N)]


def _numbers(*names: str) -> BeforeValidator:
    """A check that a value is a list of len(names) items, with one message for every
    fixed-length field: "expected [x, y] (2 numbers), got 1 value"."""
    shape = f"[{', '.join(names)}] ({len(names)} numbers)"

    def check(value: Any) -> Any:
        if isinstance(value, list | tuple):
            if len(value) != len(names):
                n = len(value)
                raise PydanticCustomError(
                    "fixed_length",
                    "expected {shape}, got {n} value{s}",
                    {"shape": shape, "n": n, "s": "" if n == 1 else "s"},
                )
        else:
            raise PydanticCustomError(
                "fixed_length",
                "expected {shape}, got {value}",
                {"shape": shape, "value": show(value)},
            )
        return value

    return BeforeValidator(check)


# The fixed-length fields: each element keeps its own bound (a colour channel within 0..1).
Vec2 = Annotated[tuple[Num, Num], _numbers("x", "y")]
Vec3 = Annotated[tuple[Num, Num, Num], _numbers("x", "y", "z")]
Color = Annotated[tuple[Unit, Unit, Unit], _numbers("r", "g", "b")]
Size3 = Annotated[tuple[Positive, Positive, Height], _numbers("length", "depth", "height")]
Force3 = Annotated[tuple[Force, Force, Force], _numbers("x", "y", "z")]
DepthSigma = Annotated[float, Strict(), Field(ge=0.0, le=MAX_DEPTH_SIGMA_M)]
FalsePositiveRate = Annotated[float, Strict(), Field(ge=0.0, le=MAX_FALSE_POSITIVES_PER_FRAME)]
Latency = Annotated[float, Strict(), Field(ge=0.0, le=MAX_LATENCY_S)]


class StrictModel(BaseModel):
    """Base of every model: frozen, no unknown keys (reported with a suggestion)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    @model_validator(mode="before")
    @classmethod
    def _known_keys(cls, data: Any) -> Any:
        if isinstance(data, dict):
            allowed = [f.alias or name for name, f in cls.model_fields.items()]
            for key in data:
                if key not in allowed:
                    raise PydanticCustomError(
                        "unknown_key",
                        "unknown key '{key}'{hint}",
                        {"key": str(key), "hint": did_you_mean(str(key), allowed)},
                    )
        return data


class Room(StrictModel):
    """An axis-aligned rectangle [min, max] in metres; its four walls are generated."""

    name: Str | None = Field(None, description="the room's name; default room_<n> (1-based)")
    min: Vec2 = Field(description="south-west corner [x, y], m")
    max: Vec2 = Field(description="north-east corner [x, y], m; greater than min in x and y")

    @model_validator(mode="after")
    def _ordered(self) -> Room:
        if self.max[0] <= self.min[0] or self.max[1] <= self.min[1]:
            raise PydanticCustomError(
                "room_order",
                "room max {max} must be greater than min {min} in both x and y",
                {"max": list(self.max), "min": list(self.min)},
            )
        return self


class Door(StrictModel):
    """An opening in a wall, centred at `at`; it must lie on one (generated or extra) wall."""

    at: Vec2 = Field(description="centre of the opening on the wall's centre line [x, y], m")
    width: Positive = Field(0.9, description="clear width of the opening, m")
    leaf: Bool = Field(False, description="add an open door panel beside the opening")


class Wall(StrictModel):
    """An extra straight wall segment from `from` to `to`."""

    model_config = ConfigDict(populate_by_name=True)

    from_: Vec2 = Field(alias="from", description="one end [x, y], m")
    to: Vec2 = Field(description="the other end [x, y], m")
    thickness: Positive = Field(0.1, description="m")
    height: Height | None = Field(None, description="m; default the world's wall_height")

    @model_validator(mode="after")
    def _not_point(self) -> Wall:
        if self.from_ == self.to:
            raise PydanticCustomError("wall_length", "a wall needs two different ends", {})
        return self


class WorldObject(StrictModel):
    """One object of the asset library placed on the floor."""

    model_config = ConfigDict(populate_by_name=True)

    class_: Str = Field(alias="class", description="asset class (see the list of classes)")
    at: Vec2 = Field(description="centre of its footprint [x, y], m")
    yaw: Num = Field(0.0, description="direction of its length axis, degrees CCW from +x")
    id: Annotated[str, Strict(), Field(pattern=r"^[A-Za-z0-9_-]+$")] | None = Field(
        None, description="instance name; default <class>_<n>, n counting that class in order"
    )
    size: Size3 | None = Field(
        None, description="[length along its yaw, depth, height], m; default per class"
    )
    color: Color | None = Field(None, description="RGB in 0..1; default per class")
    label: Annotated[str, Strict(), Field(pattern=r"\S")] | None = Field(
        None, description="the object's own name (\"grey couch\"); default the class's label"
    )

    @field_validator("class_")
    @classmethod
    def _known_class(cls, value: str) -> str:
        catalogue = default_catalogue()
        if value not in catalogue:
            raise PydanticCustomError(
                "unknown_class",
                "unknown object class '{name}'{hint}",
                {"name": value, "hint": catalogue.suggestion(value)},
            )
        return value


class World(StrictModel):
    """The simulated world: rooms (their walls generated), doors, extra walls, objects; or a
    ROS map whose occupied cells are the walls (rooms are then named regions only)."""

    map: Str | None = Field(
        None,
        description="a ROS map_server YAML, relative to the scenario file, whose occupied "
        "cells become walls; rooms beside it name regions and generate no walls",
    )
    rooms: list[Room] = Field(default_factory=list, description="axis-aligned rooms")
    doors: list[Door] = Field(default_factory=list, description="openings in walls")
    walls: list[Wall] = Field(default_factory=list, description="extra wall segments")
    objects: list[WorldObject] = Field(default_factory=list, description="placed objects")
    wall_height: Height = Field(2.5, description="height of generated walls, m")
    floor_color: Color = Field((0.8, 0.8, 0.8), description="RGB in 0..1")

    _base_dir: Path | None = PrivateAttr(None)  # the scenario file's folder, for `map`

    def map_path(self) -> Path | None:
        """`map` resolved against the scenario file's folder (the working folder if unknown)."""
        if self.map is None:
            return None
        return (self._base_dir or Path.cwd()) / self.map


class Start(StrictModel):
    """Where the robot starts."""

    at: Vec2 = Field(description="[x, y] of the robot's centre, m")
    yaw: Num = Field(0.0, description="heading, degrees CCW from +x")


class Robot(StrictModel):
    """Which robot (a robots/*/robot.yaml) and where it starts."""

    model: Str = Field("hexmove_trigger_a", description="the `name` of a robots/*/robot.yaml")
    start: Start


class Goal(StrictModel):
    """Where the instruction leads; a run succeeds when the agent stops within radius."""

    at: Vec2 = Field(description="[x, y], m")
    radius: Positive = Field(3.0, description="success radius, m (VLN-CE: 3.0)")


class Limits(StrictModel):
    """Budgets that end a run (stop_reason time_limit or distance_limit)."""

    time_s: Annotated[float, Strict(), Field(gt=0.0, le=MAX_TIME_S)] = Field(
        300.0, description="simulated seconds before giving up"
    )
    distance_m: Annotated[float, Strict(), Field(gt=0.0, le=MAX_DISTANCE_M)] = Field(
        100.0, description="longest drive before giving up, m"
    )


class CameraConfig(StrictModel):
    """The RGB-D camera's nominal model (defaults: robot.yaml preset sim_default)."""

    width: Annotated[int, Strict(), Field(ge=CAMERA_MIN_PX[0], le=CAMERA_MAX_PX[0])] = Field(
        320, description="pixels"
    )
    height: Annotated[int, Strict(), Field(ge=CAMERA_MIN_PX[1], le=CAMERA_MAX_PX[1])] = Field(
        200, description="pixels"
    )
    rate_hz: Annotated[float, Strict(), Field(gt=0.0, le=CAMERA_MAX_RATE_HZ)] = Field(
        5.0, description="frames per simulated second; must divide the physics rate (240 Hz)"
    )
    depth_noise: Bool = Field(
        True, description="the preset's nominal stereo depth noise; false = exact depth"
    )
    latency_s: NonNegative = Field(
        0.0, description="capture to arrival at the host, s; the pose is looked up at capture"
    )
    clock_offset_s: Num = Field(
        0.0, description="camera clock minus pose clock, s; frames are stamped on the camera's"
    )


class PoseConfig(StrictModel):
    """The pose sensor's nominal model (default: the T265 drift in robot.yaml)."""

    drift_per_m: Drift = Field(0.01, description="nominal drift, metres per metre driven")


class SimDetectorConfig(StrictModel):
    """The simulated detector's model: a preset and any of its parameters overridden.

    Parameter names and meanings: testbench.sim.detector_model.DetectorModelConfig and
    docs/perception-model.md; None keeps the preset's value.
    """

    preset: Literal["ideal", "typical", "harsh"] = Field(
        "ideal", description="ideal (exact masks, true labels) | typical | harsh"
    )
    recall: Unit | None = None
    medium_factor: Unit | None = None
    small_factor: Unit | None = None
    common_factor: Unit | None = None
    rare_factor: Unit | None = None
    full_range_m: Positive | None = None
    zero_range_m: Positive | None = None
    edge_on_loss: Unit | None = None
    blur_half_px: Positive | None = None
    exposure_s: NonNegative | None = None
    correlation: Unit | None = None
    sector_deg: Annotated[float, Strict(), Field(gt=0.0, le=360.0)] | None = None
    related_gain: Unit | None = None
    phantoms_per_m: NonNegative | None = None
    phantom_rate: Unit | None = None
    phantom_radius_m: Positive | None = None
    mask_edge_px: Annotated[int, Strict(), Field(ge=0, le=10)] | None = None
    latency_s: NonNegative | None = None

    def overrides(self) -> dict[str, Any]:
        """The parameters given beside the preset."""
        return {k: v for k, v in self.model_dump().items() if k != "preset" and v is not None}


class Sensors(StrictModel):
    """The sensors' nominal models; faults add degradations on top."""

    camera: CameraConfig = Field(default_factory=lambda: CameraConfig.model_validate({}))
    pose: PoseConfig = Field(default_factory=lambda: PoseConfig.model_validate({}))
    detector: SimDetectorConfig = Field(
        default_factory=lambda: SimDetectorConfig.model_validate({})
    )


class Agent(StrictModel):
    """Which agent drives and how it is configured."""

    kind: Literal["gcvln", "reference", "landmark"] = Field(
        "gcvln",
        description="gcvln | reference (drives the reference path) | landmark (drives to the "
        "nearest instance of the last object named)",
    )
    decomposer: Literal["rules", "llm"] = "rules"
    ablation: Ablation = Field(Ablation.NONE, description="one of the paper's ablations")
    params: dict[str, Any] = Field(
        default_factory=dict, description="agent hyperparameters by name (gcvln.config)"
    )


class _Fault(StrictModel):
    """A degradation active from start_s for duration_s."""

    start_s: NonNegative = Field(0.0, description="simulated time it starts, s")
    duration_s: Positive | None = Field(None, description="s; default: to the end of the run")


def _known_label(value: str) -> str:
    catalogue = default_catalogue()
    if value in catalogue.labels:
        return value
    if value in catalogue:
        return catalogue.get(value).label
    raise PydanticCustomError(
        "unknown_label",
        "unknown object label '{name}'{hint}",
        {"name": value, "hint": catalogue.suggestion(value)},
    )


class CameraDropout(_Fault):
    """Camera frames are lost."""

    type: Literal["camera_dropout"]
    probability: Probability = Field(description="chance that a frame is lost")


class DepthNoise(_Fault):
    """Extra depth noise, growing with z^2."""

    type: Literal["depth_noise"]
    sigma_at_2m: DepthSigma = Field(description="extra depth noise at 2 m, m; grows with z^2")


class OdometryDrift(_Fault):
    """Extra pose drift."""

    type: Literal["odometry_drift"]
    per_m: Drift = Field(description="extra drift, metres per metre driven")


class DetectorMiss(_Fault):
    """Visible objects are not detected."""

    type: Literal["detector_miss"]
    probability: Probability = Field(description="chance a visible object is not detected")


class DetectorFalsePositive(_Fault):
    """Detections of objects that are not there."""

    type: Literal["detector_false_positive"]
    rate_per_frame: FalsePositiveRate = Field(description="expected false detections per frame")
    label: Str = Field(description="the label the false detections get")

    _label = field_validator("label")(_known_label)


class DetectorConfusion(_Fault):
    """Objects of one label are reported as another."""

    model_config = ConfigDict(populate_by_name=True)

    type: Literal["detector_confusion"]
    probability: Probability
    from_: Str = Field(alias="from", description="the true label")
    to: Str = Field(description="the label reported instead")

    _labels = field_validator("from_", "to")(_known_label)


class CommandLatency(_Fault):
    """Velocity commands reach the base late."""

    type: Literal["command_latency"]
    latency_s: Latency


class Push(_Fault):
    """A force on the robot's base (world frame)."""

    type: Literal["push"]
    force: Force3 = Field(description="[x, y, z] in the world frame, N")


class SensorStop(_Fault):
    """A sensor goes silent; the agent holds still, and ends the run past sensor_timeout_s."""

    type: Literal["sensor_stop"]
    sensor: Literal["camera", "pose"]


class BaseSilence(_Fault):
    """The chassis stops answering (with --base can|serial)."""

    type: Literal["base_silence"]


class CanFrameDrop(_Fault):
    """Bus frames are lost (with --base can|serial)."""

    type: Literal["can_frame_drop"]
    probability: Probability


Fault = Annotated[
    CameraDropout
    | DepthNoise
    | OdometryDrift
    | DetectorMiss
    | DetectorFalsePositive
    | DetectorConfusion
    | CommandLatency
    | Push
    | SensorStop
    | BaseSilence
    | CanFrameDrop,
    Field(discriminator="type"),
]

FAULT_TYPES: tuple[str, ...] = (
    "camera_dropout",
    "depth_noise",
    "odometry_drift",
    "detector_miss",
    "detector_false_positive",
    "detector_confusion",
    "command_latency",
    "push",
    "sensor_stop",
    "base_silence",
    "can_frame_drop",
)

StopReason = Literal["stopped", "search_bound", "time_limit", "distance_limit", "fault"]


class Expect(StrictModel):
    """What must hold after the run; every key given must hold."""

    success: Bool | None = None
    min_spl: Unit | None = None
    max_ne: NonNegative | None = Field(None, description="m")
    max_collisions: Annotated[int, Strict(), Field(ge=0)] | None = None
    stop_reason: StopReason | None = None


class Scenario(StrictModel):
    """One scenario file of format testbench/v1, validated."""

    format: Literal["testbench/v1"] = Field(description="always testbench/v1")
    name: Annotated[str, Strict(), Field(pattern=r"^[a-z0-9_-]+$", max_length=NAME_MAX_CHARS)]
    description: Str = ""
    seed: Annotated[int, Strict(), Field(ge=0)] = Field(
        0, description="every random draw derives from it"
    )
    world: World | None = Field(None, description="required in simulation")
    robot: Robot
    instruction: Str
    goal: Goal
    reference_path: Annotated[list[Vec2], Field(min_length=1)] | None = Field(
        None,
        description="[[x, y], ...] ending at the goal; default the geodesic shortest path",
    )
    limits: Limits = Field(default_factory=lambda: Limits.model_validate({}))
    sensors: Sensors = Field(default_factory=Sensors)
    agent: Agent = Field(default_factory=lambda: Agent.model_validate({}))
    faults: list[Fault] = Field(default_factory=list, description="degradations to inject")
    expect: Expect | None = Field(None, description="what must hold after the run")

    _source_path: Path | None = PrivateAttr(None)
    _warnings: tuple[str, ...] = PrivateAttr(())

    @property
    def source_path(self) -> Path | None:
        """The file it was loaded from (None when parsed from text)."""
        return self._source_path

    @property
    def warnings(self) -> tuple[str, ...]:
        """`FILE:LINE: warning: ...` for what loads but is probably not meant, in line order."""
        return self._warnings

    @field_validator("instruction")
    @classmethod
    def _usable_instruction(cls, value: str) -> str:
        text = value.strip()
        if not text:
            raise PydanticCustomError("empty_instruction", "the instruction is empty", {})
        if len(text) > MAX_INSTRUCTION_CHARS:  # the decomposers refuse it at run time
            raise PydanticCustomError(
                "instruction_too_long",
                "the instruction has {n} characters, at most {limit} are allowed",
                {"n": len(text), "limit": MAX_INSTRUCTION_CHARS},
            )
        return value

    def seed_for(self, stream: str) -> int:
        """A seed for one named random stream ("camera", "faults", ...), derived from `seed`.

        Stable across runs, processes and Python versions (CRC-32, not hash()).
        """
        return zlib.crc32(f"{self.seed}/{stream}".encode()) & 0x7FFFFFFF

    def agent_config(self) -> AgentConfig:
        """The agent's configuration: its ablation, its params, and a seed derived from ours."""
        base = AgentConfig(ablation=self.agent.ablation, seed=self.seed_for("agent"))
        return base.with_params(self.agent.params)

    def robot_model(self) -> RobotModel:
        """The robot.yaml this scenario names (BadInputError if unknown)."""
        from testbench.robot_model import find_robot

        return find_robot(self.robot.model)

    def layout(self) -> Layout:
        """The world's geometry; BadInputError when the scenario has no world."""
        from testbench.errors import BadInputError
        from testbench.world.layout import build_layout

        if self.world is None:
            raise BadInputError(f"scenario '{self.name}' has no world: it cannot be simulated")
        return build_layout(self.world)

    def ground_truth(self) -> GroundTruth:
        """The ground-truth grid of the world for this scenario's robot (cached per layout)."""
        from testbench.world.ground_truth import ground_truth

        return ground_truth(self.layout(), self.robot_model().geometry.footprint_radius_m)

    def reference_waypoints(self) -> list[tuple[float, float]]:
        """`reference_path` if given, else the geodesic shortest path from start to goal."""
        if self.reference_path is not None:
            return [(float(x), float(y)) for x, y in self.reference_path]
        return self.ground_truth().shortest_path(self.robot.start.at, self.goal.at)
