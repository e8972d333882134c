"""Metric properties of the Reeds-Shepp distance, by property-based tests."""

import math

from hypothesis import given, settings
from hypothesis import strategies as st

import rs_ompl

coord = st.floats(-20, 20, allow_nan=False)
yaw = st.floats(-10, 10, allow_nan=False)
pose = st.tuples(coord, coord, yaw)
radius = st.floats(0.2, 5.0)
SETTINGS = settings(max_examples=300, deadline=None, derandomize=True)


def _close(a, b, tol=1e-9):
    return abs(a - b) <= tol * max(1.0, abs(a), abs(b))


@SETTINGS
@given(pose, pose, radius)
def test_symmetry(a, b, r):
    assert _close(rs_ompl.distance(a, b, r), rs_ompl.distance(b, a, r))


@SETTINGS
@given(pose, pose, st.floats(-50, 50), st.floats(-50, 50), st.floats(-7, 7))
def test_rigid_motion_invariance(a, b, tx, ty, rot):
    def move(p):
        c, s = math.cos(rot), math.sin(rot)
        return (c * p[0] - s * p[1] + tx, s * p[0] + c * p[1] + ty, p[2] + rot)

    assert _close(rs_ompl.distance(a, b), rs_ompl.distance(move(a), move(b)), 1e-8)


@SETTINGS
@given(pose, pose, radius, st.floats(0.1, 10.0))
def test_radius_scaling(a, b, r, k):
    scaled = rs_ompl.distance((a[0] * k, a[1] * k, a[2]), (b[0] * k, b[1] * k, b[2]), r * k)
    assert _close(scaled, k * rs_ompl.distance(a, b, r))


@SETTINGS
@given(pose, pose, pose, radius)
def test_triangle_inequality(a, b, c, r):
    ab = rs_ompl.distance(a, b, r)
    bc = rs_ompl.distance(b, c, r)
    ac = rs_ompl.distance(a, c, r)
    assert ac <= ab + bc + 1e-9 * max(1.0, ac)


@SETTINGS
@given(pose, pose)
def test_yaw_periodicity(a, b):
    turned = (b[0], b[1], b[2] + 6 * math.pi)
    assert _close(rs_ompl.distance(a, b), rs_ompl.distance(a, turned), 1e-8)
