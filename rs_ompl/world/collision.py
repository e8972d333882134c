"""FCL collision checking and clearance of the vehicle footprint among a scene's obstacles."""

from __future__ import annotations

import math

import fcl
import numpy as np

from .polygon import triangulate
from .scene import BoxObstacle, MeshObstacle, PolygonObstacle, Scene

# The world is planar: obstacles are prisms z in [-1, 1] (meshes keep their own z), and the
# vehicle box is tall enough to meet any of them wherever they overlap in the plane.
_PRISM_HALF_HEIGHT = 1.0
_VEHICLE_HEIGHT = 1e4


def _prism(triangle: np.ndarray) -> fcl.Convex:
    """A solid triangular prism over a counter-clockwise triangle."""
    lo = np.column_stack([triangle, np.full(3, -_PRISM_HALF_HEIGHT)])
    hi = np.column_stack([triangle, np.full(3, _PRISM_HALF_HEIGHT)])
    verts = np.vstack([lo, hi])
    faces = np.array([3, 0, 2, 1, 3, 3, 4, 5, 4, 0, 1, 4, 3, 4, 1, 2, 5, 4, 4, 2, 0, 3, 5])
    return fcl.Convex(verts, 5, faces)


def obstacle_geometries(obstacle) -> list[tuple[object, fcl.Transform]]:
    """FCL geometries (with their transforms) that make up one obstacle.

    Polygons become solid triangular prisms (earcut triangles, so concave polygons are
    exact);
    boxes are FCL boxes; meshes are BVH surface models.
    """
    if isinstance(obstacle, PolygonObstacle):
        v = obstacle.vertices
        return [(_prism(tri), fcl.Transform()) for tri in triangulate(v)]
    if isinstance(obstacle, BoxObstacle):
        q = np.array([math.cos(obstacle.yaw / 2), 0.0, 0.0, math.sin(obstacle.yaw / 2)])
        box = fcl.Box(obstacle.size[0], obstacle.size[1], 2 * _PRISM_HALF_HEIGHT)
        return [(box, fcl.Transform(q, np.array([*obstacle.center, 0.0])))]
    if isinstance(obstacle, MeshObstacle):
        model = fcl.BVHModel()
        model.beginModel(len(obstacle.faces), len(obstacle.vertices))
        model.addSubModel(obstacle.vertices, obstacle.faces)
        model.endModel()
        return [(model, fcl.Transform())]
    raise TypeError(f"unknown obstacle type {type(obstacle).__name__}")


class World:
    """Validity and clearance of vehicle poses in a scene (local frame, metres, radians).

    A pose is valid when the whole footprint, grown by ``padding`` metres on every side, lies
    inside the bounds and collides with no obstacle. ``checks`` counts footprints tested
    against FCL. Planning uses ``padding = resolution / 2``: a body point moves at most
    ``resolution`` between two checked poses, so every intermediate footprint lies inside the
    padded footprint at one of them, and discrete checks become conservative.
    """

    def __init__(self, scene: Scene, padding: float = 0.0):
        if not (math.isfinite(padding) and padding >= 0.0):
            raise ValueError(f"padding must be finite and >= 0, got {padding!r}")
        self.scene = scene
        self.vehicle = scene.vehicle
        self.padding = float(padding)
        self._objects = [fcl.CollisionObject(g, tf) for o in scene.obstacles
                         for g, tf in obstacle_geometries(o)]
        self._manager = fcl.DynamicAABBTreeCollisionManager()
        if self._objects:
            self._manager.registerObjects(self._objects)
        self._manager.setup()
        v = self.vehicle
        p = self.padding
        self._body = fcl.CollisionObject(
            fcl.Box(v.length + 2 * p, v.width + 2 * p, _VEHICLE_HEIGHT), fcl.Transform())
        # Axis-aligned boxes of the obstacles, to skip FCL for footprints far from all of them.
        outlines = [o.outline() for o in scene.obstacles]
        self._boxes = np.array([[p[:, 0].min(), p[:, 0].max(), p[:, 1].min(), p[:, 1].max()]
                                for p in outlines]).reshape(-1, 4)
        self.checks = 0

    def _place(self, pose) -> None:
        x, y, yaw = pose
        off = self.vehicle.centre_offset
        q = np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])
        self._body.setTransform(fcl.Transform(
            q, np.array([x + off * math.cos(yaw), y + off * math.sin(yaw), 0.0])))

    def in_bounds(self, poses) -> np.ndarray:
        """Whether each footprint of ``(N, 3)`` poses lies inside the bounds."""
        corners = self.vehicle.footprints(poses, self.padding)
        xmin, xmax, ymin, ymax = self.scene.bounds
        x, y = corners[..., 0], corners[..., 1]
        return ((x >= xmin) & (x <= xmax) & (y >= ymin) & (y <= ymax)).all(axis=1)

    def collides(self, pose) -> bool:
        """Whether the footprint at ``pose`` touches an obstacle (bounds not checked)."""
        if not self._objects:
            return False
        self._place(pose)
        self.checks += 1
        data = fcl.CollisionData()
        self._manager.collide(self._body, data, fcl.defaultCollisionCallback)
        return bool(data.result.is_collision)

    def poses_valid(self, poses) -> np.ndarray:
        """Validity of ``(N, 3)`` poses: inside the bounds and collision-free."""
        poses = np.atleast_2d(np.asarray(poses, dtype=float))
        ok = self.in_bounds(poses)
        for i in np.flatnonzero(ok & self._near_obstacle(poses)):
            if self.collides(poses[i]):
                ok[i] = False
        return ok

    def _near_obstacle(self, poses: np.ndarray) -> np.ndarray:
        """Whether each footprint's bounding box overlaps some obstacle's bounding box."""
        if not len(self._boxes):
            return np.zeros(len(poses), dtype=bool)
        c = self.vehicle.footprints(poses, self.padding)
        lo, hi = c.min(axis=1), c.max(axis=1)  # (N, 2)
        b = self._boxes
        return ((lo[:, None, 0] <= b[None, :, 1]) & (hi[:, None, 0] >= b[None, :, 0])
                & (lo[:, None, 1] <= b[None, :, 3]) & (hi[:, None, 1] >= b[None, :, 2])).any(1)

    def is_valid(self, pose) -> bool:
        """Validity of one pose."""
        return bool(self.poses_valid(np.asarray([pose], dtype=float))[0])

    def first_invalid(self, poses) -> int:
        """Index of the first invalid pose of ``(N, 3)`` poses, or -1; stops at the first."""
        poses = np.atleast_2d(np.asarray(poses, dtype=float))
        inside = self.in_bounds(poses)
        near = self._near_obstacle(poses)
        for i in range(len(poses)):
            if not inside[i] or (near[i] and self.collides(poses[i])):
                return i
        return -1

    def any_invalid(self, poses) -> bool:
        """Whether some pose of ``(N, 3)`` poses is invalid; FCL checks run coarse to fine
        (every 16th pose, then every 8th, ...), so a collision anywhere is found early."""
        poses = np.atleast_2d(np.asarray(poses, dtype=float))
        if not self.in_bounds(poses).all():
            return True
        near = np.flatnonzero(self._near_obstacle(poses))
        if near.size == 0:
            return False
        seen = np.zeros(near.size, dtype=bool)
        stride = 16
        while stride >= 1:
            for k in range(0, near.size, stride):
                if not seen[k]:
                    seen[k] = True
                    if self.collides(poses[near[k]]):
                        return True
            stride //= 2
        return False

    def clearance(self, pose) -> float:
        """Distance (metres) from the footprint at ``pose`` to the nearest obstacle; 0 when
        touching. Bounds are not obstacles here."""
        if not self._objects:
            return math.inf
        self._place(pose)
        data = fcl.DistanceData()
        self._manager.distance(self._body, data, fcl.defaultDistanceCallback)
        return max(0.0, float(data.result.min_distance))
