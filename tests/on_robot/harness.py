"""An emulated robot for the on-robot loop: HEX-STD CAN driver + emulated chassis on a manual
clock, a pose source that integrates what the wheels do, a camera that delivers at a rate."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from gcvln.types import (
    CameraIntrinsics,
    Observation,
    Pose2D,
    Pose3D,
    PoseStamped,
    RgbdFrame,
    Stop,
    Twist,
)
from testbench.chassis.faults import ChassisFaults
from testbench.chassis.plant import IdealPlant
from testbench.hal.clock import ManualClock
from testbench.hal.hil import HilRig, build_hil_base
from testbench.runner.on_robot import Devices, Task, wait_until_ready

PHYSICS_DT_S = 1.0 / 240.0


class FakePose:
    """PoseSource: dead-reckons the plant's true twist in the odom frame; silent on request."""

    def __init__(self, clock: ManualClock, plant: IdealPlant) -> None:
        self.clock = clock
        self.plant = plant
        self.pose = Pose2D()
        self.silent_after_s: float | None = None
        self.closed = False

    def integrate(self, dt_s: float) -> None:
        t = self.plant.measured()
        c, s = math.cos(self.pose.yaw), math.sin(self.pose.yaw)
        self.pose = Pose2D(
            self.pose.x + (c * t.vx - s * t.vy) * dt_s,
            self.pose.y + (s * t.vx + c * t.vy) * dt_s,
            self.pose.yaw + t.wz * dt_s,
        )

    def read(self) -> PoseStamped | None:
        now = self.clock.now_s()
        if self.silent_after_s is not None and now >= self.silent_after_s:
            return None
        return PoseStamped(self.pose, now, 3, self.plant.measured())

    def close(self) -> None:
        self.closed = True


class FakeCamera:
    """RgbdSource: a 16x10 frame every 1/rate_hz seconds of the clock, None in between."""

    def __init__(self, clock: ManualClock, rate_hz: float = 5.0) -> None:
        self.clock = clock
        self.period_s = 1.0 / rate_hz
        self.next_s = 0.0
        self.delivered = 0
        self.closed = False
        self.intrinsics = CameraIntrinsics.from_hfov(16, 10, 90.0)

    def read(self) -> RgbdFrame | None:
        now = self.clock.now_s()
        if now + 1e-9 < self.next_s:
            return None
        self.next_s = now + self.period_s
        self.delivered += 1
        rgb = np.zeros((10, 16, 3), dtype=np.uint8)
        depth = np.full((10, 16), 2.0, dtype=np.float32)
        return RgbdFrame(rgb, depth, self.intrinsics, Pose3D(), now)

    def close(self) -> None:
        self.closed = True


class ManualWaiter:
    """Waiter on the manual clock: advances it in physics steps, stepping the emulated robot."""

    def __init__(self, clock: ManualClock, on_step: Callable[[], None]) -> None:
        self.clock = clock
        self.on_step = on_step
        self.steps = 0
        self.hook: Callable[[float], None] | None = None  # called with the time at each step

    def wait_until(self, deadline_s: float, service: Callable[[], bool]) -> None:
        while True:
            if not service():
                return
            if self.clock.now_s() >= deadline_s - 1e-9:
                return
            self.clock.advance(PHYSICS_DT_S)
            self.steps += 1
            self.on_step()
            if self.hook is not None:
                self.hook(self.clock.now_s())


@dataclass
class EmulatedRobot:
    """The devices of an on-robot run, emulated; `devices` is what drive() takes."""

    clock: ManualClock
    plant: IdealPlant
    rig: HilRig
    pose: FakePose
    camera: FakeCamera
    waiter: ManualWaiter
    devices: Devices = field(init=False)

    def __post_init__(self) -> None:
        self.devices = Devices(self.rig.driver, self.camera, self.pose, self.clock)

    def close(self) -> None:
        self.devices.close()
        self.rig.chassis.tick()  # the chassis takes the final zero / standby
        self.rig.chassis.close()


def emulated_robot(faults: ChassisFaults | None = None, bring_up: bool = True) -> EmulatedRobot:
    clock = ManualClock()
    plant = IdealPlant()
    rig = build_hil_base("can", plant.apply, plant.measured, clock, faults=faults)
    pose = FakePose(clock, plant)
    camera = FakeCamera(clock)

    def step() -> None:
        plant.step(PHYSICS_DT_S)
        pose.integrate(PHYSICS_DT_S)
        rig.chassis.tick()

    robot = EmulatedRobot(clock, plant, rig, pose, camera, ManualWaiter(clock, step))
    if bring_up:
        wait_until_ready(robot.devices, 3.0, waiter=robot.waiter)
    return robot


class DriveForward:
    """A trivial agent: forward at speed_m_s until the odom x reaches target_x_m, then Stop.

    `on_step(n)` is called with the step count before it answers (to inject events)."""

    needs_camera = True

    def __init__(
        self,
        target_x_m: float = 1.0,
        speed_m_s: float = 0.4,
        on_step: Callable[[int], None] | None = None,
    ) -> None:
        self.target_x_m = target_x_m
        self.speed_m_s = speed_m_s
        self.on_step = on_step
        self.steps = 0
        self.frames = 0
        self.stamps_s: list[float] = []

    def step(self, observation: Observation) -> Twist | Stop:
        self.steps += 1
        self.stamps_s.append(observation.stamp_s)
        if observation.frame is not None:
            self.frames += 1
        if self.on_step is not None:
            self.on_step(self.steps)
        if observation.pose is None:
            return Twist()
        if observation.pose.pose.x >= self.target_x_m:
            return Stop("stopped")
        return Twist(self.speed_m_s, 0.0, 0.0)


def task(
    *,
    goal_x: float = 2.0,
    goal_y: float = 1.0,
    radius: float = 0.5,
    time_s: float = 60.0,
    distance_m: float = 50.0,
) -> Task:
    """Start (1, 1) facing +x in the start frame; goal at (goal_x, goal_y)."""
    return Task(
        start=Pose2D(1.0, 1.0, 0.0),
        goal_xy=(goal_x, goal_y),
        goal_radius_m=radius,
        time_limit_s=time_s,
        distance_limit_m=distance_m,
    )


class EmulatedOpener:
    """Stands in for open_devices in run_on_robot: hands out an emulated robot, brought up;
    `calls` counts how often the run asked for the devices."""

    def __init__(self, faults: ChassisFaults | None = None) -> None:
        self.robot = emulated_robot(faults)
        self.calls = 0

    def __call__(self, config: object, robot: object, clock: object, stop: object) -> Devices:
        assert clock is self.robot.clock
        self.calls += 1
        return self.robot.devices

    def close(self) -> None:
        self.robot.rig.chassis.tick()  # the chassis takes the final zero / standby
        self.robot.rig.chassis.close()
