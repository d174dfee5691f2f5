"""The robot's devices as the control loop's step source, on the wall clock (or the devices')."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from gcvln.types import FloatArray, Observation, PoseStamped, Twist
from testbench.runner.control_loop import Action, Sensed
from testbench.runner.on_robot.camera_mount import camera_pose
from testbench.runner.on_robot.devices import Devices
from testbench.runner.on_robot.pacing import Waiter
from testbench.runner.on_robot.signals import Interrupted, StopRequest
from testbench.runner.on_robot.task import Task
from testbench.runner.on_robot.trace import DriveTrace, LoopConfig


@dataclass
class RobotSteps:
    """The robot's devices as a control loop's steps, on their clock: the base serviced while
    waiting for each step, a late step skipped ahead (never a burst), the newest pose and
    frame read, zero commanded on a stale or lost pose."""

    devices: Devices
    task: Task
    config: LoopConfig
    trace: DriveTrace
    stop: StopRequest
    waiter: Waiter
    camera_mount: FloatArray | None
    needs_camera: bool
    t0_s: float = field(init=False)
    _next_s: float = field(init=False)
    _now_s: float = field(init=False)
    _last_pose_s: float = field(init=False)
    _last_frame_s: float = field(init=False)
    _latest: PoseStamped | None = None

    def __post_init__(self) -> None:
        self.t0_s = self._next_s = self._now_s = self.devices.clock.now_s()
        self._last_pose_s = self._last_frame_s = self.t0_s

    @property
    def period_s(self) -> float:
        return 1.0 / self.config.control_rate_hz

    def _service(self) -> bool:
        self.devices.base.tick()
        return not self.stop.requested

    def next_step(self) -> float:
        """Raises Interrupted when a stop was requested while waiting."""
        self.waiter.wait_until(self._next_s, self._service)
        if self.stop.requested:
            raise Interrupted(self.stop.signal_name or "SIGINT")
        now = self.devices.clock.now_s()
        self._now_s = now
        self._next_s += self.period_s
        if self._next_s <= now:  # a step ran late: skip ahead, do not burst
            self.trace.overruns += 1
            self._next_s = now + self.period_s
        return now - self.t0_s

    def sense(self) -> Sensed:
        now = self._now_s
        pose = self.devices.pose.read()
        if pose is not None:
            self._latest, self._last_pose_s = pose, now
            self.trace.pose_readings += 1
        frame = self.devices.camera.read() if self.needs_camera else None
        if frame is not None:
            self._last_frame_s = now
            self.trace.camera_frames += 1
            if self.camera_mount is not None and self._latest is not None:
                frame = dataclasses.replace(
                    frame, camera_pose=camera_pose(self._latest.pose, self.camera_mount)
                )
        latest = self._latest
        here = self.task.to_start_frame(latest.pose) if latest is not None else self.task.start
        observation = Observation(now, pose, frame, self.devices.base.state())
        t0_s = self.t0_s
        return Sensed(
            observation, here, (here.x, here.y), self._last_pose_s - t0_s, self._last_frame_s - t0_s
        )

    def decided(self, t_s: float, sensed: Sensed, action: Action) -> None:
        """Nothing is recorded on the robot yet."""

    def act(self, action: Action) -> None:
        command = action if isinstance(action, Twist) else Twist()
        latest = self._latest
        if self._now_s - self._last_pose_s > self.config.pose_hold_s or (
            latest is not None and latest.confidence == 0
        ):
            # Driving on a stale or lost pose is driving blind.
            command = Twist()
            self.trace.held_still_steps += 1
        self.devices.base.send(command)


__all__ = ["RobotSteps"]
