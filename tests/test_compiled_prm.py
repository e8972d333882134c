"""The compiled PRM* (rs_ompl.compiled.prm): exact k-nearest neighbours, the roadmap search,
plans checked by the independent footprint check, determinism, termination, the refusal of a
weighted objective, and OMPL's SimpleSetup."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rs_ompl.compiled import kernel as K
from rs_ompl.compiled.index import grid_of, nearest_k
from rs_ompl.rs.geometric import distance_one

R = 3.0


def _brute_k(poses, q, k):
    d = np.array([distance_one(*p, *q, R, True) for p in poses])
    idx = np.lexsort((np.arange(len(d)), d))[:k]  # by distance, ties by the lower index
    return list(idx), d[idx]


@pytest.mark.parametrize("offset", [0.0, 1e4, 1e6])
def test_k_nearest_equals_brute_force(offset):
    """k-nearest over random trees with duplicates, near-duplicates and large coordinates:
    the same vertices in the same order (ties by index), the same distances, for k from 1
    to more than the tree has."""
    rng = np.random.default_rng(11)
    bounds = (offset - 20.0, offset + 20.0, offset - 10.0, offset + 10.0)
    n = 300
    poses = np.column_stack([rng.uniform(bounds[0], bounds[1], n),
                             rng.uniform(bounds[2], bounds[3], n),
                             rng.uniform(-math.pi, math.pi, n)])
    poses[150:170] = poses[0:20]  # exact duplicates: ties
    poses[170:180] = poses[0:10]  # triplicates
    poses[180:200] = poses[20:40] + rng.normal(0.0, 1e-9, (20, 3))
    poses[:, 2] = np.remainder(poses[:, 2] + math.pi, 2 * math.pi) - math.pi
    count = np.zeros(1, np.int64)
    for cell in (0.7, 1.5, 50.0):
        tree = K.new_tree(n + 1, grid_of(bounds, cell), 1)
        for p in poses:
            K.add_start(tree, *p)
        queries = np.vstack([poses[rng.integers(0, n, 20)],  # on vertices: distance 0, ties
                             poses[rng.integers(0, 20, 10)],  # on duplicated vertices
                             poses[rng.integers(0, n, 20)] + rng.normal(0, 0.5, (20, 3)),
                             np.column_stack([rng.uniform(bounds[0], bounds[1], 20),
                                              rng.uniform(bounds[2], bounds[3], 20),
                                              rng.uniform(-math.pi, math.pi, 20)])])
        queries[:, 2] = np.remainder(queries[:, 2] + math.pi, 2 * math.pi) - math.pi
        out, dist = np.zeros(n + 5, np.int64), np.zeros(n + 5)
        for q in queries:
            for k in (1, 2, 3, 7, 25, n + 5):
                m = nearest_k(tree.grid, tree.cell_head, tree.cell_next, tree.poses, q, R, k,
                              out, dist, tree.cand, tree.cand_lb, count)
                idx, ds = _brute_k(poses, q, k)
                assert list(out[:m]) == idx, (cell, k)
                assert np.array_equal(dist[:m], ds)
    # the bound prunes: far fewer exact solves than vertices per query
    assert count[0] < 0.5 * 3 * len(queries) * 6 * n


def test_k_nearest_ties_go_to_the_lower_index():
    """Five copies of one pose and k = 3: the three lowest indices, whatever the grid."""
    bounds = (0.0, 10.0, 0.0, 10.0)
    tree = K.new_tree(16, grid_of(bounds, 1.0), 1)
    pose = (5.0, 5.0, 0.3)
    for p in [(1.0, 1.0, 0.0), pose, (9.0, 9.0, 2.0), pose, pose, (5.0, 5.2, 0.3), pose, pose]:
        K.add_start(tree, *p)
    out, dist, count = np.zeros(8, np.int64), np.zeros(8), np.zeros(1, np.int64)
    m = nearest_k(tree.grid, tree.cell_head, tree.cell_next, tree.poses, np.array(pose), R, 3,
                  out, dist, tree.cand, tree.cand_lb, count)
    assert m == 3 and list(out[:3]) == [1, 3, 4] and not dist[:3].any()
