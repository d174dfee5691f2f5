"""The simulation as the control loop's step source: physics steps up to each control step."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

from gcvln.ports import Agent
from gcvln.types import Observation, PoseStamped, RgbdFrame, Twist
from testbench.runner.control_loop import Action, Sensed
from testbench.sim.simulation import Simulation


@dataclass
class SimulatedSteps:
    """The simulation as a control loop's steps: physics steps (the base serviced, each new
    camera frame kept for the next observation) up to each control step; simulated time."""

    sim: Simulation
    base: Any
    agent: Agent
    needs_camera: bool
    recorder: Any = None
    realtime: bool = False
    _now_s: float = 0.0
    _pending: RgbdFrame | None = None
    _last_pose_s: float = 0.0  # simulated time each sensor last delivered
    _last_frame_s: float = 0.0
    _wall_t0: float = field(default_factory=time.perf_counter)

    def next_step(self) -> float:
        if self.realtime:  # pace the last step to the wall clock before the next one
            ahead_s = self._now_s - (time.perf_counter() - self._wall_t0)
            if ahead_s > 0:
                time.sleep(ahead_s)
        sim = self.sim
        while True:
            sim.step()
            self.base.tick()
            now = sim.now_s()
            frame = sim.read_camera() if self.needs_camera else None
            if frame is not None:
                self._pending = frame
                self._last_frame_s = now
                if self.recorder is not None:
                    self.recorder.camera(now, frame)
            if sim.is_control_step():
                self._now_s = now
                return now

    def sense(self) -> Sensed:
        now = self._now_s
        xy = self.sim.true_pose().xy
        place = (float(xy[0]), float(xy[1]))
        pose: PoseStamped | None = self.sim.read_pose()
        if pose is not None:
            self._last_pose_s = now
        observation = Observation(now, pose, self._pending, self.base.state())
        self._pending = None
        return Sensed(observation, place, place, self._last_pose_s, self._last_frame_s)

    def decided(self, t_s: float, sensed: Sensed, action: Action) -> None:
        if self.recorder is not None:
            self.recorder.control(t_s, self.sim, sensed.observation.pose, action, self.agent)

    def act(self, action: Action) -> None:
        self.base.send(action if isinstance(action, Twist) else Twist())


__all__ = ["SimulatedSteps"]
