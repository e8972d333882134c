"""Weighted steering's reach checks (issue 15 item 1, its speed): the search takes candidates
unchecked and integrates only the word it ends with, and not even that one when no arc of it
is 0 (``surely_reaches``). On ill-conditioned goals (inner tangents with ``d^2 - 4`` next to 0,
CCC with ``d`` next to 4, coincident circles, C|CC|C borders, goals a hair from the start at
1e6 m) every word with all arcs above 0 reaches, some with an arc at 0 do not, and the kernel's
answers are bit for bit those of the search that checks every candidate."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit

from rs_ompl.reference.cases import in_frame, near_duplicate_pairs, random_pairs, structured_goals
from rs_ompl.rs import weighted, weighted_words
from rs_ompl.rs.metrics import EMPTY_LENGTH

COSTS = ((2.0, 0.0), (5.0, 20.0), (1.0, 3.0), (1.0, 1.0))


def ill_goals(rng, n):
    """Goals (start frame, unit radius) whose circles of steer ``k1`` (start) and ``k3``
    (goal) are ``c + eps`` apart, ``c`` in 0, 2, 4, 6, sqrt 20 (the families' borders), ``eps``
    log-uniform in +-(1e-16, 1e-2) or 0; headings partly 0, +-pi/2, pi; reflected at random."""
    centres = np.array([0.0, 2.0, 4.0, 6.0, math.sqrt(20.0)])
    eps = np.exp(rng.uniform(math.log(1e-16), math.log(1e-2), n)) * rng.choice([-1, 1], n)
    eps[rng.random(n) < 0.1] = 0.0
    mag = np.abs(centres[rng.integers(len(centres), size=n)] + eps)
    ang = rng.uniform(-math.pi, math.pi, n)
    phi = rng.uniform(-math.pi, math.pi, n)
    special = rng.random(n) < 0.2
    phi[special] = rng.choice([0.0, math.pi / 2, -math.pi / 2, math.pi], special.sum())
    k1, k3 = rng.choice([-1.0, 1.0], n), rng.choice([-1.0, 1.0], n)
    x = mag * np.cos(ang) + k3 * np.sin(phi)  # start circle (0, k1), goal circle
    y = mag * np.sin(ang) + k1 - k3 * np.cos(phi)  # (x - k3 sin phi, y + k3 cos phi)
    for flip, axis in ((rng.random(n) < 0.5, 0), (rng.random(n) < 0.5, 1)):
        (x if axis == 0 else y)[flip] *= -1.0  # a time flip or a reflection
        phi[flip] *= -1.0
    return np.column_stack([x, y, phi])


def _pairs():
    rng = np.random.default_rng(43)
    a1, b1 = near_duplicate_pairs(rng, 6000)
    a2, _ = random_pairs(rng, 6000, 10.0)
    a2[3000:, :2] += rng.uniform(1e4, 1e6, (3000, 2))
    b2 = in_frame(a2, ill_goals(rng, 6000))
    a3, _ = random_pairs(rng, 2000, 10.0)
    d = np.exp(rng.uniform(math.log(1e-12), math.log(1e-1), 2000))
    ang = rng.uniform(-math.pi, math.pi, 2000)
    b3 = in_frame(a3, np.column_stack([d * np.cos(ang), d * np.sin(ang),
                                       rng.uniform(-1, 1, 2000) * d]))
    g4 = structured_goals()[::2]
    return (np.vstack([a1, a2, a3, np.zeros_like(g4)]), np.vstack([b1, b2, b3, g4]))


@njit  # (not cached: it takes in the kernel of other files, see rs_ompl.rs.jit)
def _unchecked_ends(a, b, reverse, cusp, start_gear):
    """Per pair: (not seeded, surely_reaches, reaches) of the word the unchecked search ends
    with, and the kernel's answer against the search that checks every candidate (equal)."""
    n = a.shape[0]
    out = np.zeros((n, 4), np.bool_)
    for i in range(n):
        x0, y0, t0, x1, y1, t1 = a[i, 0], a[i, 1], a[i, 2], b[i, 0], b[i, 1], b[i, 2]
        loose = weighted_words.cost_weights(reverse, cusp, start_gear, EMPTY_LENGTH, False)
        best, seeded, goal = weighted.search(x0, y0, t0, x1, y1, t1, 1.0, loose, True)
        out[i, 0] = not seeded
        out[i, 1] = weighted_words.surely_reaches(best)
        out[i, 2] = weighted_words.reaches(best, goal)
        strict = weighted_words.cost_weights(reverse, cusp, start_gear, EMPTY_LENGTH, True)
        want = weighted.search(x0, y0, t0, x1, y1, t1, 1.0, strict, True)[0]
        got = weighted.weighted_solve(x0, y0, t0, x1, y1, t1, 1.0, reverse, cusp, start_gear)
        same = got[0] == want[0] and got[1] == want[1]
        for j in range(5):
            same = same and got[2][j] == want[2][j] and got[3][j] == want[3][j] and \
                got[4][j] == want[4][j]
        out[i, 3] = same
    return out


@pytest.fixture(scope="module")
def ends():
    a, b = _pairs()
    return {(c, g): _unchecked_ends(a, b, c[0], c[1], g) for c in COSTS for g in (0, 1)}


def test_a_word_with_no_arc_at_0_reaches(ends):
    """``surely_reaches`` admits only words that reach: none of 4 x 2 x 25,000 ends misses."""
    for key, out in ends.items():
        ended, sure, hit = out[:, 0], out[:, 1], out[:, 2]
        assert not (ended & sure & ~hit).any(), (key, np.flatnonzero(ended & sure & ~hit)[:5])
        assert (ended & sure).sum() > 0.9 * ended.sum(), key  # it spares most checks


def test_words_with_an_arc_at_0_may_miss(ends):
    """Some ends with an arc moved to 0 miss the goal (a forward C S C or a C C C between
    poses a hair apart at 1e6 m, reverse 2 or 5): those must still be checked."""
    missed = sum(int((out[:, 0] & ~out[:, 1] & ~out[:, 2]).sum()) for out in ends.values())
    assert missed > 0


def test_the_kernel_answers_as_the_search_that_checks_every_word(ends):
    """Bit for bit (cost, word, gears, lengths) on every pair, cost and start gear."""
    for key, out in ends.items():
        assert out[:, 3].all(), (key, np.flatnonzero(~out[:, 3])[:5])
