"""Bird's-eye mapping: occupancy grid from depth and a semantic layer of object instances."""

from gcvln.mapping.bev_map import BevMap, MapParams
from gcvln.mapping.objects import ObjectInstance, ObjectMap
from gcvln.mapping.occupancy import OccupancyGrid

__all__ = ["BevMap", "MapParams", "ObjectInstance", "ObjectMap", "OccupancyGrid"]
