"""Cheap lower bounds of the weighted words' costs, from a polynomial arctangent instead of
``math.atan2`` (about 60 ns a call here, a polynomial about 5 ns): a word is solved exactly
(:mod:`rs_ompl.rs.weighted_words`) only when its bound can beat the best so far, so that most
words cost a few multiplications instead of their ``atan2`` (issue 15, "Speed").

Every bound is rigorous: :func:`fast_atan2` is within ``ATAN_ERR`` of ``math.atan2`` (its
polynomial is within 4.3e-8 of ``atan`` on ``[0, 1]``; ``tests/test_weighted_floors.py``), and
:func:`arc_floor` turns an arc angle known to ``err`` into a lower bound of the arc the exact
word computes (:func:`rs_ompl.rs.weighted_words.snap_arc`), 0 near the wrap where the exact arc
may be 0 or a full turn less.
"""

from __future__ import annotations

import math

from numba import njit

from .table3 import ANGLE_TOL, wrap_arc

TWO_PI = 2.0 * math.pi
HALF_PI = 0.5 * math.pi
# atan(a) = a P(a^2) on [0, 1], P of degree 7 fitted by least squares at Chebyshev nodes
# (max error 4.3e-8 on a grid of 2e6 points); ATAN_ERR bounds it with the argument reduction.
_P = (0.999999254666247, -0.33329552918643773, 0.19943213169650498, -0.13892591477344815,
      0.09602877308299886, -0.05539653719111563, 0.021518581102712677,
      -0.0039626278134938095)
ATAN_ERR = 1e-7
# An arc whose angle is known to ``err`` is bounded by its wrapped angle less ``err`` only
# farther than WRAP_EDGE + err from 0 and from a full turn: wrap_arc moves angles within
# ANGLE_TOL of 0 to 0, snap_arc those within 1e-12 of a full turn.
WRAP_EDGE = ANGLE_TOL + 1e-12 + 1e-13
# The wrap by whole turns rounds (by an ulp of a few pi): the floor is lowered by WRAP_SLACK.
WRAP_SLACK = 1e-12


@njit(cache=True)
def fast_atan2(y, x):
    """``math.atan2(y, x)`` to within ``ATAN_ERR`` (modulo 2 pi: -pi for pi); 0 at (0, 0)."""
    ax, ay = abs(x), abs(y)
    hi, lo = max(ax, ay), min(ax, ay)
    if hi == 0.0:
        return 0.0
    a = lo / hi
    s = a * a
    r = a * (_P[0] + s * (_P[1] + s * (_P[2] + s * (_P[3] + s * (_P[4] + s * (
        _P[5] + s * (_P[6] + s * _P[7])))))))
    if ay > ax:
        r = HALF_PI - r
    if x < 0.0:
        r = math.pi - r
    return -r if y < 0.0 else r


@njit(cache=True)
def arc_floor(a, err):
    """A lower bound of ``snap_arc(b)`` for every ``b`` within ``err`` of ``a`` (``|a|`` a few
    pi): the wrapped ``a`` less ``err`` (and ``WRAP_SLACK``), or 0 where the wrap or the snap
    may make it 0."""
    w = wrap_arc(a)
    edge = WRAP_EDGE + err
    return w - err - WRAP_SLACK if edge < w < TWO_PI - edge else 0.0
