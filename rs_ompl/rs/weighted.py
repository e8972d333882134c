"""Weighted exact steering: the path of least forward + ``reverse`` x backward + ``cusp`` x
gear changes over a candidate family (compiled with numba; unit radius in the start's frame).

The family (``docs/solver.md``, "Weighted steering"):

* CSC, all three pieces in one gear: 8 words (``k1, k3`` in L/R, gear +-), one solution each
  (the tangent line between the start's and the goal's circle);
* CCC, every gear pattern: 16 words, both solutions of each (the middle circle on either side
  of the line between the outer two): the Reeds-Shepp C|C|C, C|CC, CC|C and the one-gear
  L+R+L+, R+L+R+, L-R-L-, R-L-R- (Dubins' CCC, whose middle arc exceeds pi);
* the other Reeds-Shepp words, solved as in :mod:`rs_ompl.reference.exhaustive` (Reeds and
  Shepp's formulas on the goal moved by the three symmetries): CC|CC (both roots), C|CC|C,
  C|C90 S C, C S C90|C, C|C90 S C90|C: 28 words;

and the shortest path of the geometric kernel itself, which seeds the search: every candidate
costs at least its length, so a word whose cheapest conceivable cost (the shortest length,
times ``reverse`` if it only reverses, plus ``cusp`` per gear change it must make) cannot beat
the best so far is skipped unsolved; a shortest path that drives forward only, with no gear
change, is optimal at once. Tighter bounds (the straight and cusp arcs in closed form plus the
turn the outer arcs must make, :func:`rs_ompl.rs.weighted_words.turn_floor` and
:func:`~rs_ompl.rs.weighted_words.split_floor`) skip a word before its ``atan2``; a bound skips
only what the cost comparison would reject (``beaten``). Every other candidate is integrated in
closed form and dropped unless it reaches the goal.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .geometric import in_domain, relative_goal, solve_in_frame
from .jit import KERNEL_SOURCES
from .metrics import EMPTY_LENGTH
from .weighted_cusps import cusp_arc, other_words
from .weighted_words import (
    INF,
    NO_LENGTHS,
    NO_STEPS,
    ccc_words,
    cost_weights,
    csc_words,
    gear_changes,
    reaches,
    surely_reaches,
    word_cost,
)
from .words import COUNT, GEAR, INDEX, STEER

__all__ = ["cusp_arc", "weighted_many", "weighted_solve"]


# --- The search -------------------------------------------------------------------------------


@njit(cache=True)
def _seed(x0, y0, t0, x1, y1, t1, radius):
    """The geometric kernel's shortest path as ``(length, n, steers, gears, lengths)``, and
    ``(flip, goal, half)``: the goal the kernel solved for and the sine and cosine of half its
    heading, in the start's frame unless ``flip`` (:func:`rs_ompl.rs.geometric.solve_in_frame`).
    """
    k, code, length, l0, l1, l2, l3, l4, _, _, flip, goal, half = solve_in_frame(
        x0, y0, t0, x1, y1, t1, radius, True)
    f = 1 if flip else 0
    n = COUNT[k, code, f]
    ls = (l0, l1, l2, l3, l4)
    ix = INDEX[k, code, f]
    lengths = (ls[ix[0]], ls[ix[1]], ls[ix[2]], ls[ix[3]] if n > 3 else 0.0,
               ls[ix[4]] if n > 4 else 0.0)
    st = STEER[k, code, f]
    gr = GEAR[k, code, f]
    return ((length, n, (st[0], st[1], st[2], st[3], st[4]), (gr[0], gr[1], gr[2], gr[3], gr[4]),
             lengths), (flip, goal, half))


@njit(cache=True)
def _goal(x0, y0, t0, x1, y1, t1, radius, frame):
    """The goal in the start's frame and ``(sin, 1 - cos, 1 + cos)`` of its heading: the
    seed's (``frame`` from :func:`_seed`) unless the kernel solved from the goal."""
    flip, goal, half = frame
    if flip:
        goal = relative_goal(x0, y0, t0, x1, y1, t1, radius)
        half = (math.sin(0.5 * goal[2]), math.cos(0.5 * goal[2]))
    hs, hc = half
    return goal, (2.0 * hs * hc, 2.0 * hs * hs, 2.0 * hc * hc)


def _build_search(sources: int):
    """The compiled search; ``sources`` (:data:`rs_ompl.rs.jit.KERNEL_SOURCES`) is part of its
    cache key, because it takes in the kernel, the word table and the integrator of other
    files."""

    @njit(cache=True)
    def _search(x0, y0, t0, x1, y1, t1, radius, weights, seed):
        """The family's least cost at unit radius, ``(best, seeded, goal)``: ``seeded`` when the
        answer is the kernel's shortest path (``seed``), which needs no check; ``goal`` in the
        start's frame (zeros if the seed ended the search at once); ``sources`` makes part of
        its cache key (a closure variable), as in :func:`weighted_solve`."""
        frame = (True, (0.0, 0.0, 0.0), (0.0, 1.0))  # (flip, goal, half): none yet
        if seed and sources >= 0:
            (shortest, n, steers, gears, lengths), frame = _seed(x0, y0, t0, x1, y1, t1, radius)
            best = (word_cost(n, gears, lengths, weights[0], weights[1], weights[2], weights[3]),
                    n, steers, gears, lengths)
            done = best[0] <= word_cost(n, gears, lengths, 1.0, 0.0, weights[2], weights[3]) and \
                gear_changes(n, gears, lengths, weights[2], weights[3]) == 0
            # (the shortest path then costs its length, which no path undercuts)
        else:
            shortest, done, best = 0.0, False, (INF, 0, NO_STEPS, NO_STEPS, NO_LENGTHS)
        first, goal = best[0], (0.0, 0.0, 0.0)
        if not done:
            goal, v = _goal(x0, y0, t0, x1, y1, t1, radius, frame)
            best = csc_words(best, goal, v, shortest, weights)
            best = ccc_words(best, goal, v, shortest, weights)
            if shortest + weights[1] < best[0]:  # every other word changes gear at least once
                best = other_words(best, goal, v, shortest, weights)
        return best, seed and best[0] == first, goal  # (only a cheaper one replaces the seed)

    return _search


def _build(sources: int):
    """The compiled entry points, keyed by ``sources`` as :func:`_build_search`."""

    @njit(cache=True)
    def weighted_solve(x0, y0, t0, x1, y1, t1, radius, reverse, cusp, start_gear, seed=True):
        """The least-cost path of the family: ``(cost, n, steers, gears, lengths)``, cost and
        lengths in metres (NaN cost outside :mod:`rs_ompl.rs.domain`); ``steers`` +1 L, 0 S,
        -1 R.

        ``reverse`` >= 1 and ``cusp`` >= 0 (metres) are not checked here; ``start_gear`` +1,
        -1 or 0 is the gear the car arrives in (a first segment in the other gear is a cusp).
        ``seed=False`` searches the family alone, every word (for tests: without the kernel's
        shortest path, the family's own least cost).
        """
        if not in_domain(x0, y0, t0, x1, y1, t1, radius) or sources < 0:
            return (math.nan, 0, NO_STEPS, NO_STEPS, NO_LENGTHS)
        empty = EMPTY_LENGTH / radius
        # the search takes cheaper candidates unchecked, then checks the one it ends with
        # (:func:`reaches`, unless no arc of it is 0: :func:`surely_reaches`); if that one
        # misses the goal, it searches again checking each one
        # as it comes, as before: both give the same answer when the first one reaches (every
        # bound skips only what cannot beat the best, so an unchecked best skips no more than
        # the answer itself would)
        weights = cost_weights(reverse, cusp / radius, start_gear, empty, False)  # unit radius
        best, seeded, goal = search(x0, y0, t0, x1, y1, t1, radius, weights, seed)
        if not seeded and not (surely_reaches(best) or reaches(best, goal)):
            weights = cost_weights(reverse, cusp / radius, start_gear, empty, True)
            best = search(x0, y0, t0, x1, y1, t1, radius, weights, seed)[0]
        ls = best[4]
        return (best[0] * radius, best[1], best[2], best[3],
                (ls[0] * radius, ls[1] * radius, ls[2] * radius, ls[3] * radius,
                 ls[4] * radius))

    @njit(cache=True, parallel=True)
    def weighted_many(starts, goals, radius, n, reverse, cusp, start_gear):
        """Weighted costs (metres) of ``n`` pairs of ``(K, 3)`` start and goal rows (K = 1 or
        n); NaN outside the domain."""
        si = 1 if starts.shape[0] > 1 else 0
        gi = 1 if goals.shape[0] > 1 else 0
        out = np.empty(n)
        for i in prange(n):
            a = starts[i * si]
            b = goals[i * gi]
            out[i] = solve_pair(a[0], a[1], a[2], b[0], b[1], b[2], radius, reverse, cusp,
                                start_gear, True)[0]
        return out

    return weighted_solve, weighted_many


search = _build_search(KERNEL_SOURCES)
weighted_solve, weighted_many = _build(KERNEL_SOURCES)
# (module globals, resolved when compiled: plain Python in tests when patched)
solve_pair = weighted_solve  # the name weighted_many calls (a global: resolved when compiled)
