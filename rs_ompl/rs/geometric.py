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

from .symmetry import reduce_to_q1

TWO_PI = 2.0 * math.pi
HALF_PI = 0.5 * math.pi
# Feasibility tolerance at family borders, relative to the border value (unit radius): a
# candidate whose existence condition (say d^2 >= 4) fails by less than this fraction, a few
# times the rounding error of d^2, is clamped onto the border instead of being dropped, so no
# goal on a border falls into a gap between two families. Kept this small so that clamping
# moves the end by no more than rounding does, even for goals 1e-7 from the start.
FEAS = 1e-15
# A wrapped angle this close to 2 pi is a rounding artefact of an angle that is really 0.
ANGLE_TOL = 1e-12
# Tolerance on the Table III theta intervals (radians).
THETA_TOL = 1e-9

# (steer, gear) of each type, ids as in the module docstring (index 0 unused).
PATTERNS = (
    (),
    (("L", 1), ("S", 1), ("R", 1)),
    (("R", 1), ("S", 1), ("R", 1)),
    (("L", 1), ("S", 1), ("R", 1), ("L", -1)),
    (("R", 1), ("S", 1), ("R", 1), ("L", -1)),
    (("R", -1), ("L", 1), ("S", 1), ("R", 1), ("L", -1)),
    (("L", 1), ("R", 1), ("L", -1)),
    (("L", 1), ("R", 1), ("L", -1), ("R", -1)),
    (("R", -1), ("L", 1), ("R", 1), ("L", -1)),
    (("R", 1), ("L", -1), ("R", 1)),
)
PAPER_WORDS = (
    "",
    "L+ S+ R+",
    "R+ S+ R+",
    "L+ S+ R+pi/2 R-",
    "R+ S+ R+pi/2 R-",
    "L- L+pi/2 S+ R+pi/2 R-",
    "L+ R+b R-",
    "L+ R+b R-b L-",
    "L- L+b R+b R-",
    "R+ R- R+",
)
CASES = ("", *("beta = pi/2",) * 5, *("beta in (0, pi/2)",) * 3, "kappa = 0")
# Table III intervals of validity of theta (radians).
ARCCOT2 = math.atan(0.5)
INTERVALS = (
    (0.0, 0.0),
    (-HALF_PI, 0.0),
    (-math.pi, 0.0),
    (-math.pi, 0.0),
    (-math.pi, -HALF_PI),
    (-2.0 * ARCCOT2, 0.0),
    (-math.pi, 0.0),
    (-2.0 * math.pi / 3.0, 0.0),
    (-math.pi / 3.0, 0.0),
    (-math.pi, 0.0),
)
# Evaluation order: the most frequent optimal families first, so that the length bound that
# prunes the straight-line families (their S piece alone is a lower bound) bites early.
_ORDER = (9, 6, 2, 1, 3, 4, 8, 7, 5)
_LO = np.array([lo for lo, _ in INTERVALS])
_HI = np.array([hi for _, hi in INTERVALS])
INF = math.inf


@njit(cache=True, inline="always")
def _wrap(a: float) -> float:
    """An arc angle in ``[0, 2 pi)``; rounding noise just below 2 pi becomes 0.

    The arguments here are sums of a few angles (|a| < 5 pi), so shifting by 2 pi is exact
    enough and much cheaper than a floating-point remainder.
    """
    while a < 0.0:
        a += TWO_PI
    while a >= TWO_PI:
        a -= TWO_PI
    return 0.0 if a > TWO_PI - ANGLE_TOL else a


# Each candidate gets the vector D = (dx, dy) between the two circle centres it joins, d^2 = |D|^2
# and h = atan2(D) (shared by the types that join the same pair of circles), the goal heading
# phi and the best length so far (a candidate that cannot beat it returns early).
_NONE = (INF, 0.0, 0.0, 0.0, 0.0, 0.0)

# --- Case beta = pi/2: types 1-5 (S piece; the switching vector stops on the phi axis) ------


@njit(cache=True, inline="always")
def _t1_lsr(d2, h, phi, bound):
    """L+a S+s R+b: inner tangent, start left circle -> goal right circle: D = R(a) (s, -2)."""
    if d2 < 4.0 * (1.0 - FEAS):
        return _NONE
    s = math.sqrt(max(d2 - 4.0, 0.0))
    if s >= bound:  # the arcs only add: no shorter than the best so far
        return _NONE
    a = _wrap(h + math.atan2(2.0, s))
    b = _wrap(a - phi)
    return a + s + b, a, s, b, 0.0, 0.0


@njit(cache=True, inline="always")
def _t2_rsr(d2, h, phi, bound):
    """R+a S+s R+b: outer tangent, start right circle -> goal right circle: s = d."""
    s = math.sqrt(d2)
    if s >= bound:
        return _NONE
    a = _wrap(-h)
    b = _wrap(h - phi)
    return a + s + b, a, s, b, 0.0, 0.0


@njit(cache=True, inline="always")
def _t3_lsrl(d2, h, phi, bound):
    """L+a S+s R+pi/2 L-b: start left -> goal left circle, D = R(a) (s + 2, -2)."""
    if d2 < 8.0 * (1.0 - FEAS):
        return _NONE
    s = max(math.sqrt(max(d2 - 4.0, 0.0)) - 2.0, 0.0)
    if s + HALF_PI >= bound:
        return _NONE
    a = _wrap(h + math.atan2(2.0, s + 2.0))
    b = _wrap(a - HALF_PI - phi)
    return a + s + HALF_PI + b, a, s, HALF_PI, b, 0.0


@njit(cache=True, inline="always")
def _t4_rsrl(d2, h, phi, bound):
    """R+a S+s R+pi/2 L-b: start right -> goal left circle, D = (s + 2) (cos h, sin h)."""
    d = math.sqrt(d2)
    if d < 2.0 * (1.0 - FEAS):
        return _NONE
    s = max(d - 2.0, 0.0)
    if s + HALF_PI >= bound:
        return _NONE
    a = _wrap(-h)
    b = _wrap(h - HALF_PI - phi)
    return a + s + HALF_PI + b, a, s, HALF_PI, b, 0.0


@njit(cache=True, inline="always")
def _t5_rlsrl(d2, h, phi, bound):
    """R-a L+pi/2 S+s R+pi/2 L-b: start right -> goal left, D = R(a + pi/2) (s + 4, -2)."""
    if d2 < 20.0 * (1.0 - FEAS):
        return _NONE
    s = max(math.sqrt(max(d2 - 4.0, 0.0)) - 4.0, 0.0)
    if s + math.pi >= bound:
        return _NONE
    a = _wrap(h + math.atan2(2.0, s + 4.0) - HALF_PI)
    b = _wrap(a - phi)
    return a + HALF_PI + s + HALF_PI + b, a, HALF_PI, s, HALF_PI, b


# --- Case beta in (0, pi/2): types 6-8 (equation (13) and the CCCC pair) --------------------


@njit(cache=True, inline="always")
def _t6_lrl(d2, h, phi, bound):
    """L+a R+b L-c, equation (13): start left -> goal left, isosceles triangle 2, 2, d."""
    d = math.sqrt(d2)
    if d > 4.0 * (1.0 + FEAS):
        return _NONE
    beta = 2.0 * math.asin(min(0.25 * d, 1.0))
    if beta >= bound:
        return _NONE
    a = _wrap(h + 0.5 * beta)
    c = _wrap(a - beta - phi)
    return a + beta + c, a, beta, c, 0.0, 0.0


@njit(cache=True, inline="always")
def _t7_lrlr(d2, h, phi, bound):
    """L+a R+b L-b R-c: start left -> goal right, D = 2 (1 - 2 cos b) along a - b + pi/2.

    Both roots of ``d = 2 |1 - 2 cos b|`` are tried (b <= pi/3 and b >= pi/3).
    """
    d = math.sqrt(d2)
    best = INF
    ra = rb = rc = 0.0
    if d <= 2.0 * (1.0 + FEAS):  # 1 - 2 cos b = -d/2
        b = math.acos(min(0.5 + 0.25 * d, 1.0))
        a = _wrap(h + HALF_PI + b)
        c = _wrap(phi - a + 2.0 * b)
        best, ra, rb, rc = a + 2.0 * b + c, a, b, c
    if d <= 6.0 * (1.0 + FEAS):  # 1 - 2 cos b = +d/2
        b = math.acos(max(0.5 - 0.25 * d, -1.0))
        a = _wrap(h - HALF_PI + b)
        c = _wrap(phi - a + 2.0 * b)
        if a + 2.0 * b + c < best:
            best, ra, rb, rc = a + 2.0 * b + c, a, b, c
    return best, ra, rb, rb, rc, 0.0


@njit(cache=True, inline="always")
def _t8_rlrl(d2, h, phi, bound):
    """R-a L+b R+b L-c: start right -> goal left, d^2 = 20 - 16 cos b."""
    if d2 < 4.0 * (1.0 - FEAS) or d2 > 20.0 * (1.0 + FEAS):
        return _NONE
    cb = min(max((20.0 - d2) / 16.0, 0.0), 1.0)
    b = math.acos(cb)
    if 2.0 * b >= bound:
        return _NONE
    a = _wrap(h - HALF_PI + math.atan2(math.sin(b), 2.0 - cb))
    c = _wrap(a - phi)
    return a + 2.0 * b + c, a, b, b, c, 0.0


# --- Case kappa = 0: type 9 (equation (14)) --------------------------------------------------


@njit(cache=True, inline="always")
def _t9_rlr(d2, h, phi, bound):
    """R+a L-b R+c, equation (14): start right -> goal right; the heading turns clockwise."""
    d = math.sqrt(d2)
    if d > 4.0 * (1.0 + FEAS):
        return _NONE
    b = 2.0 * math.asin(min(0.25 * d, 1.0))
    if b >= bound:
        return _NONE
    a = _wrap(math.pi - 0.5 * b - h)
    c = _wrap(-phi - a - b)
    return a + b + c, a, b, c, 0.0, 0.0


@njit(cache=True, inline="always")
def _candidate(k, v, phi, bound):
    """Type ``k`` on the centre vectors ``v``: (d2, h) of ll, rl, lr, rr (start, goal circle)."""
    if k == 1:
        return _t1_lsr(v[4], v[5], phi, bound)
    if k == 2:
        return _t2_rsr(v[6], v[7], phi, bound)
    if k == 3:
        return _t3_lsrl(v[0], v[1], phi, bound)
    if k == 4:
        return _t4_rsrl(v[2], v[3], phi, bound)
    if k == 5:
        return _t5_rlsrl(v[2], v[3], phi, bound)
    if k == 6:
        return _t6_lrl(v[0], v[1], phi, bound)
    if k == 7:
        return _t7_lrlr(v[4], v[5], phi, bound)
    if k == 8:
        return _t8_rlrl(v[2], v[3], phi, bound)
    return _t9_rlr(v[6], v[7], phi, bound)


@njit(cache=True, inline="always")
def _vec(dx, dy):
    d2 = dx * dx + dy * dy
    return d2, (math.atan2(dy, dx) if d2 > 0.0 else 0.0)


@njit(cache=True)
def solve_q1(x, y, phi, sp, cp):
    """Step 2: the shortest Table III type valid for ``phi`` that reaches ``(x, y, phi)`` in Q1-.

    ``sp``, ``cp``: sine and cosine of ``phi``. Returns ``(type, length, l0..l4, evaluated)``;
    lengths at unit radius.
    """
    lx, ly = x - sp, y + cp  # the goal's left circle centre
    rx, ry = x + sp, y - cp  # the goal's right circle centre
    # Start circles: left (0, 1), right (0, -1). First letter: start circle, second: goal's.
    ll = _vec(lx, ly - 1.0)
    rl = _vec(lx, ly + 1.0)
    lr = _vec(rx, ry - 1.0)
    rr = _vec(rx, ry + 1.0)
    v = (ll[0], ll[1], rl[0], rl[1], lr[0], lr[1], rr[0], rr[1])
    best_k = 0
    best = (INF, 0.0, 0.0, 0.0, 0.0, 0.0)
    evaluated = 0
    for k in _ORDER:
        if phi < _LO[k] - THETA_TOL or phi > _HI[k] + THETA_TOL:
            continue
        evaluated += 1
        cand = _candidate(k, v, phi, best[0])
        if cand[0] < best[0]:
            best = cand
            best_k = k
    return best_k, best[0], best[1], best[2], best[3], best[4], best[5], evaluated


@njit(cache=True, inline="always")
def _relative(x0, y0, t0, x1, y1, t1, radius):
    """The goal in the start's frame at unit radius, heading in ``(-pi, pi]``."""
    c = math.cos(t0)
    s = math.sin(t0)
    dx = x1 - x0
    dy = y1 - y0
    inv = 1.0 / radius
    x = (c * dx + s * dy) * inv
    y = (-s * dx + c * dy) * inv
    phi = t1 - t0
    if phi > math.pi or phi <= -math.pi:  # wrap only when needed: small angles stay exact
        phi -= TWO_PI * math.floor((phi + math.pi) / TWO_PI)
        if phi <= -math.pi:
            phi += TWO_PI
    return x, y, phi


@njit(cache=True, inline="always")
def _valid(x0, y0, t0, x1, y1, t1, radius):
    """All inputs finite and the radius positive (the Python layer explains a failure)."""
    return (
        math.isfinite(x0 + y0 + t0 + x1 + y1 + t1) and math.isfinite(radius) and radius > 0.0
    )


_SCALAR_SIG = "(float64, float64, float64, float64, float64, float64, float64)"


@njit("Tuple((int64, int64, float64, float64, float64, float64, float64, float64, int64,"
      " float64))" + _SCALAR_SIG, cache=True)
def solve(x0, y0, t0, x1, y1, t1, radius):
    """Full solve of one pair: ``(type, code, length, l0..l4, evaluated, phi_q1)``, unit radius.

    ``type`` is 0 when an input is not finite or the radius not positive.
    """
    if not _valid(x0, y0, t0, x1, y1, t1, radius):
        return 0, 0, math.nan, 0.0, 0.0, 0.0, 0.0, 0.0, 0, math.nan
    x, y, phi = _relative(x0, y0, t0, x1, y1, t1, radius)
    qx, qy, qphi, code, sp, cp = reduce_to_q1(x, y, phi)
    k, length, l0, l1, l2, l3, l4, n = solve_q1(qx, qy, qphi, sp, cp)
    return k, code, length, l0, l1, l2, l3, l4, n, qphi


@njit("float64" + _SCALAR_SIG, cache=True)
def distance_one(x0, y0, t0, x1, y1, t1, radius):
    """The optimal length in metres of one pair; NaN when an input is invalid."""
    if not _valid(x0, y0, t0, x1, y1, t1, radius):
        return math.nan
    x, y, phi = _relative(x0, y0, t0, x1, y1, t1, radius)
    qx, qy, qphi, _, sp, cp = reduce_to_q1(x, y, phi)
    return solve_q1(qx, qy, qphi, sp, cp)[1] * radius


@njit(cache=True, parallel=True)
def distance_many(starts, goals, radius):
    """Optimal lengths in metres of broadcast ``(N, 3)`` start and goal arrays (rows 1 or N)."""
    n = max(starts.shape[0], goals.shape[0])
    si = 1 if starts.shape[0] > 1 else 0
    gi = 1 if goals.shape[0] > 1 else 0
    out = np.empty(n)
    for i in prange(n):
        a = starts[i * si]
        b = goals[i * gi]
        out[i] = distance_one(a[0], a[1], a[2], b[0], b[1], b[2], radius)
    return out
