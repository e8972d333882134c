"""The candidate words of weighted steering (:mod:`rs_ompl.rs.weighted`), each solved in closed
form at unit radius in the start's frame and priced by forward + ``reverse`` x backward +
``cusp`` x gear changes; ``best`` tuples are ``(cost, count, steers, gears, lengths)``.

The functions here, in :mod:`~rs_ompl.rs.weighted_floors` and :mod:`~rs_ompl.rs.weighted_cusps`
are plain ``@njit``, not numba's ``inline="always"`` (as in :mod:`~rs_ompl.rs.table3`): numba's
inlining made the search one function too large to compile on a first run (a cold
``weighted_solve`` took 486 s of CPU and 1.6 GB, plain 95 s; plain alone was about 10 % slower
per pair, won back by reusing the seed's goal frame; ``docs/reports/2026-12-17-weighted-
steering.md``, "Seventh session: the cold compile")."""

from __future__ import annotations

import math

from numba import njit

from .angles import wrap_angle
from .geometric import wrap_arc
from .path import advance_jit
from .weighted_floors import ATAN_ERR, arc_floor, fast_atan2

TWO_PI = 2.0 * math.pi
HALF_PI = 0.5 * math.pi
# An arc within ARC_SNAP (radians) of a full turn is an arc of 0 that rounding pushed below 0:
# it becomes 0 (the end moves by at most ARC_SNAP radii, inside END_ROUNDING).
ARC_SNAP = 1e-12
# A candidate reaches the goal when its integrated end is within
# END_REL * max(|goal position|, |goal heading|) + END_ROUNDING * (1 + length) (unit radius):
# relative, so that a word that misses a tiny goal by a tiny amount is still rejected.
END_REL = 1e-10
END_ROUNDING = 1e-12
INF = math.inf
# The bounds below (:func:`turn_floor`, :func:`split_floor`) are computed with rounding, by
# other operations than the cost they bound: a word is skipped only when its bound exceeds the
# best cost so far by BOUND_REL of itself plus BOUND_ABS radii (:func:`beaten`), far more than
# that rounding, so that a bound never skips a word the cost comparison would have kept.
BOUND_REL = 1e-12
BOUND_ABS = 1e-9
# The family's words may undercut the kernel's shortest length where their closed form is
# ill-conditioned (an acos or sqrt next to 0: tiny goals, touching circles) and still reach the
# goal within END_REL / END_ROUNDING; a bound built on that length (:func:`split_floor`) is
# lowered by SHORTEST_SLACK x (1 + shortest) x reverse radii (on 2.5e7 pair/cost rows with
# 1e-9 alone, 95 rows of tiny goals, lengths about 6e-8, undercut it by 3.6e-9).
SHORTEST_SLACK = 1e-6
# A turn floor within TURN_GUARD of a full turn is taken as 0: the arcs' own rounding (and
# their snap to 0, ARC_SNAP) may put their sum just past the full turn, near 0.
TURN_GUARD = 1e-9
# best: (cost, count, steer tuple, gear tuple, length tuple)
NO_STEPS = (0, 0, 0, 0, 0)
NO_LENGTHS = (0.0, 0.0, 0.0, 0.0, 0.0)


@njit(cache=True)
def snap_arc(a):
    """An arc angle in ``[0, 2 pi)``, a hair below 2 pi (``ARC_SNAP``) being 0."""
    a = wrap_arc(a)
    return 0.0 if a > TWO_PI - ARC_SNAP else a


@njit(cache=True)
def gear_changes(n, gears, lengths, start_gear, empty):
    """Gear changes along the first ``n`` segments, counting a first segment in the other gear
    than ``start_gear`` (+1, -1; 0: none); segments of length ``empty`` or less are no motion
    and change no gear (:data:`rs_ompl.rs.metrics.EMPTY_LENGTH`, in turning radii)."""
    gear = start_gear
    changes = 0
    for j in range(n):
        if lengths[j] > empty:
            if gear != 0 and gears[j] != gear:
                changes += 1
            gear = gears[j]
    return changes


@njit(cache=True)
def word_cost(n, gears, lengths, reverse, cusp, start_gear, empty):
    """Weighted cost of the first ``n`` segments (see :func:`gear_changes`)."""
    total = 0.0
    for j in range(n):
        total += lengths[j] if gears[j] > 0 else reverse * lengths[j]
    return total + cusp * gear_changes(n, gears, lengths, start_gear, empty)


@njit(cache=True)
def _reaches(n, steers, gears, lengths, x, y, phi, total):
    px, py, ph = 0.0, 0.0, 0.0
    for j in range(n):
        px, py, ph = advance_jit(px, py, ph, steers[j], gears[j], lengths[j], 1.0)
    tol = END_REL * max(math.hypot(x, y), abs(phi)) + END_ROUNDING * (1.0 + total)
    return math.hypot(px - x, py - y) <= tol and abs(wrap_angle(ph - phi)) <= tol


@njit(cache=True)
def word_floor(n, gears, shortest, reverse, cusp, start_gear):
    """The least cost a word of these gears can have: every path is at least ``shortest``
    long and pays ``cusp`` per gear change of ``gears`` (zero pieces aside: a word whose pieces
    vanish is another word of the family, with fewer changes)."""
    changes = 1 if (start_gear != 0 and gears[0] != start_gear) else 0
    backward = True
    for j in range(n):
        backward = backward and gears[j] < 0
        if j > 0 and gears[j] != gears[j - 1]:
            changes += 1
    return shortest * (reverse if backward else 1.0) + cusp * changes


@njit(cache=True)
def beaten(bound, best):
    """Whether a word whose cost is at least ``bound`` (up to rounding) cannot beat ``best``."""
    return bound - BOUND_REL * abs(bound) - BOUND_ABS >= best


@njit(cache=True)
def turn_floor(a, same):
    """The least ``t + u`` of two arcs in ``[0, 2 pi)`` whose sum (``same``), else difference,
    is ``a`` modulo 2 pi: the heading the pair of arcs must turn."""
    w = wrap_arc(a)
    if w > TWO_PI - TURN_GUARD:
        w = 0.0
    return w if same else min(w, TWO_PI - w)


@njit(cache=True)
def split_floor(forward, backward, either, shortest, reverse):
    """The least forward + ``reverse`` x backward length of a path at least ``shortest`` long
    with at least ``forward`` forward, ``backward`` backward and ``either`` more in either
    gear: ``forward + reverse backward + either``, and ``shortest + (reverse - 1) backward``
    (reverse >= 1), less its slack (``SHORTEST_SLACK``)."""
    slack = SHORTEST_SLACK * (1.0 + shortest) * reverse
    return max(forward + reverse * backward + either,
               shortest + (reverse - 1.0) * backward - slack)


@njit(cache=True)
def offer(best, n, steers, gears, lengths, goal, weights):
    """``best`` or the candidate, whichever is cheaper (the candidate only if it reaches, when
    ``weights[4]``, the check, is on)."""
    c = word_cost(n, gears, lengths, weights[0], weights[1], weights[2], weights[3])
    if c < best[0] and (not weights[4] or reaches((c, n, steers, gears, lengths), goal)):
        return (c, n, steers, gears, lengths)
    return best


@njit(cache=True)
def surely_reaches(best):
    """Whether the candidate ``best`` reaches its goal without integrating it: every arc is
    above 0. Each family's closed form puts its pieces on circles and tangents that meet the
    goal to rounding however ill-conditioned it is (an inner tangent's ``s = sqrt(d^2 - 4)``,
    a middle circle at ``d`` near 4, an ``acos`` near 1: they make the lengths sensitive to the
    goal, not the end of the word they give), a few ulps of the goal and the lengths, far
    inside :func:`reaches`' tolerance; only an arc moved to 0 (``wrap_arc``'s ``ANGLE_TOL``,
    :func:`snap_arc`'s ``ARC_SNAP``) moves the end by more. Such a word is checked
    (``tests/test_weighted_reach.py``)."""
    n, steers, lengths = best[1], best[2], best[4]
    for j in range(n):
        if steers[j] != 0 and not lengths[j] > 0.0:
            return False
    return True


@njit(cache=True)
def reaches(best, goal):
    """Whether the candidate ``best`` reaches ``goal`` (integrated in closed form)."""
    n, steers, gears, lengths = best[1], best[2], best[3], best[4]
    total = 0.0
    for j in range(n):
        total += lengths[j]
    return _reaches(n, steers, gears, lengths, goal[0], goal[1], goal[2], total)


# --- CSC, one gear ----------------------------------------------------------------------------


@njit(cache=True)
def _csc_floor(g, k1, k3, s, h, phi, err, weights):
    """A lower bound of the cost of the word ``k1 S k3`` in gear ``g`` with straight ``s``
    whose direction is ``h`` to within ``err`` (:func:`rs_ompl.rs.weighted_floors.arc_floor`);
    a gear change against the start gear only where some piece is surely not empty."""
    reverse, cusp, start_gear, empty = weights[0], weights[1], weights[2], weights[3]
    low = arc_floor(g * k1 * h, err) + s + arc_floor(g * k3 * (phi - h), err)
    cusps = cusp if start_gear != 0 and g != start_gear and low > 4.0 * empty else 0.0
    return (1.0 if g > 0 else reverse) * low + cusps


@njit(cache=True)
def _csc_floors(k1, k3, goal, v, weights):
    """Lower bounds of the costs of ``k1 S k3`` forward and backward (INF: no such word), from
    :func:`rs_ompl.rs.weighted_floors.fast_atan2` in place of the exact directions."""
    x, y, phi = goal
    dx, dy = _csc_centres(x, y, v, k1, k3)
    if k1 == k3:
        s = math.sqrt(dx * dx + dy * dy)  # hypot to 2 ulp: inside beaten's margin
        hf, hb, err = fast_atan2(dy, dx), fast_atan2(-dy, -dx), ATAN_ERR + 1e-12
    else:
        q = dx * dx + dy * dy - 4.0
        if q < 0.0:
            return (INF, INF)
        s = math.sqrt(q)
        delta = fast_atan2(dy, dx)
        hf = delta + fast_atan2(2.0 * k1, s)
        hb = delta + fast_atan2(2.0 * k1, -s)
        err = 2.0 * ATAN_ERR + 1e-12
    return (_csc_floor(1, k1, k3, s, hf, phi, err, weights),
            _csc_floor(-1, k1, k3, s, hb, phi, err, weights))


@njit(cache=True)
def _csc_centres(x, y, v, k1, k3):
    """``(dx, dy)`` from the start's circle of steer ``k1`` to the goal's of steer ``k3``,
    without cancellation (geometric.py)."""
    sp, vers, cover = v
    return x - k3 * sp, y - k1 * (vers if k1 == k3 else cover)


@njit(cache=True)
def _csc_lengths(k1, k3, g, goal, v):
    """The lengths of the word ``k1 S k3`` in gear ``g`` (NaN first length: none). The start's
    circle of steer ``k1`` is centred at (0, k1), the goal's of steer ``k3`` at
    ``(x - k3 sin phi, y + k3 cos phi)``; a pose at heading ``h`` on a circle of steer ``k`` is
    at ``centre + k (sin h, -cos h)``."""
    x, y, phi = goal
    dx, dy = _csc_centres(x, y, v, k1, k3)
    if k1 == k3:  # outer tangent: D = g s (cos h, sin h)
        s = math.hypot(dx, dy)
        h = math.atan2(g * dy, g * dx) if s > 0.0 else 0.0
    else:  # inner tangent: D = g s (cos h, sin h) - 2 k1 (-sin h, cos h)
        q = dx * dx + dy * dy - 4.0
        if q < 0.0:
            return (math.nan, 0.0, 0.0, 0.0, 0.0)
        s = math.sqrt(q)
        h = math.atan2(dy, dx) + math.atan2(2.0 * k1, g * s)
    return (snap_arc(g * k1 * h), s, snap_arc(g * k3 * (phi - h)), 0.0, 0.0)


@njit(cache=True)
def _csc_straight(k1, k3, goal, v):
    """The straight of ``k1 S k3`` (NaN: none), as :func:`_csc_lengths` computes it."""
    dx, dy = _csc_centres(goal[0], goal[1], v, k1, k3)
    if k1 == k3:
        return math.hypot(dx, dy)
    q = dx * dx + dy * dy - 4.0
    return math.sqrt(q) if q >= 0.0 else math.nan


@njit(cache=True)
def _csc_ceiling(best, goal, v, shortest, weights, floors):
    """``(j, lengths, cost)`` of the CSC word of least floor (``j = 4 [k1 < 0] + 2 [k3 < 0] +
    [g < 0]``, the order of :func:`csc_words`), solved exactly; cost INF if it does not reach
    the goal (checked when :func:`offer` checks) or cannot beat ``best`` (j -1: none
    solved). No word whose floor exceeds that cost can be the answer, wherever it comes in
    the order: :func:`csc_words` skips it."""
    reverse, cusp, start_gear = weights[0], weights[1], weights[2]
    j0, low = -1, INF
    for j in range(8):
        g = 1 if j % 2 == 0 else -1
        f = floors[j // 2][j % 2]
        if f < low and word_floor(3, (g, g, g, 0, 0), shortest, reverse, cusp,
                                  start_gear) < best[0]:
            j0, low = j, f
    if j0 < 0 or beaten(low, best[0]):
        return -1, NO_LENGTHS, INF
    k1, k3, g = (1 if j0 < 4 else -1), (1 if j0 % 4 < 2 else -1), (1 if j0 % 2 == 0 else -1)
    lengths = _csc_lengths(k1, k3, g, goal, v)
    if lengths[0] != lengths[0]:
        return j0, lengths, INF
    gears = (g, g, g, 0, 0)
    c = word_cost(3, gears, lengths, weights[0], weights[1], weights[2], weights[3])
    if weights[4] and not reaches((c, 3, (k1, 0, k3, 0, 0), gears, lengths), goal):
        return j0, lengths, INF
    return j0, lengths, c


@njit(cache=True)
def csc_words(best, goal, v, shortest, weights):
    """The 8 one-gear CSC words, in the order k1, k3, g (each in (1, -1)); the word of least
    floor first (:func:`_csc_ceiling`), so that the others are mostly skipped by their floors
    (:func:`_csc_floors`) before their ``atan2``."""
    phi = goal[2]
    reverse, cusp, start_gear, empty = weights[0], weights[1], weights[2], weights[3]
    floors = (_csc_floors(1, 1, goal, v, weights), _csc_floors(1, -1, goal, v, weights),
              _csc_floors(-1, 1, goal, v, weights), _csc_floors(-1, -1, goal, v, weights))
    j0, lengths0, ceiling = _csc_ceiling(best, goal, v, shortest, weights, floors)
    for k1 in (1, -1):
        for k3 in (1, -1):
            s = math.nan  # the straight: both gears share it
            for g in (1, -1):
                j = (0 if k1 > 0 else 4) + (0 if k3 > 0 else 2) + (0 if g > 0 else 1)
                gears = (g, g, g, 0, 0)
                if word_floor(3, gears, shortest, reverse, cusp, start_gear) >= best[0]:
                    continue
                if s != s:
                    s = _csc_straight(k1, k3, goal, v)
                    if s != s:
                        break
                gw = 1.0 if g > 0 else reverse
                if s * gw >= best[0]:  # the arcs only add
                    continue
                # the arcs turn the heading g k1 phi (k1 = k3: sum; else: difference)
                low = s + turn_floor(g * k1 * phi, k1 == k3)
                cusps = cusp if start_gear != 0 and g != start_gear and low > 4.0 * empty \
                    else 0.0  # (then some piece is not empty)
                if beaten(gw * low + cusps, best[0]):  # (gw shortest: the floor above)
                    continue
                if beaten(floors[j // 2][j % 2], min(best[0], ceiling)):
                    continue
                if j == j0:  # solved already: the same lengths, its reach known
                    if ceiling < best[0]:
                        best = (ceiling, 3, (k1, 0, k3, 0, 0), gears, lengths0)
                    continue
                lengths = _csc_lengths(k1, k3, g, goal, v)
                best = offer(best, 3, (k1, 0, k3, 0, 0), gears, lengths, goal, weights)
    return best


# --- CCC, every gear pattern, both middle circles --------------------------------------------


@njit(cache=True)
def _ccc_live(best, k1, ax, ay, dx, dy, phi, shortest, weights):
    """Whether some gear pattern of the CCC words with these circles (see :func:`ccc_words`)
    may beat ``best``: its gear floor (:func:`word_floor`) and the cost of its arcs' floors
    (:func:`rs_ompl.rs.weighted_floors.arc_floor` of the directions by
    :func:`~rs_ompl.rs.weighted_floors.fast_atan2`; priced by :func:`word_cost`, whose gear
    changes among pieces surely not empty are no more than the word's) do not exceed it."""
    reverse, cusp, start_gear, empty = weights[0], weights[1], weights[2], weights[3]
    f12 = fast_atan2(k1 * ax, -k1 * ay)
    f23 = fast_atan2(k1 * (ax - dx), -k1 * (ay - dy))
    err = ATAN_ERR + 1e-12
    a1, a2, a3 = k1 * f12, -k1 * (f23 - f12), k1 * (phi - f23)
    for g1 in (1, -1):
        t = arc_floor(g1 * a1, err)
        for g2 in (1, -1):
            u = arc_floor(g2 * a2, 2.0 * err)
            for g3 in (1, -1):
                gears = (g1, g2, g3, 0, 0)
                if word_floor(3, gears, shortest, reverse, cusp, start_gear) >= best[0]:
                    continue
                low = word_cost(3, gears, (t, u, arc_floor(g3 * a3, err), 0.0, 0.0), reverse,
                                cusp, start_gear, empty)
                if not beaten(low, best[0]):
                    return True
    return False


@njit(cache=True)
def ccc_words(best, goal, v, shortest, weights):
    """The 16 CCC words ``k1 -k1 k1`` with gears ``g1 g2 g3``, both solutions of each: the
    middle circle is 2 from the start's and the goal's circle of steer ``k1``, on either side;
    the arcs meet at the midpoints of the centres, where the heading is fixed by the circle."""
    x, y, phi = goal
    sp, vers, _ = v
    reverse, cusp, start_gear = weights[0], weights[1], weights[2]
    low = INF  # the least floor of the 8 gear patterns: none below the best, no CCC to solve
    for g1 in (1, -1):
        for g2 in (1, -1):
            for g3 in (1, -1):
                low = min(low, word_floor(3, (g1, g2, g3, 0, 0), shortest, reverse, cusp,
                                          start_gear))
    if low >= best[0]:
        return best
    for k1 in (1, -1):
        dx = x - k1 * sp
        dy = y - k1 * vers
        d2 = dx * dx + dy * dy
        if d2 > 16.0 or d2 == 0.0:
            continue
        d = math.sqrt(d2)
        m = math.sqrt(max(4.0 - 0.25 * d2, 0.0)) / d
        for side in (1.0, -1.0):
            ax = 0.5 * dx - side * m * dy  # c2 - c1
            ay = 0.5 * dy + side * m * dx
            if not _ccc_live(best, k1, ax, ay, dx, dy, phi, shortest, weights):
                continue  # no gear pattern can beat the best: no atan2
            h12 = math.atan2(k1 * ax, -k1 * ay)
            h23 = math.atan2(k1 * (ax - dx), -k1 * (ay - dy))  # (c2 - c3) from c3
            for g1 in (1, -1):
                for g2 in (1, -1):
                    for g3 in (1, -1):
                        gears = (g1, g2, g3, 0, 0)
                        if word_floor(3, gears, shortest, reverse, cusp, start_gear) >= best[0]:
                            continue
                        lengths = (snap_arc(g1 * k1 * h12), snap_arc(-g2 * k1 * (h23 - h12)),
                                   snap_arc(g3 * k1 * (phi - h23)), 0.0, 0.0)
                        best = offer(best, 3, (k1, -k1, k1, 0, 0), gears, lengths, goal,
                                      weights)
    return best


@njit(cache=True)
def cost_weights(reverse, cusp, start_gear, empty, check):
    """The weights tuple of the kernels (unit radius): ``(reverse, cusp, start_gear, empty,
    check)``; ``check`` False: :func:`offer` takes a cheaper candidate without integrating it
    (the search then checks only the one it ends with, :func:`reaches`)."""
    return (reverse, cusp, start_gear, empty, check)
