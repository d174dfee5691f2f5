"""The GC-VLN agent (Algorithm 1) and the landmark baseline, with the parts they share.

core: the step and mode machine; node_solver: one way from a graph node to its solutions, over
a map_view (the agent's perception, or a known map for `testbench plan`); perception, explore
(reachable domain, frontiers), scan, rooms, events, views (what an agent shows of itself),
budget; landmark: the baseline.
"""

from gcvln.agent.budget import Budget
from gcvln.agent.core import GcvlnAgent, Mode
from gcvln.agent.events import EventLog
from gcvln.agent.landmark import LandmarkAgent
from gcvln.agent.map_view import MapView, PerceptionMapView
from gcvln.agent.node_solver import NodeSolve, NodeSolver, Outcome

__all__ = [
    "Budget",
    "EventLog",
    "GcvlnAgent",
    "LandmarkAgent",
    "MapView",
    "Mode",
    "NodeSolve",
    "NodeSolver",
    "Outcome",
    "PerceptionMapView",
]
