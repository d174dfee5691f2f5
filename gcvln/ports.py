"""Ports the agent and its runner talk through; hardware and simulation both implement them."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol, runtime_checkable

from gcvln.types import Detection, Observation, PoseStamped, RgbdFrame, Stop, Twist


@runtime_checkable
class Clock(Protocol):
    """Monotonic time in seconds: simulated time in the testbench, the wall clock on the robot."""

    def now_s(self) -> float: ...


@runtime_checkable
class RgbdSource(Protocol):
    """The RGB-D camera: the newest frame, or None when no new frame arrived."""

    def read(self) -> RgbdFrame | None: ...


@runtime_checkable
class PoseSource(Protocol):
    """The pose sensor: the newest pose in the odom frame, or None when silent."""

    def read(self) -> PoseStamped | None: ...


@runtime_checkable
class VelocitySink(Protocol):
    """Where body-frame velocity commands go (a base driver)."""

    def send(self, twist: Twist) -> None: ...


@runtime_checkable
class Detector(Protocol):
    """Finds objects of the given labels (open vocabulary) in a frame."""

    def detect(self, frame: RgbdFrame, labels: Sequence[str]) -> list[Detection]: ...


@runtime_checkable
class LabelMatcher(Protocol):
    """Scores how well a detector label names the object an instruction means (0..1)."""

    def similarity(self, instruction_name: str, detector_label: str) -> float: ...

    def matches(self, instruction_name: str, detector_label: str) -> bool: ...


@runtime_checkable
class Agent(Protocol):
    """A navigation agent driven step by step by a runner; it never reads the wall clock."""

    def step(self, observation: Observation) -> Twist | Stop: ...
