"""Local motion: Fast Marching planning, geodesic distances, a path follower and a navigator."""

from gcvln.planning.fmm import ArrivalField, FmmPlanner, Plan, arrival_field, descend
from gcvln.planning.follower import FollowerConfig, PathFollower
from gcvln.planning.geodesic import geodesic_distance, shortest_path
from gcvln.planning.navigator import LocalNavigator, NavStatus, NavStep

__all__ = [
    "ArrivalField",
    "FmmPlanner",
    "FollowerConfig",
    "LocalNavigator",
    "NavStatus",
    "NavStep",
    "PathFollower",
    "Plan",
    "arrival_field",
    "descend",
    "geodesic_distance",
    "shortest_path",
]
