"""The weighted-steering words with a cusp beside an arc that meets a straight or another
cusp (:mod:`rs_ompl.rs.weighted`): C|C_b S C, C S C_b|C, C|C_b S C_b|C, CC|CC and C|CC|C,
each solved in closed form at unit radius in the start's frame; ``best`` tuples as in
:mod:`rs_ompl.rs.weighted_words`."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .weighted_words import (
    HALF_PI,
    INF,
    beaten,
    offer,
    snap_arc,
    split_floor,
    turn_floor,
    word_floor,
)

# --- C|C_b S C, C S C_b|C and C|C_b S C_b|C: a cusp beside an arc that meets the straight ---
#
# Pontryagin's principle for this cost (unit radius, Hamiltonian H = lambda . f - cost, H = 0)
# puts every straight on a line Delta where lambda_3 = 0, with |lambda_1, lambda_2| = 1 for a
# forward straight and = reverse for a backward one, and at a cusp |lambda_3| = (1 + reverse)/2,
# lambda . (cos h, sin h) = (1 - reverse) / 2. An arc of angle b from a cusp to a straight
# therefore has cos b = (1 - reverse) / 2 if the straight is driven forward and
# cos b = (reverse - 1) / (2 reverse) if backward: pi/2 for reverse = 1 (Reeds and Shepp's
# C|C90 S C), 2 pi / 3 and 75.5 deg for reverse = 2; a forward straight has none for
# reverse > 3 (docs/solver.md, "Weighted steering").


@njit(cache=True)
def cusp_arc(reverse, gear):
    """The arc ``b`` between a cusp and a straight driven in ``gear``; NaN if there is none."""
    c = 0.5 * (1.0 - reverse) if gear > 0 else 0.5 * (reverse - 1.0) / reverse
    return math.acos(c) if -1.0 <= c <= 1.0 else math.nan


@njit(cache=True)
def cusp_arcs(reverse):
    """``(b, cos b, sin b)`` of :func:`cusp_arc` before a forward straight, then before a
    backward one."""
    bf = cusp_arc(reverse, 1)
    bb = cusp_arc(reverse, -1)
    return (bf, math.cos(bf), math.sin(bf), bb, math.cos(bb), math.sin(bb))


@njit(cache=True)
def _cusp_arc_of(arcs, gear):
    """``(b, cos b, sin b)`` of :func:`cusp_arc` for a straight in ``gear`` (from
    :func:`cusp_arcs`)."""
    return (arcs[0], arcs[1], arcs[2]) if gear > 0 else (arcs[3], arcs[4], arcs[5])


@njit(cache=True)
def _pair_floor(fixed, gear, turn, same, shortest, weights):
    """The least cost of a word with ``fixed`` radii in ``gear`` (its cusp arcs and straight),
    every other piece in ``gear`` but the two outer arcs, whose sum (``same``), else
    difference, is ``turn`` modulo 2 pi (:func:`turn_floor`), one of them in the other gear;
    with the cusp of the inner arcs against the start gear, the only gear change certain
    whatever pieces vanish."""
    reverse, cusp, start_gear = weights[0], weights[1], weights[2]
    forward, backward = (fixed, 0.0) if gear > 0 else (0.0, fixed)
    changes = 1.0 if start_gear != 0 and gear != start_gear else 0.0
    return split_floor(forward, backward, turn_floor(turn, same), shortest, reverse) + \
        cusp * changes


@njit(cache=True)
def _centres(x, y, v, k1, k3):
    """``(dx, dy)`` from the start's circle of steer ``k1`` to the goal's of steer ``k3``."""
    sp, vers, cover = v
    return x - k3 * sp, y - k1 * (vers if k1 == k3 else cover)


@njit(cache=True)
def _backwards(goal):
    """The goal for the word with its segments in reverse order (gears kept)."""
    x, y, phi = goal
    c, s = math.cos(phi), math.sin(phi)
    return (x * c + y * s, x * s - y * c, phi)


@njit(cache=True)
def _ccsc(best, goal, solve_goal, v, shortest, weights, arcs, backwards):
    """``k1 g1 | -k1 g2 (arc b) S g2, k3 g2`` (``g2 = -g1``): the middle circle touches the
    start's, and with the S direction ``h`` fixed by ``b``, its tangency to the goal's circle
    is ``sin(delta - h) = (k3 + k1 - 2 k1 cos b) / |D|`` (D: start circle to goal circle, at
    angle delta), the root with ``s >= 0``. ``backwards``: the word reversed, solved on
    ``solve_goal``."""
    x, y, phi = solve_goal
    reverse, cusp, start_gear = weights[0], weights[1], weights[2]
    for k1 in (1, -1):
        for k3 in (1, -1):
            dx, dy = _centres(x, y, v, k1, k3)
            dd = math.hypot(dx, dy)
            for g1 in (1, -1):
                g2 = -g1
                gears = (g2, g2, g2, g1, 0) if backwards else (g1, g2, g2, g2, 0)
                if word_floor(4, gears, shortest, reverse, cusp, start_gear) >= best[0]:
                    continue
                b, cb, sb = _cusp_arc_of(arcs, g2)
                num = k3 + k1 - 2.0 * k1 * cb  # dd sin(delta - h)
                q = dd * dd - num * num
                if not q >= 0.0:  # also NaN: no such arc
                    continue
                s = math.sqrt(q) - 2.0 * sb  # the root with g2 cos(delta - h) >= 0
                gw = 1.0 if g2 > 0 else reverse
                if s < 0.0 or (b + s) * gw + cusp * (word_floor(4, gears, 0.0, 1.0, 1.0,
                                                             start_gear)) >= best[0]:
                    continue
                if beaten(_pair_floor(b + s, g2, g1 * k1 * phi - b, k3 != k1, shortest,
                                      weights), best[0]):
                    continue
                h = math.atan2(dy, dx) - math.atan2(num, g2 * math.sqrt(q))
                t = snap_arc(g1 * k1 * (h + g2 * k1 * b))
                u = snap_arc(g2 * k3 * (phi - h))
                if backwards:
                    best = offer(best, 4, (k3, 0, -k1, k1, 0), gears, (u, s, b, t, 0.0),
                                  goal, weights)
                else:
                    best = offer(best, 4, (k1, -k1, 0, k3, 0), gears, (t, b, s, u, 0.0),
                                  goal, weights)
    return best


@njit(cache=True)
def _ccscc(best, goal, v, shortest, weights, arcs):
    """``k1 g1 | -k1 g2 (b) S g2, k3 g2 (b) | -k3 g1``: both inner circles touch an outer one;
    ``sin(delta - h) = (k1 + k3)(1 - 2 cos b) / |D|``, ``s = g2 |D| cos(delta - h) - 4 sin b``
    (D: start circle to goal circle of steer ``-k3``)."""
    x, y, phi = goal
    reverse, cusp, start_gear = weights[0], weights[1], weights[2]
    for k1 in (1, -1):
        for k3 in (1, -1):
            dx, dy = _centres(x, y, v, k1, -k3)
            dd = math.hypot(dx, dy)
            for g1 in (1, -1):
                g2 = -g1
                gears = (g1, g2, g2, g2, g1)
                if word_floor(5, gears, shortest, reverse, cusp, start_gear) >= best[0]:
                    continue
                b, cb, sb = _cusp_arc_of(arcs, g2)
                num = (k1 + k3) * (1.0 - 2.0 * cb)  # dd sin(delta - h)
                q = dd * dd - num * num
                if not q >= 0.0:
                    continue
                s = math.sqrt(q) - 4.0 * sb  # the root with g2 cos(delta - h) >= 0
                gw = 1.0 if g2 > 0 else reverse
                if s < 0.0 or (2.0 * b + s) * gw + 2.0 * cusp >= best[0]:
                    continue
                if beaten(_pair_floor(2.0 * b + s, g2, g1 * k1 * phi - (2.0 * b if k3 != k1
                                                                        else 0.0),
                                      k3 != k1, shortest, weights), best[0]):
                    continue
                h = math.atan2(dy, dx) - math.atan2(num, g2 * math.sqrt(q))
                t = snap_arc(g1 * k1 * (h + g2 * k1 * b))
                u = snap_arc(-g1 * k3 * (phi - h - g2 * k3 * b))
                best = offer(best, 5, (k1, -k1, 0, k3, -k3), gears, (t, b, s, b, u),
                              goal, weights)
    return best


# --- CC|CC and C|CC|C, as in exhaustive.py ----------------------------------------------------

# Base words in base order ((steer sign, gear) per segment): LR|LR, L|RL|R; each is its own
# backwards up to a reflection and a time flip, so four transforms give all eight words.
_BASES = (((1, 1), (-1, 1), (1, -1), (-1, -1)),
          ((1, 1), (-1, -1), (1, -1), (-1, 1)))


def _rest_tables():
    """Steering signs and gears ``[base, transform, segment]`` of the words a transform makes
    of a base (bit 1 timeflip: gears flipped; bit 2 reflect: L and R swapped)."""
    steer = np.zeros((2, 4, 4), np.int64)
    gear = np.zeros((2, 4, 4), np.int64)
    for b, base in enumerate(_BASES):
        for t in range(4):
            for j, (k, g) in enumerate(base):
                steer[b, t, j], gear[b, t, j] = (-k if t & 2 else k), (-g if t & 1 else g)
    return steer, gear


_REST_STEER, _REST_GEAR = _rest_tables()


@njit(cache=True)
def _root_floor(u, gears, p, two, shortest, weights):
    """The least cost of a CC|CC (``two``: middle arcs ``u`` in both gears, outer arcs turning
    ``p + 2 u``) or C|CC|C (middle arcs ``u`` in the gear of ``gears[1]``, the outer arcs'
    difference ``p``) word with middle arcs ``u``."""
    reverse, cusp, start_gear, empty = weights[0], weights[1], weights[2], weights[3]
    changes = 0.0
    if u > empty:  # the middle arcs are pieces: their gear changes are certain
        changes = (1.0 if two else 0.0) + (1.0 if start_gear != 0 and gears[1] != start_gear
                                           else 0.0)
    if two:
        low = split_floor(u, u, turn_floor(p + 2.0 * u, True), shortest, reverse)
    else:
        low = split_floor(2.0 * u if gears[1] > 0 else 0.0, 2.0 * u if gears[1] < 0 else 0.0,
                          turn_floor(p, False), shortest, reverse)
    return low + cusp * changes


@njit(cache=True)
def _base_solutions(b, rdx, rdy, p, ar, gears, shortest, weights, bound):
    """Reeds and Shepp's closed forms (as in :mod:`rs_ompl.reference.exhaustive`) of base ``b``
    for a goal with heading ``p`` whose right circle is at ``(rdx, rdy)`` from the start's
    left circle, at angle ``ar`` (NaN: not yet computed): up to two length tuples in base
    order (INF first length: none, or a root whose :func:`_root_floor` cannot beat
    ``bound``), and ``ar``."""
    none = (INF, 0.0, 0.0, 0.0, 0.0)
    dr2 = rdx * rdx + rdy * rdy
    if b == 1:  # L|RL|R
        if dr2 < 4.0 or dr2 > 20.0:
            return none, none, ar
        cu = (20.0 - dr2) / 16.0
        u = math.acos(cu)
        if beaten(_root_floor(u, gears, p, False, shortest, weights), bound):
            return none, none, ar
        ar = math.atan2(rdy, rdx) if ar != ar else ar
        t = snap_arc(ar + HALF_PI + math.atan2(math.sin(u), 2.0 - cu))
        return (t, u, u, snap_arc(t - p), 0.0), none, ar
    d = math.sqrt(dr2)  # LR|LR: d = 2 |1 - 2 cos u|, two roots
    if d > 6.0:
        return none, none, ar
    first = second = none
    if d <= 2.0:
        u = math.acos(min(0.5 + 0.25 * d, 1.0))
        if not beaten(_root_floor(u, gears, p, True, shortest, weights), bound):
            ar = math.atan2(rdy, rdx) if ar != ar else ar
            t = snap_arc(ar + HALF_PI + u)
            first = (t, u, u, snap_arc(p - t + 2.0 * u), 0.0)
    u = math.acos(max(0.5 - 0.25 * d, -1.0))
    if not beaten(_root_floor(u, gears, p, True, shortest, weights), bound):
        ar = math.atan2(rdy, rdx) if ar != ar else ar
        t = snap_arc(ar - HALF_PI + u)
        second = (t, u, u, snap_arc(p - t + 2.0 * u), 0.0)
    return first, second, ar


@njit(cache=True)
def _rest(best, goal, v, shortest, weights):
    """CC|CC and C|CC|C: the goal moved by each transform, solved in the base."""
    x0, y0, phi = goal
    sp, vers, cover = v
    reverse, cusp, start_gear = weights[0], weights[1], weights[2]
    for t in range(4):
        # the transformed goal's right circle from the start's left one (sin p = +-sin phi)
        x = -x0 if t & 1 else x0
        y = -y0 if t & 2 else y0
        flip = ((t & 1) > 0) != ((t & 2) > 0)
        p = -phi if flip else phi
        rdx, rdy = x + (-sp if flip else sp), y - cover
        ar = math.nan  # the direction of (rdx, rdy), computed once, when first needed
        for b in range(2):
            st = _REST_STEER[b, t]
            gr = _REST_GEAR[b, t]
            gears = (gr[0], gr[1], gr[2], gr[3], 0)
            if word_floor(4, gears, shortest, reverse, cusp, start_gear) >= best[0]:
                continue
            first, second, ar = _base_solutions(b, rdx, rdy, p, ar, gears, shortest, weights,
                                                best[0])
            for lengths in (first, second):
                if lengths[0] < INF:
                    best = offer(best, 4, (st[0], st[1], st[2], st[3], 0), gears, lengths,
                                  goal, weights)
    return best


@njit(cache=True)
def other_words(best, goal, v, shortest, weights):
    """Every word with a cusp that :func:`ccc_words` does not hold."""
    arcs = cusp_arcs(weights[0])
    best = _ccsc(best, goal, goal, v, shortest, weights, arcs, False)
    best = _ccsc(best, goal, _backwards(goal), v, shortest, weights, arcs, True)
    best = _ccscc(best, goal, v, shortest, weights, arcs)
    return _rest(best, goal, v, shortest, weights)
