"""Fault schedule: which scenario faults are active when, and a seeded random stream per consumer.

Every fault of the format (docs/scenario-format.md) is active for start_s <= t < start_s +
duration_s (duration None = to the end), in simulated seconds. Consumers ask the schedule, never
the scenario: the camera (camera_dropout, depth_noise, sensor_stop camera), the pose sensor
(odometry_drift, sensor_stop pose), the simulated base (command_latency, push), the detector
(detector_*), the emulated chassis (base_silence, can_frame_drop).
"""

from __future__ import annotations

import math
import zlib
from collections import Counter
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from testbench.errors import BadInputError

# type -> (required parameter names, optional parameter names)
FAULT_TYPES: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "camera_dropout": (("probability",), ()),
    "depth_noise": (("sigma_at_2m",), ()),
    "odometry_drift": (("per_m",), ()),
    "detector_miss": (("probability",), ()),
    "detector_false_positive": (("rate_per_frame", "label"), ()),
    "detector_confusion": (("probability", "from", "to"), ()),
    "command_latency": (("latency_s",), ()),
    "push": (("force",), ()),
    "sensor_stop": (("sensor",), ()),
    "base_silence": ((), ()),
    "can_frame_drop": (("probability",), ()),
}
_TIMING_KEYS = ("type", "start_s", "duration_s")


@dataclass(frozen=True)
class Fault:
    """One fault: its type, activity window (s, simulated time) and type-specific params."""

    type: str
    start_s: float = 0.0
    duration_s: float | None = None
    params: Mapping[str, Any] = field(default_factory=dict)

    def active_at(self, t_s: float) -> bool:
        if t_s < self.start_s:
            return False
        return self.duration_s is None or t_s < self.start_s + self.duration_s

    @classmethod
    def from_any(cls, item: Any) -> Fault:
        """Accept a Fault, a mapping as in the scenario file, or a pydantic model of one."""
        if isinstance(item, Fault):
            return item
        if hasattr(item, "model_dump"):
            raw = item.model_dump(by_alias=True, exclude_none=False)
        elif isinstance(item, Mapping):
            raw = dict(item)
        else:
            raise BadInputError(f"a fault must be a mapping, got {type(item).__name__}")
        kind = raw.get("type")
        if kind not in FAULT_TYPES:
            known = ", ".join(sorted(FAULT_TYPES))
            raise BadInputError(f"unknown fault type {kind!r}; known: {known}")
        required, _ = FAULT_TYPES[kind]
        params = {k: v for k, v in raw.items() if k not in _TIMING_KEYS and v is not None}
        missing = [k for k in required if k not in params]
        if missing:
            raise BadInputError(f"fault {kind} needs {', '.join(missing)}")
        start_s = float(raw.get("start_s") or 0.0)
        duration = raw.get("duration_s")
        duration_s = None if duration is None else float(duration)
        if start_s < 0 or (duration_s is not None and duration_s < 0):
            raise BadInputError(f"fault {kind}: start_s and duration_s must be >= 0")
        return cls(kind, start_s, duration_s, params)


def derive_seed(seed: int, consumer: str) -> int:
    """A stable 64-bit seed for one consumer (crc32, not Python's salted hash)."""
    return (int(seed) & 0xFFFFFFFF) << 32 | zlib.crc32(consumer.encode())


class FaultSchedule:
    """The scenario's faults with queries by type and time, and seeded generators per consumer."""

    def __init__(self, faults: Iterable[Any] = (), seed: int = 0) -> None:
        self.faults: tuple[Fault, ...] = tuple(Fault.from_any(f) for f in faults)
        self.seed = int(seed)
        # what each fault did, by effect name (frames_dropped, ...), counted by its consumers
        self.effects: tuple[Counter[str], ...] = tuple(Counter() for _ in self.faults)

    def note(self, fault_type: str, t_s: float, effect: str, count: int = 1, **match: Any) -> None:
        """Count `count` of `effect` for every fault of `fault_type` active at t_s whose params
        equal `match` (sensor="camera"): what the fault did, for the run's `faults` list."""
        if count <= 0:
            return
        for fault, effects in zip(self.faults, self.effects, strict=True):
            if fault.type != fault_type or not fault.active_at(t_s):
                continue
            if all(fault.params.get(k) == v for k, v in match.items()):
                effects[effect] += count

    def active_indices(self, t_s: float) -> frozenset[int]:
        """Indices (file order) of the faults active at t_s."""
        return frozenset(i for i, f in enumerate(self.faults) if f.active_at(t_s))

    def report(self, end_s: float) -> list[dict[str, Any]]:
        """One entry per scenario fault for result.json: type, start_s, end_s (the end of its
        window or of the run, None when the run ended before it began), its parameters and the
        counts of what it did."""
        out: list[dict[str, Any]] = []
        for fault, effects in zip(self.faults, self.effects, strict=True):
            began = fault.start_s < end_s
            window_end = end_s if fault.duration_s is None else fault.start_s + fault.duration_s
            out.append(
                {
                    "type": fault.type,
                    "start_s": fault.start_s,
                    "end_s": round(min(window_end, end_s), 6) if began else None,
                    "params": {k: _json_value(v) for k, v in fault.params.items()},
                    "effects": dict(sorted(effects.items())),
                }
            )
        return out

    def active(self, fault_type: str, t_s: float) -> list[Mapping[str, Any]]:
        """Params of every fault of `fault_type` active at simulated time t_s (file order)."""
        if fault_type not in FAULT_TYPES:
            raise ValueError(f"unknown fault type {fault_type!r}")
        if not self.faults:  # most runs: asked several times a physics step
            return []
        return [f.params for f in self.faults if f.type == fault_type and f.active_at(t_s)]

    def any_active(self, fault_type: str, t_s: float) -> bool:
        return bool(self.active(fault_type, t_s))

    def probability(self, fault_type: str, t_s: float, key: str = "probability") -> float:
        """Combined probability of independent overlapping faults: 1 - prod(1 - p)."""
        keep = 1.0
        for params in self.active(fault_type, t_s):
            keep *= 1.0 - min(1.0, max(0.0, float(params[key])))
        return 1.0 - keep

    def total(self, fault_type: str, t_s: float, key: str) -> float:
        """Sum of a parameter over the active faults (drift rates, latencies)."""
        return sum(float(p[key]) for p in self.active(fault_type, t_s))

    def quadrature(self, fault_type: str, t_s: float, key: str) -> float:
        """Root-sum-square of a parameter over the active faults (independent noise sigmas)."""
        return math.sqrt(sum(float(p[key]) ** 2 for p in self.active(fault_type, t_s)))

    def sensor_stopped(self, sensor: str, t_s: float) -> bool:
        return any(p["sensor"] == sensor for p in self.active("sensor_stop", t_s))

    def push_force_n(self, t_s: float) -> tuple[float, float, float]:
        """Sum of the active pushes' forces, world frame, newtons."""
        fx = fy = fz = 0.0
        for params in self.active("push", t_s):
            force = [*params["force"], 0.0, 0.0, 0.0]
            fx, fy, fz = fx + float(force[0]), fy + float(force[1]), fz + float(force[2])
        return fx, fy, fz

    def rng(self, consumer: str) -> np.random.Generator:
        """A fresh generator for one consumer ("camera", "pose", "detector", ...), from the seed.

        Each consumer draws from its own stream, so adding draws in one does not change another.
        """
        return np.random.default_rng(derive_seed(self.seed, consumer))


def _json_value(value: Any) -> Any:
    """A fault parameter as JSON holds it (tuples of forces as lists)."""
    if isinstance(value, tuple | list):
        return [_json_value(v) for v in value]
    return value
