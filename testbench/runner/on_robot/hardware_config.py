"""The `--hardware` config (hardware.yaml): which base, camera, pose and detector, strictly typed.

Every problem is reported as `FILE:LINE: key.path: message` (unknown keys with a did-you-mean),
all of them at once, as a BadInputError (exit 2). The backends' own options are passed to the
HAL registry (`open_base`, `open_camera`, `open_pose`) unchanged. The optional `detector` is
what the perceiving agents (gcvln, landmark) see with on the robot.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field, Strict, ValidationError, field_validator
from pydantic_core import PydanticCustomError

from testbench.errors import BadInputError
from testbench.scenario.issues import (
    ValidationFailure,
    did_you_mean,
    dotted,
    format_issue,
    in_line_order,
    literal_options,
    read_reason,
    validation_issues,
)

# The scenario format's strict base: frozen, unknown keys reported with a did-you-mean.
from testbench.scenario.models import StrictModel
from testbench.scenario.source import Issue, Source, YamlSyntaxError, parse_yaml

HARDWARE_FORMAT = "testbench-hardware/v1"

Int = Annotated[int, Strict()]
Str = Annotated[str, Strict()]
Bool = Annotated[bool, Strict()]
PositiveInt = Annotated[int, Strict(), Field(gt=0)]
NonNegativeInt = Annotated[int, Strict(), Field(ge=0)]
Positive = Annotated[float, Strict(), Field(gt=0.0)]
Fraction = Annotated[float, Strict(), Field(ge=0.0, le=1.0)]


class CanBaseConfig(StrictModel):
    """The Hexmove base on a CAN bus (python-can)."""

    backend: Literal["can"]
    interface: Str = Field("socketcan", description="python-can interface: socketcan, pcan, ...")
    channel: Str = Field("can0", description="CAN channel, e.g. can0")
    bitrate: PositiveInt = Field(500_000, description="bit/s (HEX-STD: 500000)")

    def options(self) -> dict[str, Any]:
        return {"interface": self.interface, "channel": self.channel, "bitrate": self.bitrate}

    def where(self) -> str:
        return f"CAN {self.interface}:{self.channel} at {self.bitrate} bit/s"


class SerialBaseConfig(StrictModel):
    """The Hexmove base through the CAN2COM hub (USB serial)."""

    backend: Literal["serial"]
    port: Str = Field(description="serial device, e.g. /dev/ttyUSB0")
    baud: PositiveInt = Field(460_800, description="baud (CAN2COM: 460800)")

    def options(self) -> dict[str, Any]:
        return {"port": self.port, "baud": self.baud}

    def where(self) -> str:
        return f"serial {self.port} at {self.baud} baud"


class OrbbecCameraConfig(StrictModel):
    """The Orbbec Gemini 336L (pyorbbecsdk2): colour and depth stream profiles."""

    backend: Literal["orbbec"]
    width: PositiveInt = Field(640, description="pixels (the SDK must offer this profile)")
    height: PositiveInt = Field(400, description="pixels")
    fps: PositiveInt = Field(30, description="frames per second")
    timeout_ms: PositiveInt = Field(100, description="wait per frame set, ms")
    align: Bool = Field(True, description="align depth to colour (AlignFilter)")

    def options(self) -> dict[str, Any]:
        return {
            "width": self.width,
            "height": self.height,
            "fps": self.fps,
            "timeout_ms": self.timeout_ms,
            "align": self.align,
        }

    def where(self) -> str:
        return f"orbbec {self.width}x{self.height} at {self.fps} fps"


class RealsensePoseConfig(StrictModel):
    """The Intel RealSense T265 (pyrealsense2 2.53.1)."""

    backend: Literal["realsense"]
    serial_number: Str | None = Field(None, description="pick one T265 when several are attached")

    def options(self) -> dict[str, Any]:
        return {"serial_number": self.serial_number}

    def where(self) -> str:
        serial = f" #{self.serial_number}" if self.serial_number else ""
        return f"realsense T265{serial}"


class ControlConfig(StrictModel):
    """Loop timing on the robot (wall clock)."""

    rate_hz: Positive = Field(20.0, description="agent control rate, Hz")
    startup_timeout_s: Positive = Field(
        5.0, description="every device must be up and deliver data within this, s"
    )


class HttpDetectorConfig(StrictModel):
    """A Grounded-SAM-2-style detection server (POST {url}/detect, open vocabulary)."""

    backend: Literal["http"]
    url: Str = Field(description="the server's base URL, e.g. http://127.0.0.1:8000")
    timeout_s: Positive = Field(5.0, description="wait per request, s")
    retries: NonNegativeInt = Field(2, description="requests repeated after a failure")

    @field_validator("url")
    @classmethod
    def _http_url(cls, url: str) -> str:
        if not url.startswith(("http://", "https://")) or len(url.split("://", 1)[1]) == 0:
            raise PydanticCustomError("url_scheme", "must start with http:// or https://")
        return url

    def where(self) -> str:
        return f"http {self.url} (timeout {self.timeout_s:g} s, {self.retries} retries)"


class TorchScriptDetectorConfig(StrictModel):
    """A scripted detection model run in-process (torch: the `embed` extra)."""

    backend: Literal["torchscript"]
    path: Str = Field(description="the .pt file; relative paths start at this file's folder")
    class_names: list[Str] | None = Field(
        None, description="the model's classes (default: its class_names attribute)"
    )
    device: Str = Field("cpu", description="torch device: cpu, cuda, cuda:0, ...")
    score_threshold: Fraction = Field(0.3, description="detections below this are dropped")

    def resolved_path(self, config_dir: Path) -> Path:
        """The model file, a relative `path` taken from `config_dir` (the config's folder)."""
        p = Path(self.path).expanduser()
        return p if p.is_absolute() else config_dir / p

    def where(self) -> str:
        return f"torchscript {self.path} on {self.device} (score >= {self.score_threshold:g})"


BaseConfig = Annotated[CanBaseConfig | SerialBaseConfig, Field(discriminator="backend")]
DetectorConfig = Annotated[
    HttpDetectorConfig | TorchScriptDetectorConfig, Field(discriminator="backend")
]


class HardwareConfig(StrictModel):
    """One hardware.yaml: the robot model and the driver of each device."""

    format: Literal["testbench-hardware/v1"] = "testbench-hardware/v1"
    robot: Str = Field("hexmove_trigger_a", description="the `name` of a robots/*/robot.yaml")
    base: BaseConfig
    camera: OrbbecCameraConfig
    pose: RealsensePoseConfig
    control: ControlConfig = Field(default_factory=lambda: ControlConfig.model_validate({}))
    detector: DetectorConfig | None = Field(
        None, description="what gcvln and landmark agents detect objects with"
    )

    _source_name: str = "<string>"

    @property
    def config_dir(self) -> Path:
        """The folder of the file this config was read from (relative paths start there)."""
        return Path(self._source_name).parent


BACKEND_KINDS: dict[str, tuple[str, ...]] = {
    "base": ("can", "serial"),
    "camera": ("orbbec",),
    "pose": ("realsense",),
    "detector": ("http", "torchscript"),
}


def load_hardware_config(path: str | Path) -> HardwareConfig:
    """Read and validate a hardware.yaml; BadInputError (exit 2) with FILE:LINE messages."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        reason = read_reason(exc)
        raise BadInputError(f"{p}: cannot read the hardware config: {reason}") from exc
    return parse_hardware_config(text, str(p))


def parse_hardware_config(text: str, source_name: str = "<string>") -> HardwareConfig:
    """As load_hardware_config, from text; `source_name` names the file in messages."""
    try:
        source = parse_yaml(text)
    except YamlSyntaxError as exc:
        raise _error(source_name, [Issue((), exc.line, exc.message)]) from exc
    if source.duplicates:
        raise _error(source_name, source.duplicates)
    if not isinstance(source.data, dict):
        what = "the file is empty" if source.data is None else "it is not a mapping"
        issue = Issue((), 1, f"a hardware config is a mapping with base, camera, pose ({what})")
        raise _error(source_name, [issue])
    try:
        config = HardwareConfig.model_validate(source.data)
    except ValidationError as exc:
        issues = validation_issues(exc, source, source.data, "backend", _hardware_cases)
        raise _error(source_name, issues) from None
    object.__setattr__(config, "_source_name", source_name)
    return config


def _error(source_name: str, issues: Sequence[Issue]) -> BadInputError:
    return BadInputError("\n".join(format_issue(source_name, i) for i in in_line_order(issues)))


def _hardware_cases(failure: ValidationFailure, source: Source) -> Issue | None:
    """The hardware format's own errors: a role's backend missing, unknown or misspelt."""
    loc, kind = failure.loc, failure.kind
    if kind in ("union_tag_invalid", "union_tag_not_found"):
        role = str(loc[-1]) if loc else ""
        known = BACKEND_KINDS.get(role, ())
        path = (*loc, "backend")
        if kind == "union_tag_not_found":
            msg = f"missing key 'backend' in {failure.where} (one of {', '.join(known)})"
            return Issue(loc, source.line_of(loc), msg)
        tag = str(failure.ctx.get("tag"))
        msg = (
            f"{dotted(path)}: unknown {role} backend '{tag}'{did_you_mean(tag, known)};"
            f" known: {', '.join(known)}"
        )
        return Issue(path, source.line_of(path), msg)
    if kind == "literal_error" and len(loc) >= 2 and loc[-1] == "backend":
        options = literal_options(failure.ctx)
        value = failure.value
        hint = did_you_mean(str(value), options) if isinstance(value, str) else ""
        msg = (
            f"{failure.where}: unknown {loc[-2]} backend {value!r}{hint};"
            f" known: {', '.join(options)}"
        )
        return Issue(loc, source.line_of(loc), msg)
    return None


__all__ = [
    "HARDWARE_FORMAT",
    "CanBaseConfig",
    "ControlConfig",
    "DetectorConfig",
    "HardwareConfig",
    "HttpDetectorConfig",
    "OrbbecCameraConfig",
    "RealsensePoseConfig",
    "SerialBaseConfig",
    "TorchScriptDetectorConfig",
    "load_hardware_config",
    "parse_hardware_config",
]
