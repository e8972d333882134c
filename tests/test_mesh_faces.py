"""Meshes' faces projected on the plane clear footprints without FCL: separated from every
projected face, a footprint is apart from the mesh whatever the heights (the world's pre-filter
``CLEAR`` and the compiled test's ``FREE``); met by one, FCL decides (never the compiled
``HIT``: a face may pass above or below). Checked against FCL itself (``World.collides``),
not against ``World.poses_valid``, which uses the pre-filter under test."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from rs_ompl.compiled.footprint import FREE, HIT, fast_flag, obstacles, pose_flag
from rs_ompl.world.bundled import resolve_scene
from rs_ompl.world.collision import CLEAR_MARGIN, World
from rs_ompl.world.model import MeshObstacle, Scene
from rs_ompl.world.prefilter import CLEAR, OUTSIDE
from rs_ompl.world.scene import load_any
from rs_ompl.world.vehicle import Vehicle

CAR = Vehicle(2.8, 0.9, 0.9, 1.9, 3.0)


def _walls() -> Scene:
    """Meshes whose faces project to segments and points: a vertical wall along x (two
    triangles in the x-z plane), a slanted wall, a needle (every vertex at one x, y); and a
    level plate (faces of positive area, clockwise from above)."""
    wall = np.array([[0, 0, -1], [4, 0, -1], [4, 0, 1], [0, 0, 1]], float)
    slanted = np.array([[-6, -5, -1], [-2, -1, -1], [-2, -1, 1], [-6, -5, 1]], float)
    needle = np.array([[3, -4, -1], [3, -4, 0], [3, -4, 1]], float)
    quad = np.array([[0, 1, 2], [0, 2, 3]], np.int64)
    plate = np.array([[5, 3, 0.5], [5, 6, 0.5], [8, 6, 0.5], [8, 3, 0.5]], float)
    meshes = (MeshObstacle(wall, quad), MeshObstacle(slanted, quad),
              MeshObstacle(needle, np.array([[0, 1, 2]], np.int64)), MeshObstacle(plate, quad))
    return Scene("walls", (-12.0, 12.0, -12.0, 12.0), CAR, (-9.0, 8.0, 0.0), (9.0, 8.0, 0.0),
                 meshes)


def _around(scene, rng, n, margin=3.0):
    """``n`` poses over the meshes' boxes grown by ``margin`` metres."""
    xy = np.concatenate([o.vertices[:, :2] for o in scene.obstacles
                         if isinstance(o, MeshObstacle)])
    lo, hi = xy.min(axis=0) - margin, xy.max(axis=0) + margin
    return np.column_stack([rng.uniform(lo[0], hi[0], n), rng.uniform(lo[1], hi[1], n),
                            rng.uniform(-math.pi, math.pi, n)])


def _meets_a_mesh_box(scene, world, pose) -> bool:
    """Whether the padded footprint meets a mesh's bounding box (shapely)."""
    footprint = shapely.Polygon(scene.vehicle.footprints(pose, world.padding)[0])
    return any(shapely.box(*o.vertices[:, :2].min(axis=0), *o.vertices[:, :2].max(axis=0))
               .intersects(footprint) for o in scene.obstacles if isinstance(o, MeshObstacle))


@pytest.mark.parametrize("which", ["garage-entrance", "walls"])
def test_poses_cleared_by_the_faces_are_free_by_fcl(which):
    scene = load_any(resolve_scene(which)) if which != "walls" else _walls()
    world = World(scene, padding=0.05)
    obs = obstacles(*world.prefilter_arrays)
    poses = _around(scene, np.random.default_rng(5), 3000)
    flags = world.flags(poses)
    inside = flags != OUTSIDE
    collides = np.array([world.collides(p) for p in poses])
    assert np.count_nonzero(collides & inside) > 100  # the poses meet the meshes
    meshes_only = all(isinstance(o, MeshObstacle) for o in scene.obstacles)
    for p, flag, hit, ok in zip(poses, flags, collides, inside, strict=True):
        compiled = (pose_flag(obs, *p, CLEAR_MARGIN, 1e-4), fast_flag(obs, *p))
        if flag == CLEAR or FREE in compiled:
            assert ok and not hit, p
        if meshes_only:
            assert HIT not in compiled, p  # only FCL says a mesh is met
    if meshes_only:  # the faces decide, not the meshes' boxes: the walls' boxes are wide
        cleared = sum(_meets_a_mesh_box(scene, world, p) for p in poses[flags == CLEAR])
        assert cleared > 100, cleared
