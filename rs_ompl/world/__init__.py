"""The world: vehicle footprint, obstacles, FCL collision and clearance, scene loaders."""

from .collision import World
from .scene import BoxObstacle, MeshObstacle, PolygonObstacle, Scene, load_scene, load_tpcap
from .vehicle import Vehicle

__all__ = ["BoxObstacle", "MeshObstacle", "PolygonObstacle", "Scene", "Vehicle", "World",
           "load_scene", "load_tpcap"]
