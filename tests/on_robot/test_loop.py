"""The on-robot loop against the emulated chassis (CAN driver, manual clock): normal end, faults,
signals, Ctrl-C, limits, and the zero it always ends with."""

from __future__ import annotations

import os
import signal

import numpy as np
import pytest

from gcvln.types import Twist
from testbench.chassis.faults import ChassisFaults
from testbench.errors import DriverError
from testbench.runner.on_robot import (
    EXIT_SIGINT,
    EXIT_SIGTERM,
    LoopConfig,
    StopRequest,
    drive,
    stop_on_signals,
    wait_until_ready,
)
from tests.on_robot.harness import DriveForward, emulated_robot, task


def test_drives_to_target_and_stops_with_zero() -> None:
    robot = emulated_robot()
    agent = DriveForward(target_x_m=1.0, speed_m_s=0.4)
    try:
        trace = drive(agent, robot.devices, task(), waiter=robot.waiter)
    finally:
        robot.close()
    assert trace.stop_reason == "stopped" and trace.agent_stopped and trace.fault is None
    # Start (1, 1) in the start frame plus about 1 m forward (stops at the first step past 1 m).
    at_stop = trace.poses[-2]
    assert 2.0 <= at_stop.x <= 2.03 and abs(at_stop.y - 1.0) < 1e-6
    # Then it coasts (0.4 m/s, 1 m/s^2: about 0.08 m in 0.4 s); the trace ends at rest.
    final = trace.poses[-1]
    assert abs(final.x - (1.0 + robot.pose.pose.x)) < 1e-3
    assert 0.06 <= final.x - at_stop.x <= 0.1
    assert 0.35 <= trace.settle_s <= 0.6
    assert robot.plant.measured() == Twist()
    assert trace.final_command == Twist()
    assert robot.rig.chassis.commanded_twist == Twist()
    # 20 Hz on the clock: consecutive observations 50 ms apart.
    gaps = np.diff(agent.stamps_s)
    assert np.allclose(gaps, 0.05, atol=1.0 / 240.0 + 1e-9)
    # The camera at 5 Hz reaches the agent about every fourth step.
    assert abs(agent.frames - trace.duration_s * 5.0) <= 2


def test_chassis_silence_is_a_fault_that_ends_with_zero() -> None:
    robot = emulated_robot(ChassisFaults(silent_after_s=1.0))
    agent = DriveForward(target_x_m=100.0, speed_m_s=0.5)
    t_start = robot.clock.now_s()
    try:
        trace = drive(agent, robot.devices, task(), waiter=robot.waiter)
        assert robot.rig.driver.commanded == Twist()
        # The chassis still hears the host: zero and brake reached it.
        robot.rig.chassis.tick()
        assert robot.rig.chassis.commanded_twist == Twist()
        assert robot.rig.chassis.brake
    finally:
        robot.close()
    assert trace.stop_reason == "fault"
    assert trace.fault is not None and "stopped answering" in trace.fault
    # Silent from t = 1 s; the heartbeat watchdog (1.5 s) fires 1.5 s after the last heartbeat.
    silent_for_s = t_start + trace.duration_s - 1.0
    assert 1.4 <= silent_for_s <= 1.7
    assert trace.final_command == Twist()


def test_pose_silence_holds_still_then_faults() -> None:
    robot = emulated_robot()
    robot.pose.silent_after_s = robot.clock.now_s() + 0.5
    agent = DriveForward(target_x_m=100.0, speed_m_s=0.5)
    try:
        trace = drive(
            agent, robot.devices, task(), LoopConfig(sensor_timeout_s=2.0), waiter=robot.waiter
        )
    finally:
        robot.close()
    assert trace.stop_reason == "fault" and "pose sensor silent" in (trace.fault or "")
    assert trace.held_still_steps >= 30  # zero commanded from 0.25 s after the pose stopped
    assert abs(trace.duration_s - 2.5) < 0.1
    assert robot.plant.measured() == Twist()


def test_sigterm_stops_with_zero_and_exit_143() -> None:
    robot = emulated_robot()
    stop = StopRequest()

    def kill(step: int) -> None:
        if step == 20:
            os.kill(os.getpid(), signal.SIGTERM)

    agent = DriveForward(target_x_m=100.0, speed_m_s=0.5, on_step=kill)
    try:
        with stop_on_signals(stop):
            trace = drive(agent, robot.devices, task(), stop=stop, waiter=robot.waiter)
    finally:
        robot.close()
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL  # restored once the base closed
    assert trace.stop_reason == "interrupted" and trace.interrupted_by == "SIGTERM"
    assert agent.steps == 20  # stopped before the next control step
    assert trace.final_command == Twist()
    assert robot.rig.chassis.commanded_twist == Twist()
    from testbench.runner.on_robot import SIGNAL_EXIT

    assert SIGNAL_EXIT["SIGTERM"] == EXIT_SIGTERM == 143


def test_sigint_with_handler_and_keyboard_interrupt_without() -> None:
    robot = emulated_robot()
    stop = StopRequest()

    def interrupt(step: int) -> None:
        if step == 5:
            os.kill(os.getpid(), signal.SIGINT)

    try:
        with stop_on_signals(stop):
            trace = drive(
                DriveForward(100.0, 0.5, interrupt),
                robot.devices,
                task(),
                stop=stop,
                waiter=robot.waiter,
            )
        assert trace.interrupted_by == "SIGINT" and trace.final_command == Twist()

        def raise_interrupt(step: int) -> None:
            if step == 7:
                raise KeyboardInterrupt

        moving = drive(
            DriveForward(100.0, 0.5, raise_interrupt), robot.devices, task(), waiter=robot.waiter
        )
    finally:
        robot.close()
    assert moving.stop_reason == "interrupted" and moving.interrupted_by == "SIGINT"
    assert moving.final_command == Twist()
    assert robot.rig.chassis.commanded_twist == Twist()
    assert EXIT_SIGINT == 130


def test_agent_error_is_a_fault_with_zero() -> None:
    robot = emulated_robot()

    def boom(step: int) -> None:
        if step == 10:
            raise ValueError("bad waypoint")

    try:
        trace = drive(DriveForward(100.0, 0.5, boom), robot.devices, task(), waiter=robot.waiter)
    finally:
        robot.close()
    assert trace.stop_reason == "fault" and "bad waypoint" in (trace.fault or "")
    assert trace.final_command == Twist()


@pytest.mark.parametrize(
    ("limits", "reason"), [({"time_s": 1.0}, "time_limit"), ({"distance_m": 0.3}, "distance_limit")]
)
def test_limits_end_the_run(limits: dict[str, float], reason: str) -> None:
    robot = emulated_robot()
    try:
        trace = drive(DriveForward(100.0, 0.5), robot.devices, task(**limits), waiter=robot.waiter)
    finally:
        robot.close()
    assert trace.stop_reason == reason and trace.final_command == Twist()
    if reason == "time_limit":
        assert 1.0 <= trace.duration_s <= 1.06
    else:
        # Measured up to the stop; the coasting after it comes on top.
        driven = float(np.linalg.norm(np.diff(trace.path_xy[:-1], axis=0), axis=1).sum())
        assert 0.3 <= driven <= 0.33


def test_startup_refuses_a_base_that_never_answers() -> None:
    robot = emulated_robot(ChassisFaults(silent_after_s=0.0), bring_up=False)
    try:
        with pytest.raises(DriverError, match="did not answer"):
            wait_until_ready(robot.devices, 5.0, waiter=robot.waiter)
        # Discovery timeout of the driver (2 s), well inside the 5 s start-up budget.
        assert 2.0 <= robot.clock.now_s() <= 2.1
    finally:
        robot.close()
    assert robot.rig.driver.commanded == Twist()


def test_startup_refuses_a_silent_camera() -> None:
    robot = emulated_robot(bring_up=False)
    robot.camera.next_s = 1e9  # never delivers
    try:
        with pytest.raises(DriverError, match="camera"):
            wait_until_ready(robot.devices, 1.0, waiter=robot.waiter)
    finally:
        robot.close()
