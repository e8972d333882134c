"""The compiled planner's shortcuts that must not change what it computes: settled voxels
(free ones remembered, read by the motion check itself), checked against the world's own
test on the motion validator's samples, cold and warm; the lateral bound of the neighbour
search, checked against the Reeds-Shepp distance where it is tight."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_compiled import fcl_check

from rs_ompl.compiled.footprint import (
    FREE,
    GBINS,
    GINV,
    GNX,
    GNY,
    GX,
    GY,
    HIT,
    INVALID,
    MIXED,
    OUTSIDE,
    VALID,
    VOXEL_FREE,
    fast_flag,
    fcl_table,
    motion_check,
    obstacles,
    voxel_index,
    workspace,
)
from rs_ompl.compiled.index import beyond_reach, lateral_reach, planar
from rs_ompl.rs.geometric import distance_one
from rs_ompl.rs.sampling import curve_samples
from rs_ompl.world.bundled import resolve_scene
from rs_ompl.world.collision import World
from rs_ompl.world.scene import load_any

R = 3.0


def _scene_world(name, padding=0.05):
    scene = load_any(resolve_scene(name))
    world = World(scene, padding=padding)
    return scene, world, obstacles(*world.prefilter_arrays)


def _voxel(obs, pose):
    g = obs.grid
    return voxel_index(pose[0], pose[1], pose[2], g[GX], g[GY], g[GINV], int(g[GNX]),
                       int(g[GNY]), int(g[GBINS]))


def _random_poses(scene, n, seed):
    rng = np.random.default_rng(seed)
    xmin, xmax, ymin, ymax = scene.bounds
    return np.column_stack([rng.uniform(xmin, xmax, n), rng.uniform(ymin, ymax, n),
                            rng.uniform(-math.pi, math.pi, n)])


def test_free_voxels_are_remembered():
    """A voxel found free keeps its own code (FREE is 0, the code of a voxel not visited),
    and answers FREE from then on (poses of mixed voxels are tested one by one)."""
    scene, world, obs = _scene_world("parallel-parking")
    free = [p for p in _random_poses(scene, 400, 1) if fast_flag(obs, *p) == FREE
            and obs.voxels[_voxel(obs, p)] != MIXED]
    assert len(free) > 20
    for p in free:
        assert obs.voxels[_voxel(obs, p)] == VOXEL_FREE
        assert fast_flag(obs, *p) == FREE


def test_voxel_index_matches_the_grid():
    """The voxel of a pose: its cell and heading bin; -1 outside the grid."""
    _, _, obs = _scene_world("parallel-parking")
    g = obs.grid
    nx, bins = int(g[GNX]), int(g[GBINS])
    x, y = g[GX] + 2.5 / g[GINV], g[GY] + 3.5 / g[GINV]
    assert _voxel(obs, (x, y, -math.pi + 1e-9)) == (3 * nx + 2) * bins
    assert _voxel(obs, (x, y, math.pi)) == (3 * nx + 2) * bins + bins - 1
    assert _voxel(obs, (g[GX] - 1e-6, y, 0.0)) == -1
    assert _voxel(obs, (x, g[GY] + int(g[GNY]) / g[GINV] + 1e-6, 0.0)) == -1


@pytest.mark.parametrize("name", ["garage-pillars", "garage-entrance"])
def test_motion_checks_on_settled_voxels_equal_the_world(name):
    """Motions checked twice (voxels cold, then settled by the first pass: the check reads
    them itself) give the world's answer on the motion validator's samples both times; the
    second pass meets settled free, hit and outside voxels."""
    scene, world, obs = _scene_world(name)
    rng = np.random.default_rng(11)
    poses = _random_poses(scene, 6000, 11)
    poses = poses[world.poses_valid(poses)][:400]
    step, pairs, want = 0.05, [], []
    for a, b in zip(poses[::2], poses[1::2], strict=True):
        b = a + rng.uniform(0.05, 0.5) * (b - a)
        b[2] = math.remainder(b[2], 2 * math.pi)
        pairs.append((a, b))
        want.append(VALID if not world.any_invalid(curve_samples(a, b, R, step)) else INVALID)
    for _ in range(2):
        assert [fcl_check(obs, world, a, b, step) for a, b in pairs] == want
    assert 10 < want.count(VALID) < len(want) - 10
    codes = set(np.unique(obs.voxels).tolist())
    assert {VOXEL_FREE, HIT} <= codes


@pytest.mark.parametrize("code", [HIT, OUTSIDE])
def test_a_motion_within_settled_invalid_voxels_is_invalid(code):
    """Short motions whose every pose lies in one voxel settled HIT (deep in an obstacle) or
    OUTSIDE: invalid, read from the voxel (the motions of the planner never lie wholly in
    such voxels: crossing into them they meet mixed ones first)."""
    scene, world, obs = _scene_world("garage-pillars")
    table, work = fcl_table(), workspace()
    counter = np.zeros(1, np.int64)
    poses = _random_poses(scene, 4000, 2)
    found = 0
    for a in poses:
        fast_flag(obs, *a)
        b = a + np.array([1e-3, 0.0, 0.0])
        if obs.voxels[_voxel(obs, a)] == code and _voxel(obs, a) == _voxel(obs, b):
            assert motion_check(obs, a, b, R, 0.05, table, counter, work) == INVALID
            assert not world.is_valid(a)
            found += 1
    assert found > 10


def _arc_pairs(rng, n, offset):
    """Pairs joined by one arc of at most a quarter turn, in either gear: the lateral bound
    is tight on them (the offset from the start's heading line is ``r (1 - cos(L / r))``)."""
    a = np.column_stack([offset + rng.uniform(-5, 5, n), offset + rng.uniform(-5, 5, n),
                         rng.uniform(-math.pi, math.pi, n)])
    length = rng.uniform(1e-6, 0.5 * math.pi * R, n)
    turn = length / R * rng.choice([-1.0, 1.0], n)
    gear = rng.choice([-1.0, 1.0], n)
    x = gear * R * np.sin(np.abs(turn))
    y = np.sign(turn) * R * (1.0 - np.cos(turn))
    c, s = np.cos(a[:, 2]), np.sin(a[:, 2])
    b = np.column_stack([a[:, 0] + c * x - s * y, a[:, 1] + s * x + c * y,
                         np.remainder(a[:, 2] + gear * turn + math.pi, 2 * math.pi) - math.pi])
    return a, b


@pytest.mark.parametrize("offset", [0.0, 1e4, 1e6])
def test_the_lateral_bound_never_exceeds_the_distance(offset):
    """No pose is beyond the lateral reach of its own Reeds-Shepp distance from another (so
    no neighbour is skipped), on random pairs and on pairs one arc apart, where the bound is
    tight and only the slack keeps rounding from crossing it."""
    rng = np.random.default_rng(int(offset) % 97)
    a, b = _arc_pairs(rng, 3000, offset)
    for scale in (0.05, 0.5, 3.0, 20.0):
        p = np.column_stack([offset + rng.uniform(-5, 5, 1000), offset + rng.uniform(-5, 5, 1000),
                             rng.uniform(-math.pi, math.pi, 1000)])
        q = p + np.column_stack([rng.normal(0, scale, (1000, 2)), np.zeros(1000)])
        q[:, 2] = np.where(rng.random(1000) < 0.5, rng.uniform(-math.pi, math.pi, 1000),
                           np.remainder(p[:, 2] + rng.normal(0, 0.05, 1000) + math.pi,
                                        2 * math.pi) - math.pi)
        a, b = np.vstack([a, p]), np.vstack([b, q])
    tight = 0
    for u, w in zip(a, b, strict=True):
        d = distance_one(*u, *w, R, True)
        for x, y in ((u, w), (w, u)):
            # a margin of at least 1e-13 of the length: the slack (1e-12) keeps rounding of the
            # offsets and of the solver's length from crossing the bound
            reach = lateral_reach(d * (1.0 - 1e-13), R)
            assert not beyond_reach(x, math.cos(x[2]), math.sin(x[2]), y, reach, R)
        tight += beyond_reach(u, math.cos(u[2]), math.sin(u[2]), w,
                              lateral_reach(0.999 * d, R), R)
    assert tight > 2000  # the arcs: the bound is tight there


def test_the_lateral_bound_uses_both_heading_lines():
    """A pose straight ahead of another but turned across: its own heading line passes far
    from the other pose (and every pose is within reach of a long enough length)."""
    q, b = np.array([0.0, 0.0, 0.0]), np.array([2.0, 0.0, 0.5 * math.pi])
    assert beyond_reach(q, 1.0, 0.0, b, lateral_reach(1.9, R), R)
    assert not beyond_reach(q, 1.0, 0.0, b, lateral_reach(2.1 * R, R), R)
    assert lateral_reach(math.inf, R) == math.inf
    assert lateral_reach(0.5 * math.pi * R, R) == pytest.approx(R)
    assert lateral_reach(R * (0.5 * math.pi + 2.0), R) == pytest.approx(3.0 * R)


def test_planar_is_hypot_within_rounding():
    """The neighbour search's planar distance: libm's hypot within 1e-15 relative (the bounds'
    slack is 1e-12) on offsets from 1e-100 to 1e100, and hypot itself where squares overflow."""
    rng = np.random.default_rng(4)
    for dx, dy in 10.0 ** rng.uniform(-100, 100, (2000, 2)) * rng.choice([-1, 1], (2000, 2)):
        assert planar(dx, dy) == pytest.approx(math.hypot(dx, dy), rel=1e-15)
    assert planar(1e200, -1e200) == math.hypot(1e200, 1e200)
    assert planar(0.0, 0.0) == 0.0
