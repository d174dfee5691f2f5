"""Bird's-eye mapping: occupancy grid from depth and a semantic layer of object instances."""

from gcvln.mapping.bev_map import BevMap, MapConfig
from gcvln.mapping.objects import ObjectInstance, ObjectMap
from gcvln.mapping.occupancy import OccupancyGrid

__all__ = ["BevMap", "MapConfig", "ObjectInstance", "ObjectMap", "OccupancyGrid"]
