"""The base an episode drives through: the HAL `sim` driver, or the real CAN/serial driver
against the emulated chassis (hardware in the loop), all stepped on simulated time."""

from __future__ import annotations

from typing import Any

from gcvln.types import BaseState, Twist
from testbench.errors import BadInputError
from testbench.hal.framelog import FrameRecord
from testbench.robot_model import RobotModel
from testbench.runner.episode.context import EpisodeContext
from testbench.sim.simulation import Simulation

BASE_KINDS = ("sim", "can", "serial")


class EpisodeBase:
    """One interface for the runner: send, state, tick (every physics step), close, frames."""

    def __init__(self, driver: Any, rig: Any = None) -> None:
        self.driver = driver
        self.rig = rig

    def send(self, twist: Twist) -> None:
        self.driver.send(twist)

    def state(self) -> BaseState:
        return self.driver.state()

    def tick(self) -> None:
        if self.rig is not None:
            self.rig.tick()
        else:
            self.driver.tick()

    def drain_frames(self) -> list[FrameRecord]:
        """Bus frames exchanged since the last call (empty for the sim backend)."""
        return self.rig.frames.drain() if self.rig is not None else []

    def close(self) -> None:
        if self.rig is not None:
            self.rig.close()
        else:
            self.driver.close()


def open_episode_base(
    kind: str, sim: Simulation, robot: RobotModel, ctx: EpisodeContext, seed: int
) -> EpisodeBase:
    """Open the base of `kind` on the simulation (faults of the chassis from the scenario)."""
    if kind == "sim":
        from testbench.hal.registry import open_base

        return EpisodeBase(open_base("sim", simulation=sim))
    if kind not in BASE_KINDS:
        raise BadInputError(f"--base must be one of {', '.join(BASE_KINDS)}, not '{kind}'")
    from testbench.chassis.faults import ChassisFaults
    from testbench.hal.hil import build_hil_base
    from testbench.hal.robot_facts import load_base_facts

    facts = load_base_facts(robot.name)
    faults = _chassis_faults(ctx, seed, ChassisFaults)
    rig = build_hil_base(
        kind,
        set_velocity=sim.send,
        get_twist=lambda: sim.base_measurement().twist,
        clock=sim,
        robot=facts.spec,
        faults=faults,
        timing=facts.timing,
    )
    return EpisodeBase(rig.driver, rig)


def _chassis_faults(ctx: EpisodeContext, seed: int, cls: Any) -> Any:
    """The scenario's base_silence and can_frame_drop faults as the emulated chassis's faults."""
    options: dict[str, Any] = {"seed": seed}
    for fault in ctx.scenario.faults:
        if fault.type == "base_silence":
            options["silent_after_s"] = fault.start_s
            options["silent_for_s"] = fault.duration_s
        elif fault.type == "can_frame_drop":
            options["can_frame_drop"] = fault.probability
    return cls(**options)
