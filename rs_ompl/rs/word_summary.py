"""Weighted costs of the *shortest* words: the penalty on top of the shortest word.

The pattern OMPL's users are given (a custom objective over OMPL's ReedsSheppStateSpace)
pays ``forward + reverse * backward + cusp * gear changes`` of the shortest word between two
states without changing which word is driven. :func:`shortest_word_cost` is that cost for
one pair (the objective of OMPL's space in :func:`rs_ompl.plan`). :func:`weighted_summaries`
gives, for many pairs, the cost of the *least-cost* path (the weighted steering function)
and the gears of its first and last non-empty segments (for the gear-aware optimizer).
Where two words tie in length, OMPL's curve may be the other one (a cost difference only at
such ties).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .geometric import solve
from .jit import KERNEL_SOURCES
from .metrics import EMPTY_LENGTH
from .weighted import weighted_solve
from .words import COUNT as _COUNT
from .words import GEAR as _GEAR
from .words import INDEX as _INDEX


def _build_split(sources: int):
    """The compiled gear count; ``sources`` (:data:`rs_ompl.rs.jit.KERNEL_SOURCES`) keys its
    cache, because it takes in the solver of another file."""

    @njit(cache=True)
    def split_one(x0, y0, t0, x1, y1, t1, radius):
        """``(forward, backward, gear changes, first gear, last gear)`` of the shortest word
        (metres; gears +1 / -1); NaN lengths outside the domain."""
        k, code, _, l0, l1, l2, l3, l4, _, _, flip = solve(x0, y0, t0, x1, y1, t1, radius,
                                                           True)
        if k == 0 or sources < 0:  # (sources is never negative)
            return np.nan, np.nan, 0, 0, 0
        f = 1 if flip else 0
        lengths = (l0, l1, l2, l3, l4)
        forward = backward = 0.0
        cusps = g0 = gl = 0
        for s in range(_COUNT[k, code, f]):
            length = lengths[_INDEX[k, code, f, s]] * radius
            g = _GEAR[k, code, f, s]
            if g > 0:
                forward += length
            else:
                backward += length
            if length > EMPTY_LENGTH:  # residue pieces change no gear (as path_cost)
                if gl != 0 and g != gl:
                    cusps += 1
                if g0 == 0:
                    g0 = g
                gl = g
        return forward, backward, cusps, g0, gl

    return split_one


# shortest_split(x0, y0, t0, x1, y1, t1, radius) -> (forward m, backward m, gear changes,
# first gear, last gear) of the shortest word, compiled (the compiled planner prices its
# edges with it). A module global, so that the kernels below that call it stay cacheable (a
# compiled function in a closure cell would make numba compile them in every process).
shortest_split = _build_split(KERNEL_SOURCES)


def _build_kernels(sources: int):
    """The compiled kernels; ``sources`` (:data:`rs_ompl.rs.jit.KERNEL_SOURCES`) keys their
    cache, because they take in the solver of another file."""

    @njit(cache=True)
    def summary_one(x0, y0, t0, x1, y1, t1, radius, reverse, cusp):
        """``(cost, first gear, last gear)`` of the shortest word; NaN cost outside the
        domain."""
        forward, backward, cusps, g0, gl = shortest_split(x0, y0, t0, x1, y1, t1, radius)
        return forward + reverse * backward + cusp * cusps, g0, gl

    @njit(cache=True)
    def weighted_kernel(starts, goals, radius, reverse, cusp, start_gear):
        n = starts.shape[0] if sources >= 0 else 0  # (sources keys the cache: never < 0)
        cost = np.empty(n)
        first = np.zeros(n, np.int64)
        last = np.zeros(n, np.int64)
        for i in range(n):
            a, b = starts[i], goals[i]
            c, count, _, gears, lengths = weighted_solve(a[0], a[1], a[2], b[0], b[1], b[2],
                                                         radius, reverse, cusp, start_gear)
            cost[i] = c
            for s in range(count):
                if lengths[s] > EMPTY_LENGTH:
                    if first[i] == 0:
                        first[i] = gears[s]
                    last[i] = gears[s]
        return cost, first, last

    return summary_one, weighted_kernel


_summary_one, _weighted = _build_kernels(KERNEL_SOURCES)


def shortest_word_cost(start, goal, turning_radius: float, reverse: float = 1.0,
                       cusp: float = 0.0) -> float:
    """Weighted cost (metres) of the shortest path from ``start`` to ``goal`` (valid poses:
    callers pass a planner's states)."""
    return _summary_one(*map(float, start), *map(float, goal), float(turning_radius),
                        float(reverse), float(cusp))[0]


def weighted_summaries(starts: np.ndarray, goals: np.ndarray, turning_radius: float,
                       reverse: float, cusp: float, start_gear: int = 0):
    """``(cost, first_gear, last_gear)`` of the least-cost path of each row pair (the weighted
    steering function, :func:`rs_ompl.shortest_path` with ``cost``), arriving at the start
    in ``start_gear`` (+1, -1; 0: none): a first segment in the other gear pays the cusp."""
    a = np.ascontiguousarray(starts, dtype=float).reshape(-1, 3)
    b = np.ascontiguousarray(goals, dtype=float).reshape(-1, 3)
    return _weighted(a, b, float(turning_radius), float(reverse), float(cusp), int(start_gear))
