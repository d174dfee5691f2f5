"""The Simulation facade the episode runner uses: one PyBullet world, robot, camera, pose sensor.

Time is simulated: `now_s()` = steps x physics period (240 Hz by default); nothing here reads
the wall clock. World frame x east, y north, z up; the odom frame is the robot's start pose.
Each Simulation owns its own physics client (DIRECT, or GUI when asked), so several can live
in one process; `close()` disconnects it. A new episode is a new Simulation (a fresh
resetSimulation on a fresh client), so nothing carries over between episodes.
"""

from __future__ import annotations

import logging
import os
import sys
from collections import OrderedDict, deque
from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from typing import Any

import pybullet as p

from gcvln.types import Pose2D, Pose3D, PoseStamped, RgbdFrame, Twist
from testbench.errors import BadInputError
from testbench.lifetime import ClosesOnExit
from testbench.rates import PHYSICS_RATE_HZ, steps_per_period
from testbench.robot_model import RobotModel
from testbench.scenario.models import CameraConfig, PoseConfig, Sensors
from testbench.sim.camera import SimCamera
from testbench.sim.detector_model import IDEAL, Capture, DetectorModelConfig, detector_model_config
from testbench.sim.faults import FaultSchedule
from testbench.sim.pose_history import PoseHistory
from testbench.sim.pose_sensor import SimPoseSensor
from testbench.sim.robot import BaseMeasurement, SimBase
from testbench.sim.world import BuiltWorld, InstanceInfo, build_world, draw_floor_last
from testbench.world.layout import Layout

log = logging.getLogger(__name__)

CAPTURES_KEPT = 64  # capture records kept for the detector model (frames in flight)


@dataclass(frozen=True)
class SensorConfig:
    """The scenario's `sensors` block as the simulation uses it: the camera and pose models as
    the scenario states them, the detector's preset resolved into its model's parameters."""

    camera: CameraConfig = field(default_factory=lambda: CameraConfig.model_validate({}))
    pose: PoseConfig = field(default_factory=lambda: PoseConfig.model_validate({}))
    detector: DetectorModelConfig = IDEAL

    @property
    def frame_delay_s(self) -> float:
        """Capture to delivery of a frame with its detections (camera plus detector latency)."""
        return self.camera.latency_s + self.detector.latency_s

    @classmethod
    def from_scenario(cls, sensors: Sensors | None) -> SensorConfig:
        """From a scenario's `Sensors` (None: every default)."""
        if sensors is None:
            return cls()
        return cls(sensors.camera, sensors.pose, detector_model_config(sensors.detector))


class Simulation(ClosesOnExit):
    """One simulated episode's world.

    Loop: `send(twist)` whenever the controller decides, `step()` 240 times a simulated second.
    The camera renders on its own schedule inside step() (every physics_rate / rate_hz steps)
    and `read_camera()` hands out each new frame once; `read_pose()` is the T265's newest
    sample. Faults act on their consumers here (camera, pose, base); the detector and the
    emulated chassis query `faults` themselves.
    """

    def __init__(
        self,
        layout: Layout,
        robot: RobotModel,
        start: Pose2D,
        sensors: SensorConfig | None = None,
        faults: FaultSchedule | Iterable[Any] = (),
        seed: int = 0,
        gui: bool = False,
        physics_rate_hz: int = PHYSICS_RATE_HZ,
        control_rate_hz: float | None = None,
        camera_enabled: bool = True,
    ) -> None:
        self.robot_model = robot
        # False skips the scheduled renders (an agent that never looks saves ~90 % of the cost);
        # render() still works on demand.
        self.camera_enabled = camera_enabled
        self.sensors = sensors or SensorConfig()
        self.physics_rate_hz = int(physics_rate_hz)
        self.dt_s = 1.0 / self.physics_rate_hz
        self.camera_period_steps = steps_per_period(
            self.sensors.camera.rate_hz, self.physics_rate_hz, "camera"
        )
        self.control_period_steps = (
            steps_per_period(control_rate_hz, self.physics_rate_hz, "control")
            if control_rate_hz is not None
            else None
        )
        self.faults = faults if isinstance(faults, FaultSchedule) else FaultSchedule(faults, seed)
        self.seed = int(seed)
        if gui and sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
            raise BadInputError("--gui needs a display (DISPLAY is not set); run without --gui")
        self._cid = p.connect(p.GUI if gui else p.DIRECT)
        if self._cid < 0:
            raise BadInputError(
                "cannot open a PyBullet GUI (only one per process, and it needs a display);"
                " run without --gui"
            )
        self.client_id = self._cid
        self._gui = gui
        try:
            self._setup(layout, robot, start)
        except BaseException:
            p.disconnect(physicsClientId=self._cid)
            raise

    def _setup(self, layout: Layout, robot: RobotModel, start: Pose2D) -> None:
        cid = self._cid
        self.layout = layout
        p.resetSimulation(physicsClientId=cid)
        if self._gui:
            p.configureDebugVisualizer(p.COV_ENABLE_RENDERING, 0, physicsClientId=cid)
        p.setPhysicsEngineParameter(
            fixedTimeStep=self.dt_s, deterministicOverlappingPairs=1, physicsClientId=cid
        )
        # Every world body is static and the robot is held planar, so gravity would only make
        # the held body sag by g dt^2 per step: it is off.
        p.setGravity(0.0, 0.0, 0.0, physicsClientId=cid)
        self.world: BuiltWorld = build_world(cid, layout)
        self.base = SimBase(
            cid, robot, start, self.dt_s, self.faults, floor_body=self.world.floor_body
        )
        self.base.obstacle_bodies = self.world.obstacle_bodies
        self.floor_picture_body = draw_floor_last(self.world)  # after every other body
        self.pose_sensor = SimPoseSensor(robot.sensors.pose, self.sensors.pose, start, self.faults)
        self.camera = SimCamera(
            cid,
            robot.sensors.camera,
            self.sensors.camera,
            self.faults,
            world_base_pose=lambda: self.base.pose,
            odom_base_pose=lambda: self.pose_sensor.estimate,
            instance_lut=self.world.segmentation_to_instances,
            before_render=self.base.sync_visuals,
        )
        self._step = 0
        self._frame: RgbdFrame | None = None
        self._frame_fresh = False
        # Frames reach the host frame_delay_s after capture, stamped on the camera's clock and
        # carrying the pose sensor's estimate at that stamp (none while it is silent).
        cam = self.sensors.camera
        self._timed = self.sensors.frame_delay_s > 0.0 or cam.clock_offset_s != 0.0
        self._pose_history = PoseHistory(keep_s=self.sensors.frame_delay_s + 2.0)
        self._in_flight: deque[tuple[float, float, RgbdFrame]] = deque()
        self.captures: OrderedDict[float, Capture] = OrderedDict()
        self.frames_without_pose = 0
        self.detector_stats: Any = None  # set by the simulated detector (DetectorStats)
        self.base.after_step(0.0)
        self.pose_sensor.update(self.base.pose, self.base.twist, 0.0)
        self._record_pose(0.0)
        if self._gui:
            p.configureDebugVisualizer(p.COV_ENABLE_RENDERING, 1, physicsClientId=cid)
        self._closed = False
        self._pass_unrendered_frames = False

    def stop_rendering(self) -> None:
        """Render no more frames (nothing reads them). Each frame time still does what a frame
        does besides the picture (SimCamera.pass_frame: the wheels turn, whose collision shapes
        take part in contacts; the camera's random draws), so nothing else changes."""
        self.camera_enabled = False
        self._pass_unrendered_frames = True

    # -- time -----------------------------------------------------------------------------
    def now_s(self) -> float:
        """Simulated seconds since the start of the episode (the Clock port)."""
        return self._step * self.dt_s

    @property
    def step_count(self) -> int:
        return self._step

    def is_control_step(self) -> bool:
        """True on steps where a control_rate_hz loop should run (every step if none given)."""
        period = self.control_period_steps or 1
        return self._step % period == 0

    # -- the loop -------------------------------------------------------------------------
    def send(self, twist: Twist) -> None:
        """Command the base (body frame, clamped to the robot's limits; command_latency applies)."""
        self.base.set_command(twist, self.now_s())

    def step(self) -> None:
        """Advance one physics step: base servo and pushes, physics, collisions, pose, camera."""
        if self._closed:
            raise RuntimeError("this Simulation is closed")
        self.base.before_step(self.now_s())
        p.stepSimulation(physicsClientId=self._cid)
        self._step += 1
        now = self.now_s()
        self.base.after_step(now)
        self.pose_sensor.update(self.base.pose, self.base.twist, now)
        self._record_pose(now)
        if self._step % self.camera_period_steps == 0:
            if self.camera_enabled:
                frame = self.camera.render(now)
                if frame is not None:
                    self._captured(frame, now)
                elif not self._timed:
                    self._frame, self._frame_fresh = None, False
            elif self._pass_unrendered_frames:
                self.camera.pass_frame(now)
        if self._in_flight:
            self._deliver(now)

    # -- sensor timing --------------------------------------------------------------------
    def _record_pose(self, now_s: float) -> None:
        if self._timed:
            sample = self.pose_sensor.read()
            self._pose_history.add(now_s, None if sample is None else sample.pose)

    def _captured(self, frame: RgbdFrame, now_s: float) -> None:
        """A frame rendered at now_s: recorded for the detector, then delivered or queued."""
        stamp = now_s + self.sensors.camera.clock_offset_s
        self.captures[round(stamp, 6)] = Capture(
            self.camera.optical_pose_world(), float(self.base.twist.wz)
        )
        while len(self.captures) > CAPTURES_KEPT:
            self.captures.popitem(last=False)
        if self._timed:
            self._in_flight.append((now_s + self.sensors.frame_delay_s, stamp, frame))
            return
        if self.pose_sensor.read() is None:  # no pose to place it with: useless to the agent
            self.frames_without_pose += 1
            self._frame, self._frame_fresh = None, False
            return
        self._frame, self._frame_fresh = frame, True

    def _deliver(self, now_s: float) -> None:
        """Hand out the frames whose delay has passed, with the pose at their stamps."""
        while self._in_flight and self._in_flight[0][0] <= now_s + 1e-9:
            _, stamp, frame = self._in_flight.popleft()
            odom = self._pose_history.at(stamp)
            if odom is None:
                self.frames_without_pose += 1
                continue
            pose = self.camera.camera_pose_from_odom(odom)
            self._frame = replace(frame, camera_pose=pose, stamp_s=stamp)
            self._frame_fresh = True

    def capture_of(self, stamp_s: float) -> Capture | None:
        """The capture record of the frame stamped stamp_s (true pose, turn rate), if kept."""
        return self.captures.get(round(stamp_s, 6))

    def run_for(self, duration_s: float) -> None:
        """Step for duration_s of simulated time (rounded to whole steps)."""
        for _ in range(round(duration_s * self.physics_rate_hz)):
            self.step()

    # -- sensors --------------------------------------------------------------------------
    def read_camera(self) -> RgbdFrame | None:
        """The frame rendered since the last call, once; None if no new frame (RgbdSource)."""
        if not self._frame_fresh:
            return None
        self._frame_fresh = False
        return self._frame

    def render(self) -> RgbdFrame | None:
        """Render a frame now, off schedule (faults still apply)."""
        return self.camera.render(self.now_s())

    def read_pose(self) -> PoseStamped | None:
        """The pose sensor's newest sample in the odom frame (PoseSource); None when stopped."""
        return self.pose_sensor.read()

    def base_measurement(self) -> BaseMeasurement:
        """The drive's measured twist, wheel odometry and rim distances (for base drivers)."""
        return self.base.measurement()

    # -- ground truth ---------------------------------------------------------------------
    def true_pose(self) -> Pose2D:
        """Ground-truth base_link pose in the world frame (for metrics, never for the agent)."""
        return self.base.pose

    def true_camera_pose(self) -> Pose3D:
        """Ground-truth optical-frame pose in the world frame."""
        from testbench.sim.transforms import pose3d_from_matrix

        return pose3d_from_matrix(self.camera.optical_pose_world())

    @property
    def collisions(self) -> int:
        """Contact episodes with walls, doors and objects so far."""
        return self.base.collisions

    def collision(self, index: int) -> tuple[float, Pose2D, str]:
        """The index-th counted collision: time (s), world pose of base_link, what was hit
        (instance names, "wall" for walls, comma-separated when several)."""
        t_s, pose, bodies = self.base.collision_log[index]
        return t_s, pose, self.world.describe_bodies(bodies)

    @property
    def instances(self) -> dict[int, InstanceInfo]:
        """Instance id -> (id, class, label, name) for the segmentation's ids."""
        return self.world.instances

    def label_of(self, instance_id: int) -> tuple[str, str] | None:
        """(class label, instance name) of an instance id, None for background."""
        return self.world.label_of(instance_id)

    # -- lifetime -------------------------------------------------------------------------
    def close(self) -> None:
        if not self._closed:
            self._closed = True
            p.disconnect(physicsClientId=self._cid)
