"""Local motion: Fast Marching planning, geodesic distances and a path follower."""

from gcvln.planning.fmm import ArrivalField, FmmPlanner, Plan, arrival_field, descend
from gcvln.planning.geodesic import geodesic_distance, shortest_path

__all__ = [
    "ArrivalField",
    "FmmPlanner",
    "Plan",
    "arrival_field",
    "descend",
    "geodesic_distance",
    "shortest_path",
]
