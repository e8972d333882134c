"""The geometric solver of Section IV (Wang, Chen, Soueres), compiled with numba.

Step 1 maps the goal into Q1- (:func:`rs_ompl.rs.symmetry.reduce_to_q1`, Table II). Step 2
evaluates only the Table III types whose interval of validity contains theta, grouped by the
three cases of Section IV, and keeps the shortest feasible one. Step 3 maps the word back
(Table II again, in :mod:`rs_ompl.rs.solver`).

Everything here works at unit turning radius with the start at the origin, heading 0. Each
type's closed form is derived in ``docs/solver.md`` from the centres of the turning circles:
the left circle of a pose ``(x, y, h)`` is centred at ``(x - sin h, y + cos h)``, the right one
at ``(x + sin h, y - cos h)``; consecutive arcs of a path touch, so their centres are 2 apart,
and a straight piece is a common tangent.

Table III in our steering notation (the paper's backward letters swapped):

    id  paper word            ours                     case           theta interval
    1   L+ S+ R+              L+ S+ R+                 beta = pi/2    [-pi/2, 0]
    2   R+ S+ R+              R+ S+ R+                 beta = pi/2    [-pi, 0]
    3   L+ S+ R+pi/2 R-       L+ S+ R+pi/2 L-          beta = pi/2    [-pi, 0]
    4   R+ S+ R+pi/2 R-       R+ S+ R+pi/2 L-          beta = pi/2    [-pi, -pi/2]
    5   L- L+pi/2 S+ R+pi/2 R-  R- L+pi/2 S+ R+pi/2 L-  beta = pi/2    [-2 arccot 2, 0]
    6   L+ R+b R-             L+ R+b L-                beta in (0,pi/2) [-pi, 0]
    7   L+ R+b R-b L-         L+ R+b L-b R-            beta in (0,pi/2) [-2pi/3, 0]
    8   L- L+b R+b R-         R- L+b R+b L-            beta in (0,pi/2) [-pi/3, 0]
    9   R+ R- R+              R+ L- R+                 kappa = 0      [-pi, 0]
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .angles import wrap_angle
from .domain import MAX_ABS_COORD, MAX_ABS_YAW, MAX_RADIUS, MAX_REACH, MIN_RADIUS
from .symmetry import reduce_to_q1
from .table3 import (
    CASES,
    DIR_ULP,
    HALF_PI,
    INF,
    INTERVAL_HI,
    INTERVAL_LO,
    PAPER_WORDS,
    PATTERNS,
    TYPE_ORDER,
    candidate,
    wrap_arc,
)

# Re-exported: the type table is read through this module by the solver's callers.
__all__ = ["CASES", "PAPER_WORDS", "PATTERNS", "candidate", "wrap_arc"]


@njit(cache=True)
def centre_vectors(x, y, hs, hc):
    """Vectors between the start's and the goal's turning-circle centres, without cancellation.

    The goal ``(x, y, phi)`` has ``hs, hc = sin(phi / 2), cos(phi / 2)``; its circles are centred
    at ``(x -+ sin phi, y +- cos phi)``, the start's at ``(0, +-1)``. Writing ``1 - cos phi`` as
    ``2 hs^2`` keeps every component as accurate as the goal itself, so goals a hair from the
    start keep their direction (``y + cos phi - 1`` would round to a multiple of 1e-16).
    Returns ``(d2, dy, dx)`` of ll, ``(d2, dy, dx, q)`` of rl and lr, ``(d2, dy, dx)`` of rr
    (first letter: start circle, second: goal circle), ``q = d2 - 4``: each type takes the
    direction ``h = atan2(dy, dx)`` of its vector only once it has passed its early exits (an
    atan2 per evaluated type, not four per query); and the rounding of the components
    of ll and rr, and of rl and lr (see ``DIR_ULP``). ``d2`` of rl and lr is formed from its
    own components, not as ``q + 4`` (which loses it where the circles almost coincide).
    """
    sp = 2.0 * hs * hc
    vers = 2.0 * hs * hs  # 1 - cos phi
    cover = 2.0 * hc * hc  # 1 + cos phi
    llx, lly = x - sp, y - vers
    rrx, rry = x + sp, y + vers
    rly, lry = y + cover, y - cover  # ll + (0, 2), rr - (0, 2)
    q_rl = llx * llx + lly * (lly + 4.0)  # |ll + (0, 2)|^2 - 4
    q_lr = rrx * rrx + rry * (rry - 4.0)  # |rr - (0, 2)|^2 - 4
    return (llx * llx + lly * lly, lly, llx,
            llx * llx + rly * rly, rly, llx, q_rl,
            rrx * rrx + lry * lry, lry, rrx, q_lr,
            rrx * rrx + rry * rry, rry, rrx,
            DIR_ULP * (abs(x) + abs(y) + abs(sp) + vers),
            DIR_ULP * (abs(x) + abs(y) + abs(sp) + 2.0))


@njit(cache=True)
def lemma8_exit(k, cand):
    """Whether a beta = pi/2 candidate is optimal by Lemma 8: its free arcs (the first and the
    last; the others are pi/2 by construction) are within the sufficient family's pi/2."""
    if k > 5 or cand[0] == INF:
        return False
    last = cand[3] if k <= 2 else (cand[4] if k <= 4 else cand[5])
    return cand[1] <= HALF_PI and last <= HALF_PI


# One explicit signature: ``solve`` and ``distance_one`` share this one compilation (with
# ``lemma8`` left to its default numba would compile the largest function twice; cold, that
# was half of the first run's compile time, docs/reports/2026-12-17-cold-start.md).
@njit("Tuple((int64, float64, float64, float64, float64, float64, float64, int64))"
      "(float64, float64, float64, float64, float64, boolean)", cache=True)
def solve_q1(x, y, phi, hs, hc, lemma8):
    """Step 2: the shortest Table III type valid for ``phi`` that reaches ``(x, y, phi)`` in Q1-.

    ``hs``, ``hc``: sine and cosine of ``phi / 2``; ``lemma8``: stop at a beta = pi/2 type that
    Lemma 8 proves optimal (see ``TYPE_ORDER``). Returns ``(type, length, l0..l4, evaluated)``;
    lengths at unit radius.
    """
    v = centre_vectors(x, y, hs, hc)
    best_k = 0
    best = (INF, 0.0, 0.0, 0.0, 0.0, 0.0)
    evaluated = 0
    for k in TYPE_ORDER:
        if phi < INTERVAL_LO[k] or phi > INTERVAL_HI[k]:
            continue
        evaluated += 1
        cand = candidate(k, v, phi, best[0])
        if cand[0] < best[0]:
            best = cand
            best_k = k
            if lemma8 and lemma8_exit(k, cand):
                break
    return best_k, best[0], best[1], best[2], best[3], best[4], best[5], evaluated


@njit(cache=True)
def relative_goal(x0, y0, t0, x1, y1, t1, radius):
    """The goal in the start's frame at unit radius, heading in ``(-pi, pi]``."""
    t0 = wrap_angle(t0)
    c = math.cos(t0)
    s = math.sin(t0)
    dx = x1 - x0
    dy = y1 - y0
    inv = 1.0 / radius
    x = (c * dx + s * dy) * inv
    y = (-s * dx + c * dy) * inv
    return x, y, wrap_angle(wrap_angle(t1) - t0)


@njit(cache=True)
def in_domain(x0, y0, t0, x1, y1, t1, radius):
    """All inputs inside :mod:`rs_ompl.rs.domain` (the Python layer explains a failure)."""
    if not (MIN_RADIUS <= radius <= MAX_RADIUS):  # also rejects NaN
        return False
    if not (abs(x0) <= MAX_ABS_COORD and abs(y0) <= MAX_ABS_COORD and abs(x1) <= MAX_ABS_COORD
            and abs(y1) <= MAX_ABS_COORD and abs(t0) <= MAX_ABS_YAW and abs(t1) <= MAX_ABS_YAW):
        return False
    return math.hypot(x1 - x0, y1 - y0) <= MAX_REACH * radius


_SCALAR_SIG = "(float64, float64, float64, float64, float64, float64, float64"


@njit(cache=True)
def _from_goal(x0, y0, t0, x1, y1, t1):
    """Whether a pair is solved from its goal: the smaller pose (x, then y, then wrapped yaw)
    is always the one solved from, so ``(a, b)`` and ``(b, a)`` are one and the same
    computation, and where two words tie both directions pick the same curve."""
    if x1 != x0:
        return x1 < x0
    if y1 != y0:
        return y1 < y0
    return wrap_angle(t1) < wrap_angle(t0)


@njit(cache=True)
def solve_in_frame(x0, y0, t0, x1, y1, t1, radius, canonical):
    """:func:`solve` of a pair inside the domain, and the goal it solved for: ``(type, code,
    length, l0..l4, evaluated, phi_q1, from_goal, (x, y, phi), (sin, cos) of phi / 2)``, the
    goal in the frame of the pose it solved from (:func:`relative_goal`, bit for bit): the
    start's unless ``from_goal``."""
    flip = canonical and _from_goal(x0, y0, t0, x1, y1, t1)
    if flip:
        x0, y0, t0, x1, y1, t1 = x1, y1, t1, x0, y0, t0
    x, y, phi = relative_goal(x0, y0, t0, x1, y1, t1, radius)
    qx, qy, qphi, code, hs, hc = reduce_to_q1(x, y, phi)
    k, length, l0, l1, l2, l3, l4, n = solve_q1(qx, qy, qphi, hs, hc, True)
    # reduce_to_q1 took the half angle of -|phi|: sin is odd (bit for bit), cos even
    return (k, code, length, l0, l1, l2, l3, l4, n, qphi, flip, (x, y, phi),
            (-hs if phi > 0.0 else hs, hc))


@njit("Tuple((int64, int64, float64, float64, float64, float64, float64, float64, int64,"
      " float64, boolean))" + _SCALAR_SIG + ", boolean)", cache=True)
def solve(x0, y0, t0, x1, y1, t1, radius, canonical):
    """Full solve: ``(type, code, length, l0..l4, evaluated, phi_q1, from_goal)``, unit radius.

    ``type`` is 0 when an input is outside the domain (:mod:`rs_ompl.rs.domain`). With
    ``from_goal`` the word was solved from the goal to the start (see :func:`_from_goal`) and
    must be driven in reverse; ``canonical=False`` always solves from the start (the paper's
    procedure as posed, for explanations).
    """
    if not in_domain(x0, y0, t0, x1, y1, t1, radius):
        return 0, 0, math.nan, 0.0, 0.0, 0.0, 0.0, 0.0, 0, math.nan, False
    r = solve_in_frame(x0, y0, t0, x1, y1, t1, radius, canonical)
    return r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8], r[9], r[10]


@njit("float64" + _SCALAR_SIG + ", boolean)", cache=True)
def distance_one(x0, y0, t0, x1, y1, t1, radius, lemma8=True):
    """The optimal length in metres of one pair; NaN when an input is outside the domain.

    ``lemma8=False`` searches every valid type (for timing the early exit)."""
    if not in_domain(x0, y0, t0, x1, y1, t1, radius):
        return math.nan
    if _from_goal(x0, y0, t0, x1, y1, t1):
        x0, y0, t0, x1, y1, t1 = x1, y1, t1, x0, y0, t0
    x, y, phi = relative_goal(x0, y0, t0, x1, y1, t1, radius)
    qx, qy, qphi, _, hs, hc = reduce_to_q1(x, y, phi)
    return solve_q1(qx, qy, qphi, hs, hc, lemma8)[1] * radius


@njit(cache=True, parallel=True)
def distance_many(starts, goals, radius, n, lemma8=True):
    """Optimal lengths in metres of ``n`` pairs of ``(K, 3)`` start and goal rows (K = 1 or n)."""
    si = 1 if starts.shape[0] > 1 else 0
    gi = 1 if goals.shape[0] > 1 else 0
    out = np.empty(n)
    for i in prange(n):
        a = starts[i * si]
        b = goals[i * gi]
        out[i] = distance_one(a[0], a[1], a[2], b[0], b[1], b[2], radius, lemma8)
    return out


@njit(cache=True, parallel=True)
def word_keys_many(starts, goals, radius, n):
    """The optimal word of ``n`` pairs of ``(K, 3)`` rows (K = 1 or n) as packed keys:
    ``16 type + 2 code + from_goal`` (see :func:`solve`); -1 outside the domain."""
    si = 1 if starts.shape[0] > 1 else 0
    gi = 1 if goals.shape[0] > 1 else 0
    out = np.empty(n, np.int64)
    for i in prange(n):
        a = starts[i * si]
        b = goals[i * gi]
        r = solve(a[0], a[1], a[2], b[0], b[1], b[2], radius, True)
        out[i] = 16 * r[0] + 2 * r[1] + (1 if r[10] else 0) if r[0] > 0 else -1
    return out
