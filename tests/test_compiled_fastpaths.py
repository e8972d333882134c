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
    PENDING,
    UNSURE,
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


def _clustered(rng, centres, n, spread):
    poses = np.vstack([np.column_stack([cx + rng.uniform(-spread, spread, n),
                                        cy + rng.uniform(-spread, spread, n),
                                        rng.uniform(-math.pi, math.pi, n)])
                       for cx, cy in centres])
    poses[n // 2:n // 2 + 5] = poses[:5]  # exact duplicates: ties
    return poses


@pytest.mark.parametrize("centres", [[(4.0, 4.0)], [(4.0, 25.0), (50.0, 6.0)], [(30.0, 15.0)]])
def test_nearest_skips_the_empty_rings_and_still_equals_brute_force(centres):
    """A tree in one or two clusters of a large grid (as one stuck in a slot): the nearest
    search starts at the ring that meets the box of occupied cells and stops at the one that
    covers it; queries everywhere (beside, inside and across the box, the far corners) get
    brute force's vertex and distance, ties in index order. The box is the occupied cells'."""
    from test_compiled import brute_neighbours, tree_of

    from rs_ompl.compiled.index import OCC_I_HI, OCC_I_LO, OCC_K_HI, OCC_K_LO, cell_xy, nearest

    rng = np.random.default_rng(5)
    bounds = (0.0, 60.0, 0.0, 30.0)
    poses = _clustered(rng, centres, 40, 2.5)
    spread = np.column_stack([rng.uniform(0.0, 60.0, 120), rng.uniform(0.0, 30.0, 120),
                              rng.uniform(-math.pi, math.pi, 120)])
    queries = np.vstack([spread, poses[:20] + rng.normal(0.0, 0.3, (20, 3)),
                         [(0.0, 0.0, 0.0), (60.0, 30.0, 3.0), (0.0, 30.0, -3.0),
                          (60.0, 0.0, 1.0)]])
    queries[:, 2] = np.remainder(queries[:, 2] + math.pi, 2 * math.pi) - math.pi
    for cell in (1.5, 4.0):
        tree = tree_of(poses, bounds, cell)
        cells = np.array([cell_xy(tree.grid, *p[:2]) for p in poses])
        assert tuple(tree.grid[[OCC_I_LO, OCC_I_HI, OCC_K_LO, OCC_K_HI]]) == (
            cells[:, 0].min(), cells[:, 0].max(), cells[:, 1].min(), cells[:, 1].max())
        count = np.zeros(1, np.int64)
        for q in queries:
            assert nearest(tree.grid, tree.cell_head, tree.cell_next, tree.poses, q, R,
                           tree.cand, tree.cand_lb, count) == brute_neighbours(poses, q)
    empty = tree_of(poses[:0], bounds, 1.5)
    assert nearest(empty.grid, empty.cell_head, empty.cell_next, empty.poses, queries[0], R,
                   empty.cand, empty.cand_lb, count) == (-1, math.inf)


def test_each_tree_keeps_its_own_occupied_box():
    """The core's grid is copied into each tree: a cleared tree starts with an empty box."""
    from rs_ompl.compiled.core import RRTstarCore, RRTstarSettings
    from rs_ompl.compiled.index import OCC_I_HI

    _, world, obs = _scene_world("parallel-parking")
    core = RRTstarCore(obs, world.scene.bounds, R, 0.05, RRTstarSettings(range=4.5))
    core.add_start(world.scene.start)
    assert core.tree.grid[OCC_I_HI] >= 0
    core.clear()
    assert core.tree.grid[OCC_I_HI] == -1


@pytest.mark.parametrize("name", ["parallel-parking", "garage-entrance"])
def test_a_motion_from_a_valid_start_skips_only_the_start(name):
    """``start_valid``: the same answers (FCL answering, garage-entrance's mesh included) on
    motions from valid poses, one pose fewer tested; a motion of one row (its start is its
    end) is still tested."""
    scene, world, obs = _scene_world(name)
    rng = np.random.default_rng(4)
    poses = _random_poses(scene, 3000, 4)
    poses = poses[world.poses_valid(poses)][:300]
    table, work, step = fcl_table(), workspace(), 0.05
    answers = set()
    for a, b in zip(poses[::2], poses[1::2], strict=True):
        b = a + rng.uniform(0.02, 0.6) * (b - a)
        b[2] = math.remainder(b[2], 2 * math.pi)
        ok = fcl_check(obs, world, a, b, step)
        assert fcl_check(obs, world, a, b, step, True) == ok
        answers.add(ok)
        seen = []
        for start_valid in (False, True):
            counter = np.zeros(1, np.int64)
            table.n[:] = 0
            seen.append((motion_check(obs, a, b, R, step, table, counter, work, start_valid),
                         int(counter[0])))
        if seen[0][0] != PENDING and seen[1][0] != PENDING:
            # an end invalid without FCL: it alone is tested, from a valid start or not
            end_fails = not world.is_valid(b) and fast_flag(obs, *b) != UNSURE
            assert seen[1] == (seen[0][0], seen[0][1] - (0 if end_fails else 1))
            if seen[0][0] == VALID:  # each of the validator's rows tested once, the end too
                assert seen[0][1] == len(curve_samples(a, b, R, step))
    assert answers == {VALID, INVALID}
    bad = next(p for p in _random_poses(scene, 4000, 9) if not world.is_valid(p)
               and fast_flag(obs, *p) != UNSURE)
    assert motion_check(obs, bad, bad, R, step, table, np.zeros(1, np.int64), work,
                        True) == INVALID


@pytest.mark.parametrize("name", ["parallel-parking", "garage-entrance"])
def test_a_motion_whose_end_fails_is_answered_by_its_end_before_the_solve(name):
    """The end first, as OMPL's validators: an invalid end is the motion's answer, one pose
    tested and no curve solved (``work`` untouched); other motions answer as before."""
    scene, world, obs = _scene_world(name)
    poses = _random_poses(scene, 4000, 12)
    valid = world.poses_valid(poses)
    table, work, step = fcl_table(), workspace(), 0.05
    starts = poses[valid][:100]
    ends = [p for p, ok in zip(poses, valid, strict=True)
            if not ok and fast_flag(obs, *p) != UNSURE][:100]
    for a, b in zip(starts, ends, strict=False):
        work.seg[:] = np.nan
        counter = np.zeros(1, np.int64)
        table.n[:] = 0
        assert motion_check(obs, a, b, R, step, table, counter, work, True) == INVALID
        assert counter[0] == 1 and np.isnan(work.seg).all()
