"""Robot descriptions: robots/*/robot.yaml loaded into typed, validated models.

Frames: base_link at the floor below the robot's centre, x forward, y left, z up (REP-103);
mounts are base_link -> sensor link transforms in metres and degrees (roll, pitch, yaw).
"""

from __future__ import annotations

import difflib
import os
from functools import cache
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from gcvln.types import CameraIntrinsics, RobotSpec
from testbench.errors import BadInputError

REPO_ROBOTS_DIR = Path(__file__).resolve().parents[1] / "robots"
ROBOTS_PATH_ENV = "TESTBENCH_ROBOTS_PATH"


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Kinematics(_Strict):
    type: str
    wheel_angles_deg: tuple[float, ...]
    wheel_distance_m: float = Field(gt=0)
    wheel_radius_m: float = Field(gt=0)
    wheel_width_m: float = Field(gt=0)
    rollers_per_wheel: int = Field(ge=0)
    roller_radius_m: float = Field(ge=0)
    odometry_width_m: float = Field(gt=0)


class Geometry(_Strict):
    footprint_radius_m: float = Field(gt=0)
    body_height_m: float = Field(gt=0)
    full_height_m: float = Field(gt=0)
    wheel_reach_m: float = Field(gt=0)
    body_radius_m: float = Field(default=0.3, gt=0)
    ground_clearance_m: float = Field(default=0.04, ge=0)
    mast_radius_m: float = Field(default=0.02, gt=0)


class Mass(_Strict):
    body_kg: float = Field(gt=0)
    wheel_kg: float = Field(gt=0)
    body_com_z_m: float = Field(gt=0)
    mast_kg: float = Field(default=0.3, gt=0)
    camera_kg: float = Field(default=0.3, gt=0)
    pose_sensor_kg: float = Field(default=0.055, gt=0)


class Limits(_Strict):
    max_linear_speed_m_s: float = Field(gt=0)
    max_angular_speed_rad_s: float = Field(gt=0)
    max_linear_accel_m_s2: float = Field(gt=0)
    max_angular_accel_rad_s2: float = Field(gt=0)


class CameraPreset(_Strict):
    width: int = Field(gt=0)
    height: int = Field(gt=0)
    rate_hz: float = Field(gt=0)


class CameraModel(_Strict):
    model: str
    link: str
    optical_frame: str
    mount_xyz_m: tuple[float, float, float]
    mount_rpy_deg: tuple[float, float, float]
    hfov_deg: float = Field(gt=0, lt=180)
    depth_range_m: tuple[float, float]
    baseline_m: float = Field(gt=0)
    native_width: int = Field(gt=0)
    disparity_sigma_px: float = Field(ge=0)
    depth_noise_sigma_at_2m_m: float = Field(ge=0)
    presets: dict[str, CameraPreset]

    def intrinsics(self, width: int, height: int) -> CameraIntrinsics:
        """Square pixels with this camera's horizontal field of view."""
        return CameraIntrinsics.from_hfov(width, height, self.hfov_deg)


class PoseSensorModel(_Strict):
    model: str
    link: str
    mount_xyz_m: tuple[float, float, float]
    mount_rpy_deg: tuple[float, float, float]
    rate_hz: float = Field(gt=0)
    drift_per_m: float = Field(ge=0)
    yaw_drift_ratio: float = Field(default=0.2, ge=0)
    confidence_drop_rate_hz: float = Field(default=0.0, ge=0)
    confidence_drop_duration_s: float = Field(default=1.0, ge=0)


class Sensors(_Strict):
    camera: CameraModel
    pose: PoseSensorModel


class CanConfig(_Strict):
    bitrate: int = Field(gt=0)
    device_class: int = Field(ge=0, le=255)
    device_type: int = Field(ge=0, le=255)
    device_num: int = Field(ge=0, le=255)
    speed_rate_hz: float = Field(gt=0)
    feedback_period_s: float = Field(gt=0)
    command_timeout_s: float = Field(gt=0)
    heartbeat_timeout_s: float = Field(gt=0)


class SerialConfig(_Strict):
    baud: int = Field(gt=0)


class RobotModel(_Strict):
    """Everything known about one robot; `directory` is where its files (URDF) live."""

    name: str
    description: str = ""
    urdf: str
    model_code: int
    kinematics: Kinematics
    geometry: Geometry
    mass: Mass
    limits: Limits
    sensors: Sensors
    can: CanConfig
    serial: SerialConfig
    assumptions: tuple[str, ...] = ()
    directory: Path = Path(".")

    @property
    def urdf_path(self) -> Path:
        return self.directory / self.urdf

    def spec(self) -> RobotSpec:
        """The facts the method (gcvln) needs, as its own type."""
        return RobotSpec(
            name=self.name,
            footprint_radius_m=self.geometry.footprint_radius_m,
            full_height_m=self.geometry.full_height_m,
            camera_height_m=self.sensors.camera.mount_xyz_m[2],
            max_linear_speed_m_s=self.limits.max_linear_speed_m_s,
            max_angular_speed_rad_s=self.limits.max_angular_speed_rad_s,
            max_linear_accel_m_s2=self.limits.max_linear_accel_m_s2,
            max_angular_accel_rad_s2=self.limits.max_angular_accel_rad_s2,
            holonomic=self.kinematics.type in ("delta_omni", "omni4"),
        )


def load_robot_file(path: Path) -> RobotModel:
    """Load and validate one robot.yaml; raise BadInputError naming the file and the problem."""
    try:
        raw: Any = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise BadInputError(f"{path}: cannot read robot description: {exc}") from exc
    if not isinstance(raw, dict):
        raise BadInputError(f"{path}: a robot description must be a mapping")
    try:
        return RobotModel(**raw, directory=path.parent)
    except ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(p) for p in first["loc"])
        raise BadInputError(f"{path}: {where}: {first['msg']}") from exc


def robot_search_dirs() -> list[Path]:
    extra = [Path(p) for p in os.environ.get(ROBOTS_PATH_ENV, "").split(os.pathsep) if p]
    return [*extra, REPO_ROBOTS_DIR]


@cache
def _index(dirs: tuple[Path, ...]) -> dict[str, Path]:
    found: dict[str, Path] = {}
    for directory in dirs:
        for path in sorted(directory.glob("*/robot.yaml")):
            try:
                name = (yaml.safe_load(path.read_text()) or {}).get("name")
            except (OSError, yaml.YAMLError):
                continue
            if isinstance(name, str):
                found.setdefault(name, path)
    return found


def robot_names() -> list[str]:
    return sorted(_index(tuple(robot_search_dirs())))


def find_robot(name: str) -> RobotModel:
    """The robot whose robot.yaml has `name`; BadInputError with a suggestion otherwise."""
    index = _index(tuple(robot_search_dirs()))
    if name not in index:
        hint = difflib.get_close_matches(name, list(index), n=1)
        suggestion = f" (did you mean '{hint[0]}'?)" if hint else ""
        known = ", ".join(sorted(index)) or "none"
        raise BadInputError(f"unknown robot model '{name}'{suggestion}; known: {known}")
    return load_robot_file(index[name])
