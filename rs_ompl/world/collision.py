"""FCL collision checking and clearance of the vehicle footprint among a scene's obstacles."""

from __future__ import annotations

import math
import threading
import time
import weakref
from dataclasses import dataclass

import fcl
import numpy as np

from .polygon import simplify_outward, triangulate
from .prefilter import CLEAR, NEAR, OUTSIDE, Pieces, flags_kernel, make_pieces
from .scene import BoxObstacle, MeshObstacle, PolygonObstacle, Scene

# The world is planar: boxes are prisms z in [-1, 1], polygons flat triangles at z = 0 (meshes
# keep their own z), and the vehicle box is tall enough to meet any of them wherever they
# overlap in the plane.
_PRISM_HALF_HEIGHT = 1.0
_VEHICLE_HEIGHT = 1e4
# The compiled pre-filter (:mod:`.prefilter`) clears a footprint only when an axis separates
# it from every convex piece of every obstacle by more than this (metres); whatever it cannot
# clear goes to FCL. FCL's box tests reported contact for separations below ~1e-14 m (measured
# by bisection on its own collide), and our projections are rounded by ~1e-16 of the scene's
# coordinates (at most EXTENT_LIMIT = 1e6 m): 1e-6 m covers both and costs nothing measurable
# (an extra FCL call only for footprints within a micrometre of an obstacle).
CLEAR_MARGIN = 1e-6


# Polygons of more vertices than this are simplified outward before they are triangulated
# (:func:`rs_ompl.world.polygon.simplify_outward`, by SIMPLIFY_TOLERANCE metres: the collision
# outline grows by at most 2.5 times that, never shrinks). A 10^5-vertex outline then costs what
# a few thousand do; earcut's time grows faster than linearly in the vertices.
SIMPLIFY_ABOVE = 2000
SIMPLIFY_TOLERANCE = 0.002


def collision_outline(vertices: np.ndarray) -> np.ndarray:
    """The outline a polygon obstacle is checked with: itself, or simplified outward when it
    has more than SIMPLIFY_ABOVE vertices."""
    if len(vertices) <= SIMPLIFY_ABOVE:
        return vertices
    return simplify_outward(vertices, SIMPLIFY_TOLERANCE)


def polygon_triangles(obstacles) -> np.ndarray:
    """The counter-clockwise triangles ``(T, 3, 2)`` of every polygon obstacle's
    :func:`collision_outline` (earcut; triangles as they are), in the order of
    ``obstacles``."""
    polygons = [o.vertices for o in obstacles if isinstance(o, PolygonObstacle)]
    tris = [_small_triangles(np.array(group)) for group in
            ([v for v in polygons if len(v) == k] for k in (3, 4)) if group]
    tris += [triangulate(collision_outline(v)) for v in polygons if len(v) > 4]
    return np.concatenate(tris) if tris else np.zeros((0, 3, 2))


def _small_triangles(polys: np.ndarray) -> np.ndarray:
    """Triangles ``(n, 3, 2)`` or quadrilaterals ``(n, 4, 2)`` as counter-clockwise
    triangles: a convex quadrilateral split along a diagonal without earcut (an occupancy
    grid has 10^5 rectangles), a concave one by earcut."""
    if polys.shape[1] == 3:
        tris = polys.copy()
    else:
        edge = np.roll(polys, -1, axis=1) - polys
        turn = edge[:, :, 0] * np.roll(edge, -1, axis=1)[:, :, 1] \
            - edge[:, :, 1] * np.roll(edge, -1, axis=1)[:, :, 0]
        convex = (turn > 0).all(axis=1) | (turn < 0).all(axis=1)
        q = polys[convex]
        tris = np.concatenate([q[:, [0, 1, 2]], q[:, [0, 2, 3]],
                               *[triangulate(v) for v in polys[~convex]]])
    a, b, c = tris[:, 0], tris[:, 1], tris[:, 2]
    cw = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]) < 0
    tris[cw] = tris[cw][:, ::-1]
    return tris


def _triangle_model(triangles: np.ndarray) -> fcl.BVHModel:
    """One FCL surface model of flat triangles at z = 0. Against the vehicle's solid box,
    which spans z in +-_VEHICLE_HEIGHT / 2, a triangle collides exactly when it meets the
    footprint in the plane: the solid prisms over the triangles (one FCL object each, 10^5
    objects for a large polygon) answered the same, 30x slower to build."""
    t = len(triangles)
    verts = np.zeros((3 * t, 3))
    verts[:, :2] = triangles.reshape(-1, 2)
    model = fcl.BVHModel()
    model.beginModel(t, 3 * t)
    model.addSubModel(verts, np.arange(3 * t, dtype=np.int64).reshape(t, 3))
    model.endModel()
    return model


def obstacle_geometries(obstacles, triangles=None) -> list[tuple[object, fcl.Transform]]:
    """FCL geometries (with their transforms) of a scene's obstacles: the polygons' triangles
    (``triangles``, :func:`polygon_triangles` when None) in one BVH model, a box per box
    obstacle, a BVH surface model per mesh."""
    triangles = polygon_triangles(obstacles) if triangles is None else triangles
    out = [(_triangle_model(triangles), fcl.Transform())] if len(triangles) else []
    for obstacle in obstacles:
        if isinstance(obstacle, BoxObstacle):
            q = np.array([math.cos(obstacle.yaw / 2), 0.0, 0.0, math.sin(obstacle.yaw / 2)])
            box = fcl.Box(obstacle.size[0], obstacle.size[1], 2 * _PRISM_HALF_HEIGHT)
            out.append((box, fcl.Transform(q, np.array([*obstacle.center, 0.0]))))
        elif isinstance(obstacle, MeshObstacle):
            model = fcl.BVHModel()
            model.beginModel(len(obstacle.faces), len(obstacle.vertices))
            model.addSubModel(obstacle.vertices, obstacle.faces)
            model.endModel()
            out.append((model, fcl.Transform()))
        elif not isinstance(obstacle, PolygonObstacle):
            raise TypeError(f"unknown obstacle type {type(obstacle).__name__}")
    return out


@dataclass(frozen=True)
class SceneGeometry:
    """What a :class:`World` needs of its scene's obstacles, whatever its padding: the FCL
    objects and their broad-phase manager, the pre-filter's tables, and the build time
    (seconds)."""

    objects: list
    manager: object
    pieces: Pieces
    triangles: int
    seconds: float


_GEOMETRY: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
_GEOMETRY_LOCK = threading.Lock()


def scene_geometry(scene: Scene) -> SceneGeometry:
    """The :class:`SceneGeometry` of ``scene``, built once per scene object (planning makes
    worlds of several paddings of one scene: a large map is triangulated and put in FCL
    once)."""
    with _GEOMETRY_LOCK:
        found = _GEOMETRY.get(scene)
        if found is None:
            found = _GEOMETRY[scene] = _build_geometry(scene)
        return found


def _build_geometry(scene: Scene) -> SceneGeometry:
    t0 = time.perf_counter()
    triangles = polygon_triangles(scene.obstacles)
    objects = [fcl.CollisionObject(g, tf)
               for g, tf in obstacle_geometries(scene.obstacles, triangles)]
    manager = fcl.DynamicAABBTreeCollisionManager()
    if objects:
        manager.registerObjects(objects)
    manager.setup()
    boxes = [o.outline() for o in scene.obstacles if isinstance(o, BoxObstacle)]
    faces = [o.vertices[o.faces][:, :, :2] for o in scene.obstacles
             if isinstance(o, MeshObstacle)]
    pieces = make_pieces(triangles, np.array(boxes).reshape(-1, 4, 2),
                         np.concatenate(faces) if faces else np.zeros((0, 3, 2)),
                         scene.bounds, cell=scene.vehicle.length)
    return SceneGeometry(objects, manager, pieces, len(triangles), time.perf_counter() - t0)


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
        geometry = scene_geometry(scene)
        self._objects, self._manager = geometry.objects, geometry.manager
        self._pieces = geometry.pieces
        v = self.vehicle
        p = self.padding
        self._body = fcl.CollisionObject(
            fcl.Box(v.length + 2 * p, v.width + 2 * p, _VEHICLE_HEIGHT), fcl.Transform())
        self._body_dims = np.array([v.wheelbase + v.front_overhang + p, v.rear_overhang + p,
                                    0.5 * v.width + p])
        self._bounds = np.array(scene.bounds, dtype=float)
        self.checks = 0

    def _place(self, pose) -> None:
        x, y, yaw = pose
        off = self.vehicle.centre_offset
        q = np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])
        self._body.setTransform(fcl.Transform(
            q, np.array([x + off * math.cos(yaw), y + off * math.sin(yaw), 0.0])))

    def flags(self, poses) -> np.ndarray:
        """The compiled pre-filter on ``(N, 3)`` poses: per pose ``CLEAR`` (inside the bounds
        and separated from every obstacle by more than ``CLEAR_MARGIN``: valid), ``OUTSIDE``
        (the footprint leaves the bounds: invalid) or ``NEAR`` (FCL decides)."""
        poses = np.ascontiguousarray(np.atleast_2d(np.asarray(poses, dtype=float)))
        if poses.ndim != 2 or poses.shape[1] != 3:
            raise ValueError(f"poses must have shape (N, 3), got {poses.shape}")
        return flags_kernel(poses, self._body_dims, self._bounds, *self._pieces.tables(),
                            CLEAR_MARGIN)

    @property
    def prefilter_arrays(self) -> tuple:
        """The pre-filter's inputs, for compiled callers of
        :func:`rs_ompl.world.prefilter.separated`: ``body`` ``(front, rear, half width)`` of the
        padded footprint from the rear axle, ``bounds`` ``(xmin, xmax, ymin, ymax)``, and the
        convex pieces ``verts (M, 4, 2)``, ``normals (M, 4, 2)``, ``counts (M,)``, ``boxes (M,
        4)`` and ``mesh_from``, the first piece that is a mesh's face projected on the plane
        (:class:`rs_ompl.world.prefilter.Pieces`)."""
        p = self._pieces
        return (self._body_dims, self._bounds, p.verts, p.normals, p.counts, p.boxes, p.mesh_from)

    def in_bounds(self, poses) -> np.ndarray:
        """Whether each footprint of ``(N, 3)`` poses lies inside the bounds."""
        return self.flags(poses) != OUTSIDE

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
        flags = self.flags(poses)
        ok = flags == CLEAR
        for i in np.flatnonzero(flags == NEAR):
            ok[i] = not self.collides(poses[i])
        return ok

    def is_valid(self, pose) -> bool:
        """Validity of one pose."""
        return bool(self.poses_valid(np.asarray([pose], dtype=float))[0])

    def first_invalid(self, poses) -> int:
        """Index of the first invalid pose of ``(N, 3)`` poses, or -1; stops at the first."""
        poses = np.atleast_2d(np.asarray(poses, dtype=float))
        flags = self.flags(poses)
        for i in np.flatnonzero(flags):
            if flags[i] == OUTSIDE or self.collides(poses[i]):
                return int(i)
        return -1

    def any_invalid(self, poses) -> bool:
        """Whether some pose of ``(N, 3)`` poses is invalid; FCL checks run coarse to fine
        (every 16th pose the pre-filter could not clear, then every 8th, ...), so a collision
        anywhere is found early."""
        poses = np.atleast_2d(np.asarray(poses, dtype=float))
        flags = self.flags(poses)
        if (flags == OUTSIDE).any():
            return True
        near = np.flatnonzero(flags)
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

    def bounds_clearance(self, poses) -> np.ndarray:
        """Per pose of ``(N, 3)`` poses, the least distance (metres) of the footprint to the
        edges of the bounds (a rectangle in an axis-aligned box is closest at a corner);
        negative when it leaves them."""
        corners = self.vehicle.footprints(poses, self.padding)
        (xmin, xmax, ymin, ymax), x, y = self._bounds, corners[..., 0], corners[..., 1]
        return np.minimum(np.minimum(x - xmin, xmax - x), np.minimum(y - ymin, ymax - y)
                          ).min(axis=1)

    def min_clearance(self, poses, bounds: bool = False) -> tuple[float, int]:
        """The least :meth:`clearance` over ``(N, 3)`` poses (metres, FCL's distance query
        at every pose) and the index of the pose where it occurs; with ``bounds``, the
        distance to the edges of the bounds (:meth:`bounds_clearance`, 0 at the least) counts
        too. ``(inf, -1)`` with nothing to measure."""
        poses = np.atleast_2d(np.asarray(poses, dtype=float))
        best, where = math.inf, -1
        if bounds and len(poses):
            edge = np.maximum(self.bounds_clearance(poses), 0.0)
            where = int(np.argmin(edge))
            best = float(edge[where])
        if not self._objects:
            return best, where
        for i, pose in enumerate(poses):
            d = self.clearance(pose)
            if d < best:
                best, where = d, i
        return best, where
        for i, pose in enumerate(poses):
            d = self.clearance(pose)
            if d < best:
                best, where = d, i
        return best, where
