"""Vehicle footprint, FCL world validity and clearance, checked against independent geometry."""

import math
from pathlib import Path

import numpy as np
import pytest

from rs_ompl.world import BoxObstacle, PolygonObstacle, Scene, Vehicle, World, load_scene

CAR = Vehicle(2.8, 0.96, 0.929, 1.942, 3.0)
SCENES = Path(__file__).resolve().parent.parent / "scenes"


def _scene(obstacles, bounds=(-20.0, 20.0, -20.0, 20.0)):
    return Scene("t", bounds, CAR, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), tuple(obstacles))


# --- an independent reference: polygon overlap by edge crossings and containment ----------


def _cross(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _edges_cross(p, q):
    for i in range(len(p)):
        a, b = p[i], p[(i + 1) % len(p)]
        for j in range(len(q)):
            c, d = q[j], q[(j + 1) % len(q)]
            if (_cross(a, b, c) * _cross(a, b, d) < 0) and (_cross(c, d, a) * _cross(c, d, b) < 0):
                return True
    return False


def _inside(point, poly):
    x, y = point
    inside = False
    for i in range(len(poly)):
        (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % len(poly)]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


def _overlap(p, q):
    return _edges_cross(p, q) or _inside(p[0], q) or _inside(q[0], p)


def test_footprint_corners():
    corners = CAR.footprints([(1.0, 2.0, math.pi / 2)])[0]
    expected = [(1.971, 1.071), (1.971, 5.76), (0.029, 5.76), (0.029, 1.071)]
    assert corners == pytest.approx(np.array(expected), abs=1e-9)
    assert CAR.length == pytest.approx(4.689)


def test_turning_radius_from_max_steer():
    v = Vehicle.from_max_steer(2.8, 0.96, 0.929, 1.942, 0.75)
    assert v.turning_radius == pytest.approx(2.8 / math.tan(0.75))
    with pytest.raises(ValueError, match="max_steer"):
        Vehicle.from_max_steer(2.8, 0.96, 0.929, 1.942, 2.0)
    with pytest.raises(ValueError, match="width"):
        Vehicle(2.8, 0.96, 0.929, -1.0, 3.0)


def test_concave_polygon_against_independent_reference():
    # A U shape: poses in its notch are free although the convex hull would cover them.
    u = np.array([[0, 0], [10, 0], [10, 8], [7, 8], [7, 3], [3, 3], [3, 8], [0, 8]], float)
    box = BoxObstacle((-6.0, 6.0), (3.0, 2.0), 0.4)
    world = World(_scene([PolygonObstacle(u), box]))
    rng = np.random.default_rng(4)
    poses = np.column_stack([rng.uniform(-10, 14, 3000), rng.uniform(-6, 14, 3000),
                             rng.uniform(-math.pi, math.pi, 3000)])
    ours = world.poses_valid(poses)
    outlines = [u, box.outline()]
    ref = np.array([not any(_overlap(CAR.footprints([p])[0], o) for o in outlines)
                    for p in poses])
    assert (ours == ref).mean() == 1.0
    assert ours.sum() > 500 and (~ours).sum() > 500
    notch = (5.0 - CAR.centre_offset, 5.5, 0.0)  # rear axle so the body centre is at (5, 5.5)
    assert not world.is_valid(notch)  # car is 4.7 m long, the notch 4 m wide
    assert world.is_valid((5.0, 6.0 - CAR.centre_offset, math.pi / 2))


def test_footprint_inside_a_large_obstacle_collides():
    big = PolygonObstacle(np.array([[-10, -10], [10, -10], [10, 10], [-10, 10]], float))
    assert not World(_scene([big])).is_valid((0.0, 0.0, 0.3))


def test_bounds_are_part_of_validity():
    world = World(_scene([], bounds=(-5.0, 5.0, -5.0, 5.0)))
    assert world.is_valid((0.0, 0.0, 0.0))
    assert not world.is_valid((2.0, 0.0, 0.0))  # front overhang leaves the bounds
    assert world.poses_valid(np.array([[0, 0, 0], [0, 4.5, 0]], float)).tolist() == [True, False]


def test_clearance_matches_geometry():
    box = BoxObstacle((10.0, 0.0), (2.0, 2.0), 0.0)
    world = World(_scene([box]))
    # Car at the origin heading +x: its front is at x = 3.76, the box starts at x = 9.
    assert world.clearance((0.0, 0.0, 0.0)) == pytest.approx(9.0 - 3.76, abs=1e-6)
    assert world.clearance((6.0, 0.0, 0.0)) == 0.0


def test_mesh_obstacle_from_scene():
    scene = load_scene(SCENES / "garage-entrance.json")
    world = World(scene)
    pillar = [o for o in scene.obstacles if type(o).__name__ == "MeshObstacle"][0]
    cx, cy = pillar.vertices[:, :2].mean(axis=0)
    assert not world.is_valid((cx - 1.0, cy, 0.0))
    assert world.is_valid((cx - 6.0, cy - 2.0, 0.0))


def test_any_invalid_agrees_with_first_invalid():
    u = np.array([[0, 0], [10, 0], [10, 8], [7, 8], [7, 3], [3, 3], [3, 8], [0, 8]], float)
    world = World(_scene([PolygonObstacle(u)]))
    rng = np.random.default_rng(9)
    for _ in range(200):
        a = np.array([rng.uniform(-10, 14), rng.uniform(-6, 14), rng.uniform(-3, 3)])
        poses = a + np.cumsum(rng.normal(0, 0.3, (int(rng.integers(1, 80)), 3)), axis=0)
        assert world.any_invalid(poses) == (world.first_invalid(poses) >= 0)
