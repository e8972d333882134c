"""The C++ anchor of ``benchmarks/compiled_planners.py`` answers validity as the world does:
the same poses valid (polygons, boxes, a mesh, the bounds), motions checked at the world's
path step along the Reeds-Shepp length, and no motion accepted whose body collides between
the checked poses. Built here when ``g++`` and OMPL's headers are present, skipped otherwise.
"""

from __future__ import annotations

import importlib.util
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from rs_ompl.planning import path_step
from rs_ompl.rs import distance, shortest_path
from rs_ompl.rs.sampling import curve_samples
from rs_ompl.world.bundled import resolve_scene
from rs_ompl.world.collision import World
from rs_ompl.world.scene import load_any

ROOT = Path(__file__).resolve().parents[1]
RANGE = 4.5  # the benchmark's range (1.5 turning radii)


def _benchmark_module():
    name = "benchmark_compiled_planners_anchor"
    spec = importlib.util.spec_from_file_location(name, ROOT / "benchmarks" /
                                                  "compiled_planners.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def bench():
    return _benchmark_module()


@pytest.fixture(scope="module")
def anchor(bench, tmp_path_factory):
    binary, why = bench.build_anchor(None, tmp_path_factory.mktemp("anchor"))
    if binary is None:
        pytest.skip(f"C++ anchor {why}")
    return binary


def _answers(bench, anchor, scene_name, motions, tmp_path) -> np.ndarray:
    """Per motion: start valid, end valid, motion valid, segments, length, midpoint x y yaw."""
    problem, file = tmp_path / "problem.txt", tmp_path / "motions.txt"
    bench._problem_file(str(resolve_scene(scene_name)), 1, 1.0, None, problem)
    np.savetxt(file, motions, fmt="%.17g")
    done = subprocess.run([str(anchor), str(problem), str(file)], capture_output=True,
                          text=True, check=True)
    return np.loadtxt(done.stdout.splitlines(), ndmin=2)


def _motions(scene, n, seed, world=None):
    """``n`` motions from random poses to poses up to RANGE metres away (both valid in
    ``world`` when given)."""
    rng = np.random.default_rng(seed)
    xmin, xmax, ymin, ymax = scene.bounds
    rows = []
    while len(rows) < n:
        a = (rng.uniform(xmin, xmax), rng.uniform(ymin, ymax), rng.uniform(-math.pi, math.pi))
        d, heading = rng.uniform(0.0, RANGE), rng.uniform(-math.pi, math.pi)
        b = (a[0] + d * math.cos(heading), a[1] + d * math.sin(heading),
             rng.uniform(-math.pi, math.pi))
        if world is None or (world.is_valid(a) and world.is_valid(b)):
            rows.append((*a, *b))
    return np.array(rows)


@pytest.mark.parametrize("name", ["angled-bay-kerbs", "garage-entrance"])
def test_the_anchor_finds_the_same_poses_valid_as_the_world(bench, anchor, name, tmp_path):
    """Random poses over the whole bounds (inside, on kerbs and boxes, in the mesh, leaving
    the bounds): the anchor's separating-axis test says what the world (FCL) says."""
    scene = load_any(resolve_scene(name))
    world = World(scene, padding=0.05)
    motions = _motions(scene, 1500, seed=7)
    out = _answers(bench, anchor, name, motions, tmp_path)
    ours = np.concatenate([world.poses_valid(motions[:, :3]), world.poses_valid(motions[:, 3:])])
    theirs = np.concatenate([out[:, 0], out[:, 1]]) == 1
    assert 0.2 < ours.mean() < 0.9  # both answers occur
    assert np.array_equal(theirs, ours)


def test_the_anchor_checks_motions_at_the_worlds_path_step(bench, anchor, tmp_path):
    """The anchor cuts a motion into ceil(length / step) pieces, the length being the
    Reeds-Shepp distance (OMPL's SE(2) counted the positions' straight-line distance and the
    heading change instead: 11 pieces for a sideways step of 1 m, 4.75 m long); a motion it
    accepts along the curve the world would drive leaves the unpadded body free between the
    checked poses (sampled every 5 mm)."""
    scene = load_any(resolve_scene("angled-bay-kerbs"))
    world, bare = World(scene, padding=0.05), World(scene)
    r, step = scene.vehicle.turning_radius, path_step(scene.vehicle)
    motions = _motions(scene, 600, seed=11, world=world)
    out = _answers(bench, anchor, "angled-bay-kerbs", motions, tmp_path)
    length = np.array([distance(m[:3], m[3:], r) for m in motions])
    np.testing.assert_allclose(out[:, 4], length, rtol=1e-12, atol=1e-12)
    assert np.array_equal(out[:, 3], np.ceil(out[:, 4] / step))
    # where two words tie (C|C|C: L+R-L+ and R-L+R- of one length) OMPL may drive the other
    # curve; compared where the midpoints agree
    mids = np.array([shortest_path(m[:3], m[3:], r).pose_at(0.5 * d)
                     for m, d in zip(motions, length, strict=True)])
    same = np.hypot(mids[:, 0] - out[:, 5], mids[:, 1] - out[:, 6]) < 1e-9
    accepted = np.flatnonzero(same & (out[:, 2] == 1))
    assert len(accepted) > 100
    for i in accepted:
        m = motions[i]
        assert not bare.any_invalid(curve_samples(m[:3], m[3:], r, 0.005)), m


def test_longer_p_is_near_the_exact_permutation_test(bench):
    """The benchmark's one-sided Mann-Whitney p-value (normal approximation) against the exact
    permutation distribution of U over every split of the pooled lengths (ties included)."""
    import itertools

    rng = np.random.default_rng(4)
    for shift in (-1.0, 0.0, 0.5, 1.5):
        ours = list(np.round(rng.normal(10 + shift, 1, 6), 1))
        theirs = list(np.round(rng.normal(10, 1, 6), 1))
        pooled = ours + theirs

        def u(sample, rest):
            return sum((a > b) + 0.5 * (a == b) for a in sample for b in rest)

        seen = u(ours, theirs)
        splits = list(itertools.combinations(range(12), 6))
        at_least = sum(u([pooled[i] for i in s], [pooled[i] for i in range(12) if i not in s])
                       >= seen for s in splits)
        assert bench.longer_p(ours, theirs) == pytest.approx(at_least / len(splits), abs=0.02)
    assert bench.longer_p([1.0] * 4, [2.0] * 9) is None
