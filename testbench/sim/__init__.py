"""The PyBullet simulation: world builder, TRIGGER-A base, virtual Gemini 336L and T265, faults.

The runner uses `Simulation` (testbench.sim.simulation); the other modules are its parts.
"""

from testbench.sim.camera import CameraSettings
from testbench.sim.faults import Fault, FaultSchedule
from testbench.sim.pose_sensor import PoseSettings
from testbench.sim.simulation import PHYSICS_RATE_HZ, SensorSettings, Simulation
from testbench.sim.world import BACKGROUND_ID, InstanceInfo

__all__ = [
    "BACKGROUND_ID",
    "PHYSICS_RATE_HZ",
    "CameraSettings",
    "Fault",
    "FaultSchedule",
    "InstanceInfo",
    "PoseSettings",
    "SensorSettings",
    "Simulation",
]
