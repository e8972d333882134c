"""The cheap floors of weighted steering (:mod:`rs_ompl.rs.weighted_floors`): the polynomial
arctangent is within its stated error of ``math.atan2`` everywhere, and an arc floor never
exceeds the arc the exact word computes from any direction within the error."""

from __future__ import annotations

import math

import numpy as np

from rs_ompl.rs.weighted_floors import (
    ATAN_ERR,
    TWO_PI,
    WRAP_EDGE,
    WRAP_SLACK,
    arc_floor,
    fast_atan2,
)
from rs_ompl.rs.weighted_words import snap_arc


def test_fast_atan2_within_its_error_everywhere():
    """On 2e5 directions (all octants, axes, tiny and huge magnitudes) the error is under half
    ``ATAN_ERR`` (modulo 2 pi), and (0, 0) gives 0 as ``math.atan2``."""
    rng = np.random.default_rng(3)
    ang = np.concatenate([rng.uniform(-math.pi, math.pi, 200_000),
                          np.arange(-8, 9) * math.pi / 8])
    mag = np.exp(rng.uniform(math.log(1e-300), math.log(1e300), ang.size))
    worst = 0.0
    for a, m in zip(ang, mag, strict=True):
        y, x = m * math.sin(a), m * math.cos(a)
        err = abs(math.remainder(fast_atan2(y, x) - math.atan2(y, x), TWO_PI))
        worst = max(worst, err)
    assert worst <= 0.5 * ATAN_ERR
    assert fast_atan2(0.0, 0.0) == 0.0
    assert fast_atan2(0.0, -1.0) == math.pi and fast_atan2(-1.0, 0.0) == -0.5 * math.pi


def test_arc_floor_never_exceeds_the_exact_arc():
    """Angles anywhere in a few turns, and on both sides of every wrap and snap edge: each
    exact arc within ``err`` of the estimate is at least its floor; far from the edges the
    floor is the wrapped estimate less ``err`` (it is tight)."""
    assert WRAP_SLACK < 1e-9  # far inside the margin of ``beaten``
    rng = np.random.default_rng(4)
    err = 2.0 * ATAN_ERR + 1e-12
    edges = np.array([0.0, TWO_PI, -TWO_PI, 2.0 * TWO_PI])
    est = np.concatenate([rng.uniform(-3 * math.pi, 3 * math.pi, 20_000),
                          edges.repeat(500) + rng.uniform(-3 * err, 3 * err, 4 * 500)])
    # just outside the edge band, where the exact arc may still snap to 0 (a full turn less)
    band = np.array([k * 1e-13 for k in range(-5, 40)])
    est = np.concatenate([est, err + band, TWO_PI - err - band, -err - band, -TWO_PI + err + band])
    for a in est:
        low = arc_floor(a, err)
        for d in (-err, -0.5 * err, 0.0, 0.5 * err, err, -1e-13, 1e-13, err - 1e-13,
                  1e-13 - err):
            assert snap_arc(a + d) >= low, (a, d)
    assert abs(arc_floor(1.0, err) - (1.0 - err)) <= 2.0 * WRAP_SLACK  # tight
    assert abs(arc_floor(1.0 + TWO_PI, err) - (1.0 - err)) <= 2.0 * WRAP_SLACK
    assert arc_floor(0.5 * (WRAP_EDGE + err), err) == 0.0
    assert arc_floor(TWO_PI - 0.5 * (WRAP_EDGE + err), err) == 0.0
