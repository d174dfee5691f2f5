"""On-robot runs (`testbench run SCENARIO --hardware CONFIG`): real base, camera and pose sensor.

The scenario's `robot.start` is where the robot stands: the odom frame's origin (REP-105), so
goal, reference path and metrics are in the scenario's own frame ("the start frame") and the
pose source's odom poses are mapped into it by the start pose. No world is needed, and none is
used: the navigation error is the Euclidean distance from the final pose to the goal (no
geodesic without a map), the path is the pose trace, collisions are not measured (a bump stops
the base as a fault).

Order of a run, nothing moving before the last step: load the scenario and the config, check
every backend's SDK (missing: one line naming the extra, exit 2), build the agent (a kind that
needs ground truth is refused, exit 2), print the plan and ask for confirmation (y/N; without
a terminal and without --yes: refuse, exit 2), open every device (one that does not answer:
zero whatever was opened, close it, exit 3), wait until the base is enabled and the pose and
camera deliver, then run the loop on the wall clock.

Exit status: 0 / 1 as in simulation (the scenario's `expect`), 3 after a fault (DriverError,
SensorFault, an agent error): stop_reason "fault"; 130 after Ctrl-C (SIGINT) and 143 after
SIGTERM: stop_reason "interrupted" with `interrupted_by`. Whatever ends the loop, the base is
commanded zero and every device is closed (the base's close() sends zero, standby and brake).
A second Ctrl-C while stopping raises KeyboardInterrupt (the devices are still closed).
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import json
import logging
import math
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType
from typing import Any, Protocol, TextIO

import numpy as np

from gcvln.config import AgentConfig
from gcvln.ports import Agent, Clock, PoseSource
from gcvln.types import (
    FloatArray,
    Observation,
    Pose2D,
    Pose3D,
    PoseStamped,
    RgbdFrame,
    Stop,
    Twist,
)
from testbench.errors import (
    BadInputError,
    DriverError,
    MissingDependencyError,
    RuntimeFault,
    SensorFault,
)
from testbench.robot_model import RobotModel
from testbench.runner.hardware_config import HardwareConfig
from testbench.runner.result import Result
from testbench.scenario import Scenario

log = logging.getLogger(__name__)

EXIT_BAD_INPUT, EXIT_FAULT, EXIT_SIGINT, EXIT_SIGTERM = 2, 3, 130, 143
SIGNAL_EXIT = {"SIGINT": EXIT_SIGINT, "SIGTERM": EXIT_SIGTERM}
SERVICE_PERIOD_S = 0.002  # base bus I/O between control steps (the speed stream is 50 Hz)
POSE_HOLD_S = 0.25  # no fresh pose for this long: command zero, whatever the agent says
METRICS_NOTE = (
    "on the robot: path = pose-source trace in the start frame (odom origin = robot.start);"
    " ne/osr = Euclidean distance to the goal in that frame (no geodesic without a world);"
    " collisions not measured"
)


# ---------------------------------------------------------------------------------------------
# stopping on signals


class StopRequest:
    """Set by a signal handler (or a caller) to make the loop stop at its next service call."""

    def __init__(self) -> None:
        self.signal_name: str | None = None

    @property
    def requested(self) -> bool:
        return self.signal_name is not None

    def request(self, signal_name: str) -> None:
        if self.signal_name is None:
            self.signal_name = signal_name


@contextlib.contextmanager
def stop_on_signals(stop: StopRequest) -> Iterator[None]:
    """SIGINT and SIGTERM set `stop` instead of raising; the old handlers come back on exit.

    A second SIGINT raises KeyboardInterrupt, so a loop stuck in a driver call can still be
    broken. Off the main thread (where handlers cannot be installed) this does nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum: int, frame: FrameType | None) -> None:
        name = signal.Signals(signum).name
        if stop.requested and signum == signal.SIGINT:
            raise KeyboardInterrupt
        log.warning("%s received: stopping the robot", name)
        stop.request(name)

    previous = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, old in previous.items():
            signal.signal(s, old)


# ---------------------------------------------------------------------------------------------
# device adapters


class MountedPoseSource:
    """A pose sensor mounted off the base centre -> base_link poses in the odom frame.

    The sensor reports its own pose in its start frame; with the mount M (base_link -> sensor,
    planar) the base pose is B = M * R' * M^-1, R' being the reading relative to the first one,
    so the odom origin is where the base stood at the first reading. Twists are moved from the
    sensor to the base centre (v_base = Rz(psi) v_sensor - w x r)."""

    def __init__(self, sensor: PoseSource, mount: Pose2D) -> None:
        self.sensor = sensor
        self.mount = mount
        self._first_inverse: Pose2D | None = None

    def read(self) -> PoseStamped | None:
        reading = self.sensor.read()
        if reading is None:
            return None
        if self._first_inverse is None:
            self._first_inverse = reading.pose.inverse()
        relative = self._first_inverse.compose(reading.pose)
        pose = self.mount.compose(relative).compose(self.mount.inverse())
        c, s = math.cos(self.mount.yaw), math.sin(self.mount.yaw)
        t = reading.twist
        wz = t.wz
        vx = c * t.vx - s * t.vy + wz * self.mount.y
        vy = s * t.vx + c * t.vy - wz * self.mount.x
        return PoseStamped(pose, reading.stamp_s, reading.confidence, Twist(vx, vy, wz))

    def close(self) -> None:
        _close_quietly(self.sensor)


class LatestFrameReader:
    """Reads a (blocking) camera in a background thread; read() returns the newest unseen frame.

    The Orbbec SDK blocks up to timeout_ms per frame set; the control loop must not, or the
    base's speed stream and watchdogs would stall. An error in the thread is raised by the
    next read() (DriverError)."""

    def __init__(self, camera: Any, idle_s: float = 0.001) -> None:
        self.camera = camera
        self.idle_s = idle_s
        self._lock = threading.Lock()
        self._latest: RgbdFrame | None = None
        self._error: BaseException | None = None
        self._running = True
        self.frames_read = 0
        self._thread = threading.Thread(target=self._run, name="camera-reader", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while self._running:
            try:
                frame = self.camera.read()
            except BaseException as exc:
                with self._lock:
                    self._error = exc
                return
            if frame is None:
                time.sleep(self.idle_s)
                continue
            with self._lock:
                self._latest = frame
                self.frames_read += 1

    def read(self) -> RgbdFrame | None:
        with self._lock:
            frame, self._latest = self._latest, None
            error = self._error
        if error is not None:
            if isinstance(error, RuntimeFault):
                raise error
            raise DriverError(f"camera failed: {error}") from error
        return frame

    def close(self) -> None:
        self._running = False
        self._thread.join(timeout=2.0)
        _close_quietly(self.camera)


def _close_quietly(device: Any) -> None:
    close = getattr(device, "close", None)
    if close is None:
        return
    try:
        close()
    except Exception as exc:  # closing must go on for the other devices
        log.warning("could not close %s: %s", type(device).__name__, exc)


# ---------------------------------------------------------------------------------------------
# devices


@dataclass
class Devices:
    """Opened devices for one run: a base driver (send, state, tick, close), an RgbdSource,
    a PoseSource (base_link in odom) and the clock they all stamp with."""

    base: Any
    camera: Any
    pose: Any
    clock: Clock

    def close(self) -> None:
        """Zero the base, then close every device (each even if another fails)."""
        _zero(self.base)
        for device in (self.base, self.camera, self.pose):
            _close_quietly(device)


def check_backends(config: HardwareConfig) -> None:
    """Every backend's SDK importable, or MissingDependencyError naming every missing extra
    (one line). Nothing is opened."""
    from testbench.hal.registry import find_backend, load_backend

    missing: list[str] = []
    for role, kind in (
        ("base", config.base.backend),
        ("camera", config.camera.backend),
        ("pose", config.pose.backend),
    ):
        try:
            load_backend(find_backend(role, kind))
        except MissingDependencyError as exc:
            missing.append(str(exc))
    if missing:
        raise MissingDependencyError("; ".join(missing) + "; nothing was started")


def open_devices(
    config: HardwareConfig,
    robot: RobotModel,
    clock: Clock,
    stop: StopRequest | None = None,
) -> Devices:
    """Open base, camera and pose sensor from the config, then wait until all three answer.

    DriverError (exit 3) when one cannot be opened or does not answer within
    config.control.startup_timeout_s; whatever was opened is zeroed and closed first."""
    from testbench.hal.registry import open_base, open_camera, open_pose
    from testbench.hal.robot_facts import load_base_facts

    facts = load_base_facts(robot.name)
    opened: list[Any] = []
    try:
        base = _opening(
            "base",
            config.base.where(),
            lambda: open_base(
                config.base.backend,
                clock=clock,
                robot=facts.spec,
                timing=facts.timing,
                geometry=facts.geometry,
                **config.base.options(),
            ),
        )
        opened.append(base)
        camera = _opening(
            "camera",
            config.camera.where(),
            lambda: open_camera(config.camera.backend, clock=clock, **config.camera.options()),
        )
        opened.append(camera)
        reader = LatestFrameReader(camera)
        opened[-1] = reader
        sensor = _opening(
            "pose sensor",
            config.pose.where(),
            lambda: open_pose(config.pose.backend, clock=clock, **config.pose.options()),
        )
        mount = robot.sensors.pose
        pose = MountedPoseSource(
            sensor,
            Pose2D(
                mount.mount_xyz_m[0], mount.mount_xyz_m[1], math.radians(mount.mount_rpy_deg[2])
            ),
        )
        opened.append(pose)
        devices = Devices(base, reader, pose, clock)
        wait_until_ready(devices, config.control.startup_timeout_s, stop)
        return devices
    except BaseException:
        if opened:
            _zero(opened[0])
        for device in reversed(opened):
            _close_quietly(device)
        raise


def _opening(what: str, where: str, open_fn: Callable[[], Any]) -> Any:
    try:
        return open_fn()
    except (BadInputError, RuntimeFault):
        raise
    except Exception as exc:  # an SDK's own error types
        raise DriverError(f"cannot open the {what} ({where}): {exc}") from exc


def wait_until_ready(
    devices: Devices,
    timeout_s: float,
    stop: StopRequest | None = None,
    waiter: Waiter | None = None,
) -> tuple[PoseStamped, RgbdFrame]:
    """Service the base until it is ready and take the first pose and frame, within timeout_s.

    The first pose and frame are consumed (the loop starts with fresh ones)."""
    clock = devices.clock
    waiter = waiter or WallClockWaiter(clock)
    deadline = clock.now_s() + timeout_s
    pose: PoseStamped | None = None
    frame: RgbdFrame | None = None
    while True:
        devices.base.tick()
        if pose is None:
            pose = devices.pose.read()
        if frame is None:
            frame = devices.camera.read()
        ready = bool(getattr(devices.base, "ready", True))
        if ready and pose is not None and frame is not None:
            return pose, frame
        if stop is not None and stop.requested:
            raise _Interrupted(stop.signal_name or "SIGINT")
        if clock.now_s() >= deadline:
            missing = [
                name
                for name, ok in (("base (not enabled)", ready), ("pose", pose), ("camera", frame))
                if not ok
            ]
            raise DriverError(
                f"no answer within {timeout_s:g} s from: {', '.join(missing)}; check power,"
                " cables and the hardware config; nothing was driven"
            )
        waiter.wait_until(clock.now_s() + 0.01, lambda: True)


class _Interrupted(Exception):
    def __init__(self, signal_name: str) -> None:
        super().__init__(signal_name)
        self.signal_name = signal_name


def _zero(base: Any) -> None:
    """Command zero, best effort (a faulted base has already stopped itself)."""
    try:
        base.send(Twist())
    except Exception as exc:
        log.debug("zero command not sent (%s): %s", type(base).__name__, exc)
        with contextlib.suppress(Exception):
            base.estop()


# ---------------------------------------------------------------------------------------------
# pacing


class Waiter(Protocol):
    """Waits until the clock reaches deadline_s, calling service() meanwhile; returns early
    when service() returns False."""

    def wait_until(self, deadline_s: float, service: Callable[[], bool]) -> None: ...


class WallClockWaiter:
    """Sleeps on the wall clock, servicing every service_period_s."""

    def __init__(self, clock: Clock, service_period_s: float = SERVICE_PERIOD_S) -> None:
        self.clock = clock
        self.service_period_s = service_period_s

    def wait_until(self, deadline_s: float, service: Callable[[], bool]) -> None:
        while True:
            if not service():
                return
            remaining = deadline_s - self.clock.now_s()
            if remaining <= 0:
                return
            time.sleep(min(self.service_period_s, remaining))


# ---------------------------------------------------------------------------------------------
# the loop


@dataclass(frozen=True)
class Task:
    """What the run is judged by, in the start frame (the scenario's coordinates)."""

    start: Pose2D
    goal_xy: tuple[float, float]
    goal_radius_m: float
    time_limit_s: float
    distance_limit_m: float
    reference_path_xy: tuple[tuple[float, float], ...] = ()

    @classmethod
    def from_scenario(cls, scenario: Scenario) -> Task:
        start = scenario.robot.start
        return cls(
            start=Pose2D(float(start.at[0]), float(start.at[1]), math.radians(float(start.yaw))),
            goal_xy=(float(scenario.goal.at[0]), float(scenario.goal.at[1])),
            goal_radius_m=float(scenario.goal.radius),
            time_limit_s=float(scenario.limits.time_s),
            distance_limit_m=float(scenario.limits.distance_m),
            reference_path_xy=tuple(
                (float(p[0]), float(p[1])) for p in (scenario.reference_path or [])
            ),
        )

    def to_start_frame(self, odom: Pose2D) -> Pose2D:
        return self.start.compose(odom)

    def goal_distance_m(self, xy: Sequence[float]) -> float:
        return math.hypot(xy[0] - self.goal_xy[0], xy[1] - self.goal_xy[1])


@dataclass(frozen=True)
class LoopSettings:
    """Rates and timeouts of the on-robot loop (seconds, hertz)."""

    control_rate_hz: float = 20.0
    sensor_timeout_s: float = 10.0  # a sensor silent this long ends the run (fault)
    pose_hold_s: float = POSE_HOLD_S
    progress_period_s: float = 0.5
    settle_s: float = 1.0  # after the zero: follow the pose until the base is at rest
    settle_step_m: float = 0.001  # at rest: moved less than this between two control steps


@dataclass(frozen=True)
class LoopProgress:
    """A snapshot for the live progress line (start frame)."""

    time_s: float
    driven_m: float
    goal_distance_m: float
    status: str


@dataclass
class DriveTrace:
    """What happened: poses (start frame) at every control step, and how it ended."""

    stamps_s: list[float] = field(default_factory=list)
    poses: list[Pose2D] = field(default_factory=list)
    planning_ms: list[float] = field(default_factory=list)
    stop_reason: str = "stopped"
    fault: str | None = None
    agent_stopped: bool = False
    interrupted_by: str | None = None
    duration_s: float = 0.0
    control_steps: int = 0
    overruns: int = 0
    pose_readings: int = 0
    camera_frames: int = 0
    held_still_steps: int = 0
    final_command: Twist = field(default_factory=Twist)
    settle_s: float = 0.0  # how long the base took to come to rest after the zero

    @property
    def path_xy(self) -> FloatArray:
        return np.asarray([(p.x, p.y) for p in self.poses], dtype=float).reshape(-1, 2)


def drive(
    agent: Agent,
    devices: Devices,
    task: Task,
    settings: LoopSettings = LoopSettings(),
    *,
    stop: StopRequest | None = None,
    waiter: Waiter | None = None,
    camera_mount: FloatArray | None = None,
    progress: Callable[[LoopProgress], None] | None = None,
) -> DriveTrace:
    """Run the agent on opened devices until it stops, a limit is reached, a fault or a stop
    request; always ends by commanding zero (it does not close the devices).

    The agent sees Observation(clock time, pose (odom), the newest camera frame, base state)
    at control_rate_hz; the base is serviced (tick) between control steps by `waiter`.
    `camera_mount` (4x4 base_link -> optical) replaces each frame's camera_pose by the latest
    odom pose composed with it (the camera driver does not know the robot's pose)."""
    stop = stop or StopRequest()
    clock = devices.clock
    waiter = waiter or WallClockWaiter(clock)
    trace = DriveTrace()
    base = devices.base
    needs_camera = bool(getattr(agent, "needs_camera", True))
    period_s = 1.0 / settings.control_rate_hz

    def service() -> bool:
        base.tick()
        return not stop.requested

    t0 = clock.now_s()
    next_s = t0
    latest: PoseStamped | None = None
    last_pose_s = last_frame_s = t0
    driven_m = 0.0
    next_progress_s = 0.0
    trace.stamps_s.append(0.0)
    trace.poses.append(task.start)
    try:
        while True:
            waiter.wait_until(next_s, service)
            if stop.requested:
                trace.stop_reason, trace.interrupted_by = "interrupted", stop.signal_name
                break
            now = clock.now_s()
            elapsed = now - t0
            next_s += period_s
            if next_s <= now:  # a step ran late: skip ahead, do not burst
                trace.overruns += 1
                next_s = now + period_s
            pose = devices.pose.read()
            if pose is not None:
                latest, last_pose_s = pose, now
                trace.pose_readings += 1
            frame = devices.camera.read() if needs_camera else None
            if frame is not None:
                last_frame_s = now
                trace.camera_frames += 1
                if camera_mount is not None and latest is not None:
                    frame = dataclasses.replace(
                        frame, camera_pose=_camera_pose(latest.pose, camera_mount)
                    )
            silent = _silence(now, last_pose_s, last_frame_s, needs_camera, settings)
            if silent:
                raise SensorFault(silent)
            trace.control_steps += 1
            here = task.to_start_frame(latest.pose) if latest is not None else task.start
            driven_m += math.hypot(here.x - trace.poses[-1].x, here.y - trace.poses[-1].y)
            trace.stamps_s.append(elapsed)
            trace.poses.append(here)
            observation = Observation(now, pose, frame, base.state())
            tic = time.perf_counter()
            action = agent.step(observation)
            trace.planning_ms.append((time.perf_counter() - tic) * 1000.0)
            if isinstance(action, Stop):
                trace.stop_reason, trace.agent_stopped = action.reason, True
                break
            command = action if isinstance(action, Twist) else Twist()
            if now - last_pose_s > settings.pose_hold_s or (
                latest is not None and latest.confidence == 0
            ):
                # Driving on a stale or lost pose is driving blind.
                command = Twist()
                trace.held_still_steps += 1
            base.send(command)
            if elapsed >= task.time_limit_s:
                trace.stop_reason = "time_limit"
                break
            if driven_m >= task.distance_limit_m:
                trace.stop_reason = "distance_limit"
                break
            if progress is not None and elapsed >= next_progress_s:
                next_progress_s = elapsed + settings.progress_period_s
                status = str(getattr(agent, "status", lambda: "")() or "")
                progress(
                    LoopProgress(elapsed, driven_m, task.goal_distance_m((here.x, here.y)), status)
                )
    except RuntimeFault as exc:
        trace.stop_reason, trace.fault = "fault", str(exc)
        log.error("runtime fault: %s", exc)
    except KeyboardInterrupt:
        trace.stop_reason, trace.interrupted_by = "interrupted", "SIGINT"
    except Exception as exc:  # an agent bug must not leave the robot driving
        log.exception("the agent failed")
        trace.stop_reason, trace.fault = "fault", f"agent error: {type(exc).__name__}: {exc}"
    finally:
        _zero(base)
        trace.final_command = getattr(base, "commanded", Twist())
        trace.duration_s = clock.now_s() - t0
    _settle(devices, task, trace, settings, waiter, t0)
    return trace


def _settle(
    devices: Devices,
    task: Task,
    trace: DriveTrace,
    settings: LoopSettings,
    waiter: Waiter,
    t0_s: float,
) -> None:
    """After the zero, follow the pose until the base is at rest (or settle_s passed) and end
    the trace there: a real base coasts, and the metrics are about where it came to rest."""
    clock = devices.clock
    start_s = clock.now_s()
    period_s = 1.0 / settings.control_rate_hz
    last: PoseStamped | None = None

    def service() -> bool:
        with contextlib.suppress(RuntimeFault):  # a faulted base keeps itself stopped
            devices.base.tick()
        return True

    try:
        while clock.now_s() - start_s < settings.settle_s:
            waiter.wait_until(clock.now_s() + period_s, service)
            pose = devices.pose.read()
            if pose is None:
                continue
            previous, last = last, pose
            if previous is not None:
                step_m = previous.pose.distance_to(pose.pose)
                turn_rad = abs(math.remainder(pose.pose.yaw - previous.pose.yaw, 2 * math.pi))
                if step_m < settings.settle_step_m and turn_rad < 2 * settings.settle_step_m:
                    break
    except (RuntimeFault, KeyboardInterrupt) as exc:
        log.warning("stopped following the pose after the stop: %s", exc or type(exc).__name__)
    trace.settle_s = clock.now_s() - start_s
    if last is not None:
        trace.stamps_s.append(clock.now_s() - t0_s)
        trace.poses.append(task.to_start_frame(last.pose))


def _silence(
    now_s: float, pose_s: float, frame_s: float, needs_camera: bool, settings: LoopSettings
) -> str | None:
    limit = settings.sensor_timeout_s
    if now_s - pose_s > limit:
        return f"pose sensor silent for {now_s - pose_s:.1f} s (limit {limit:g} s)"
    if needs_camera and now_s - frame_s > limit:
        return f"camera silent for {now_s - frame_s:.1f} s (limit {limit:g} s)"
    return None


def camera_mount_matrix(robot: RobotModel) -> FloatArray:
    """4x4 base_link -> camera optical frame from robot.yaml's camera mount (REP-103 optical)."""
    from scipy.spatial.transform import Rotation

    cam = robot.sensors.camera
    mount = np.eye(4)
    mount[:3, :3] = Rotation.from_euler("xyz", np.radians(cam.mount_rpy_deg)).as_matrix()
    mount[:3, 3] = cam.mount_xyz_m
    optical = np.eye(4)
    # Link (x forward, y left, z up) -> optical (z forward, x right, y down).
    optical[:3, :3] = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
    return np.asarray(mount @ optical, dtype=float)


def _camera_pose(odom: Pose2D, mount: FloatArray) -> Pose3D:
    from scipy.spatial.transform import Rotation

    c, s = math.cos(odom.yaw), math.sin(odom.yaw)
    base = np.eye(4)
    base[:2, :2] = [[c, -s], [s, c]]
    base[:2, 3] = [odom.x, odom.y]
    m = base @ mount
    x, y, z, w = Rotation.from_matrix(m[:3, :3]).as_quat()
    return Pose3D(
        (float(m[0, 3]), float(m[1, 3]), float(m[2, 3])), (float(x), float(y), float(z), float(w))
    )


# ---------------------------------------------------------------------------------------------
# agent and result


def build_on_robot_agent(scenario: Scenario, robot: RobotModel, config: AgentConfig) -> Agent:
    """The scenario's agent without ground truth; BadInputError for kinds that need a world.

    reference: drives the scenario's reference_path (start frame), refused without one;
    gcvln and landmark (they perceive, no ground truth): through
    testbench.agents.factory.build_agent with a world-less OdomContext and sim None (the
    factory refuses them while it has no real detector)."""
    kind = scenario.agent.kind
    task = Task.from_scenario(scenario)
    if kind == "reference":
        if not task.reference_path_xy:
            raise BadInputError(
                f"{scenario.name}: agent kind 'reference' on the robot needs the scenario's"
                " reference_path (in the start frame): there is no world to plan one on"
            )
        from testbench.agents.reference import ReferenceAgent

        return ReferenceAgent(reference_path_odom(task), robot.spec())
    from testbench.agents.factory import build_agent

    try:
        return build_agent(scenario, OdomContext.from_task(scenario, task), robot, config, None)  # type: ignore[arg-type]
    except BadInputError as exc:
        raise BadInputError(f"{scenario.name}: on the robot: {exc}") from exc


def reference_path_odom(task: Task) -> FloatArray:
    """The reference path (start frame), starting at the start, in the odom frame."""
    path = np.asarray(task.reference_path_xy, dtype=float).reshape(-1, 2)
    start_xy = np.array([task.start.x, task.start.y])
    if len(path) == 0 or not np.allclose(path[0], start_xy):
        path = np.vstack([start_xy, path])
    inverse = task.start.inverse()
    return np.asarray([_xy(inverse.compose(Pose2D(x, y))) for x, y in path], dtype=float)


def _xy(p: Pose2D) -> tuple[float, float]:
    return (p.x, p.y)


@dataclass(frozen=True, eq=False)
class OdomContext:
    """The part of an EpisodeContext that exists without a world (start frame, no layout)."""

    scenario: Scenario
    start: Pose2D
    goal_xy: FloatArray
    reference_path_xy: FloatArray
    shortest_path_m: float
    seed: int
    layout: None = None
    truth: None = None

    @classmethod
    def from_task(cls, scenario: Scenario, task: Task) -> OdomContext:
        reference = _reference_start_frame(task)
        return cls(
            scenario,
            task.start,
            np.asarray(task.goal_xy, dtype=float),
            reference,
            _path_length(reference),
            scenario.seed,
        )

    def goal_distance(self, points_xy: FloatArray) -> FloatArray:
        """Euclidean distance (m) of start-frame points (N, 2) to the goal."""
        pts = np.asarray(points_xy, dtype=float).reshape(-1, 2)
        return np.asarray(np.linalg.norm(pts - self.goal_xy, axis=1), dtype=float)

    def world_to_odom(self, points_xy: FloatArray) -> FloatArray:
        inverse = self.start.inverse()
        pts = np.asarray(points_xy, dtype=float).reshape(-1, 2)
        return np.asarray([_xy(inverse.compose(Pose2D(x, y))) for x, y in pts], dtype=float)

    def odom_to_world(self, points_xy: FloatArray) -> FloatArray:
        pts = np.asarray(points_xy, dtype=float).reshape(-1, 2)
        return np.asarray([_xy(self.start.compose(Pose2D(x, y))) for x, y in pts], dtype=float)


def _reference_start_frame(task: Task) -> FloatArray:
    """The scenario's reference path starting at the start, or the straight start-goal line."""
    start_xy = np.array([task.start.x, task.start.y])
    if task.reference_path_xy:
        path = np.asarray(task.reference_path_xy, dtype=float)
        if not np.allclose(path[0], start_xy):
            path = np.vstack([start_xy, path])
        return path
    return np.vstack([start_xy, np.asarray(task.goal_xy, dtype=float)])


def _path_length(path_xy: FloatArray) -> float:
    if len(path_xy) < 2:
        return 0.0
    return float(np.linalg.norm(np.diff(path_xy, axis=0), axis=1).sum())


def on_robot_result(
    scenario: Scenario,
    task: Task,
    trace: DriveTrace,
    base_kind: str,
    wall_time_s: float,
) -> Result:
    """result.json's Result from the pose trace (start frame); see METRICS_NOTE."""
    from testbench.runner.expectations import unmet_expectations
    from testbench.runner.metrics import episode_metrics

    reference = _reference_start_frame(task)
    shortest_m = _path_length(reference)
    goal = np.asarray(task.goal_xy, dtype=float)
    path = trace.path_xy
    metrics = episode_metrics(
        path,
        reference,
        lambda pts: np.asarray(np.linalg.norm(np.asarray(pts) - goal, axis=1), dtype=float),
        shortest_m,
        task.goal_radius_m,
        trace.agent_stopped,
        0,
    )
    planning = np.asarray(trace.planning_ms or [0.0])
    result = Result(
        scenario=scenario.name,
        seed=scenario.seed,
        success=metrics.success,
        ne=metrics.ne,
        osr=metrics.osr,
        spl=metrics.spl,
        ndtw=metrics.ndtw,
        sdtw=metrics.sdtw,
        path_length=metrics.path_length,
        collisions=0,
        stop_reason=trace.stop_reason,
        sim_time_s=round(trace.duration_s, 6),
        wall_time_s=wall_time_s,
        planning_ms_median=float(np.median(planning)),
        planning_ms_p95=float(np.percentile(planning, 95)),
        agent=scenario.agent.kind,
        ablation=str(getattr(scenario.agent.ablation, "value", scenario.agent.ablation)),
        base=base_kind,
        shortest_path_m=shortest_m,
        goal_radius_m=task.goal_radius_m,
        final_xy=[float(path[-1, 0]), float(path[-1, 1])],
        sim_rtf=1.0,
        fault=trace.fault,
    )
    failures = unmet_expectations(scenario.expect, result)
    result.expect_met = not failures
    result.expect_failures = failures
    return result


def result_json(result: Result, trace: DriveTrace, hardware_file: str) -> dict[str, Any]:
    """result.json on the robot: the simulation's keys plus how the figures were obtained."""
    data = result.to_json_dict()
    data.update(
        mode="hardware",
        hardware_config=hardware_file,
        metrics_note=METRICS_NOTE,
        ne_kind="euclidean",
        collisions_measured=False,
        interrupted_by=trace.interrupted_by,
        control_steps=trace.control_steps,
        control_overruns=trace.overruns,
        pose_readings=trace.pose_readings,
        camera_frames=trace.camera_frames,
        held_still_steps=trace.held_still_steps,
        settle_s=trace.settle_s,
    )
    return data


def exit_code(scenario: Scenario, result: Result, trace: DriveTrace) -> int:
    """130 / 143 after SIGINT / SIGTERM, 3 after a fault, else the expectation's 0 / 1."""
    from testbench.runner.expectations import exit_status

    if trace.interrupted_by is not None:
        return SIGNAL_EXIT.get(trace.interrupted_by, EXIT_SIGINT)
    return exit_status(scenario.expect, result)


# ---------------------------------------------------------------------------------------------
# the command


def describe_plan(
    scenario: Scenario, config: HardwareConfig, robot: RobotModel, config_file: str
) -> str:
    """What the run will do, for the person next to the robot."""
    start = scenario.robot.start
    limits = robot.limits
    lines = [
        f"on-robot run of {scenario.name} ({config_file})",
        f"  robot:       {robot.name}",
        f"  base:        {config.base.backend} on {config.base.where()}",
        f"  camera:      {config.camera.where()}",
        f"  pose:        {config.pose.where()}",
        f"  agent:       {scenario.agent.kind} (ablation {scenario.agent.ablation.value})",
        f"  instruction: {scenario.instruction.strip()}",
        f"  start:       the robot's current pose = ({start.at[0]:g}, {start.at[1]:g}) m,"
        f" yaw {start.yaw:g} deg (odom origin)",
        f"  goal:        ({scenario.goal.at[0]:g}, {scenario.goal.at[1]:g}) m,"
        f" radius {scenario.goal.radius:g} m",
        f"  limits:      {scenario.limits.time_s:g} s, {scenario.limits.distance_m:g} m;"
        f" speed <= {limits.max_linear_speed_m_s:g} m/s, {limits.max_angular_speed_rad_s:g}"
        f" rad/s; control {config.control.rate_hz:g} Hz",
        "  stop:        Ctrl-C (or SIGTERM) commands zero and closes every device",
        "  writes:      result.json and trace.json (no run.mcap on the robot yet)",
    ]
    return "\n".join(lines)


def confirm(stdin: TextIO, stderr: TextIO) -> None:
    """Ask y/N on stdin; BadInputError (exit 2, nothing started) unless the answer is yes."""
    isatty = getattr(stdin, "isatty", None)
    if stdin is None or isatty is None or not isatty():
        raise BadInputError(
            "no terminal to confirm on: pass --yes to drive the robot without asking;"
            " nothing was started"
        )
    stderr.write("The robot will move. Area clear and e-stop in reach? [y/N] ")
    stderr.flush()
    answer = stdin.readline()
    if answer.strip().lower() not in ("y", "yes"):
        raise BadInputError("not confirmed: nothing was started")


DeviceOpener = Callable[[HardwareConfig, RobotModel, Clock, StopRequest], Devices]


def run_on_robot(
    args: argparse.Namespace,
    *,
    stdin: TextIO | None = None,
    stdout: TextIO | None = None,
    stderr: TextIO | None = None,
    opener: DeviceOpener | None = None,
    clock: Clock | None = None,
    waiter: Waiter | None = None,
) -> int:
    """`testbench run SCENARIO --hardware CONFIG [--yes] [--out DIR] [--set ...]`.

    opener/clock/waiter default to the real devices (open_devices), the wall clock
    (MonotonicClock) and wall-clock sleeping; tests inject emulated ones."""
    from gcvln.config import AgentConfig
    from testbench.hal.clock import MonotonicClock
    from testbench.robot_model import find_robot
    from testbench.runner.api import default_out_dir
    from testbench.runner.hardware_config import load_hardware_config
    from testbench.scenario import load_scenario

    stdin = stdin if stdin is not None else sys.stdin
    stdout = stdout if stdout is not None else sys.stdout
    stderr = stderr if stderr is not None else sys.stderr
    if getattr(args, "seed", None) is not None:
        log.info("--seed only changes the agent's random choices on the robot")
    scenario = load_scenario(Path(args.scenario), getattr(args, "overrides", []) or [])
    config = load_hardware_config(args.hardware)
    if config.robot != scenario.robot.model:
        raise BadInputError(
            f"{args.hardware}: robot '{config.robot}' but the scenario is for"
            f" '{scenario.robot.model}'"
        )
    robot = find_robot(config.robot)
    seed = scenario.seed if getattr(args, "seed", None) is None else int(args.seed)
    agent_config = AgentConfig(seed=seed).with_params(scenario.agent.params)
    if opener is None:
        check_backends(config)
    agent = build_on_robot_agent(scenario, robot, agent_config)
    stdout.write(describe_plan(scenario, config, robot, str(args.hardware)) + "\n")
    stdout.flush()
    if not getattr(args, "yes", False):
        confirm(stdin, stderr)
    out = Path(args.out) if getattr(args, "out", None) else default_out_dir(scenario.name, "robot-")
    clock = clock or MonotonicClock()
    stop = StopRequest()
    task = Task.from_scenario(scenario)
    settings = LoopSettings(
        control_rate_hz=config.control.rate_hz, sensor_timeout_s=agent_config.sensor_timeout_s
    )
    wall_start = time.perf_counter()
    with stop_on_signals(stop):
        try:
            devices = (opener or open_devices)(config, robot, clock, stop)
        except _Interrupted as exc:
            stderr.write(f"testbench run: {exc.signal_name} while starting: nothing was driven\n")
            return SIGNAL_EXIT.get(exc.signal_name, EXIT_SIGINT)
        try:
            stderr.write("devices up: driving\n")
            trace = drive(
                agent,
                devices,
                task,
                settings,
                stop=stop,
                waiter=waiter,
                camera_mount=camera_mount_matrix(robot),
                progress=_progress_writer(scenario.name, stderr),
            )
        finally:
            devices.close()
    result = on_robot_result(
        scenario, task, trace, config.base.backend, time.perf_counter() - wall_start
    )
    result.scenario_file = str(args.scenario)
    result.out_dir = str(out)
    out.mkdir(parents=True, exist_ok=True)
    data = result_json(result, trace, str(args.hardware))
    (out / "result.json").write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")
    _write_trace(out / "trace.json", trace)
    _print_summary(result, trace, stdout)
    return exit_code(scenario, result, trace)


def _progress_writer(name: str, stream: TextIO) -> Callable[[LoopProgress], None]:
    from testbench.cli.progress import ProgressLine
    from testbench.runner.episode import Progress

    line = ProgressLine(name, stream)

    def update(p: LoopProgress) -> None:
        line.update(Progress(p.time_s, p.driven_m, p.goal_distance_m, p.status))

    return update


def _write_trace(path: Path, trace: DriveTrace) -> None:
    rows = [
        {"t_s": round(t, 4), "x": round(p.x, 4), "y": round(p.y, 4), "yaw": round(p.yaw, 5)}
        for t, p in zip(trace.stamps_s, trace.poses, strict=True)
    ]
    path.write_text(json.dumps({"frame": "start", "poses": rows}) + "\n")


def _print_summary(result: Result, trace: DriveTrace, stream: TextIO) -> None:
    from testbench.cli.progress import print_result_table

    print_result_table(result, stream)
    if trace.interrupted_by:
        stream.write(f"stopped by {trace.interrupted_by}: zero commanded, devices closed\n")
    stream.write(METRICS_NOTE + "\n")


__all__ = [
    "Devices",
    "DriveTrace",
    "LatestFrameReader",
    "LoopProgress",
    "LoopSettings",
    "MountedPoseSource",
    "StopRequest",
    "Task",
    "Waiter",
    "WallClockWaiter",
    "build_on_robot_agent",
    "camera_mount_matrix",
    "check_backends",
    "describe_plan",
    "drive",
    "exit_code",
    "on_robot_result",
    "open_devices",
    "result_json",
    "run_on_robot",
    "stop_on_signals",
    "wait_until_ready",
]
