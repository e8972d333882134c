"""The lower bounds that let weighted steering skip words (issue 15 item 1, its speed): they
never change an answer. The compiled kernel is compared with the same search run as plain
Python with every bound switched off (``beaten`` always False), and the bounds themselves with
brute force."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba.core.registry import CPUDispatcher

from rs_ompl.reference.cases import near_duplicate_pairs, random_pairs, structured_goals
from rs_ompl.rs import weighted, weighted_cusps, weighted_words

COSTS = ((2.0, 0.0), (1.0, 3.0), (5.0, 0.5), (1.5, 2.0))


def _as_python(monkeypatch, module):
    """Every compiled function ``module`` calls runs as plain Python (its ``py_func``)."""
    for name, value in list(vars(module).items()):
        if isinstance(value, CPUDispatcher):
            monkeypatch.setattr(module, name, value.py_func)


def _pairs(n):
    rng = np.random.default_rng(29)
    a1, b1 = random_pairs(rng, n, 5.0)
    a2, _ = random_pairs(rng, n, 5.0)  # goals within 3 m, as a planner asks
    ang, d = rng.uniform(-math.pi, math.pi, n), rng.uniform(0.0, 3.0, n)
    b2 = np.column_stack([a2[:, 0] + d * np.cos(ang), a2[:, 1] + d * np.sin(ang),
                          rng.uniform(-math.pi, math.pi, n)])
    a3, b3 = near_duplicate_pairs(rng, n // 4)
    far = rng.uniform(1e4, 1e6, (n // 4, 2))
    a4, b4 = random_pairs(rng, n // 4, 4.0)
    a4[:, :2] += far
    b4[:, :2] += far
    tiny = structured_goals()  # goals within 1e-3 radii, where acos and sqrt are ill-conditioned
    tiny = tiny[np.hypot(tiny[:, 0], tiny[:, 1]) < 1e-3][::5]
    return np.vstack([a1, a2, a3, a4, np.zeros_like(tiny)]), np.vstack([b1, b2, b3, b4, tiny])


@pytest.mark.parametrize("start_gear", [0, 1])
def test_bounds_change_no_answer(monkeypatch, start_gear):
    """On 1,300 pairs per cost (random, goals within 3 m, nearly identical, 1e6 m away, goals
    within 1e-3 radii), the
    compiled kernel (bounds on) and the unbounded search (plain Python) agree: the same cost
    to rounding, and the same word unless two words tie."""
    a, b = _pairs(400)
    compiled = {c: [weighted.weighted_solve(*a[i], *b[i], 1.3, *c, start_gear)
                    for i in range(len(a))] for c in COSTS}
    for module in (weighted, weighted_words, weighted_cusps):
        _as_python(monkeypatch, module)
    unbounded = weighted.weighted_solve  # (now its py_func)
    for module in (weighted_words, weighted_cusps):
        monkeypatch.setattr(module, "beaten", lambda bound, best: False)
    for c in COSTS:
        for i in range(len(a)):
            got = compiled[c][i]
            want = unbounded(*a[i], *b[i], 1.3, *c, start_gear)
            scale = 1e-12 * (1.0 + want[0])
            assert got[0] == pytest.approx(want[0], rel=1e-12, abs=1e-12), (c, i)
            if abs(got[0] - want[0]) <= scale and got[1:4] != want[1:4]:
                continue  # a tie: either word
            assert got[1:4] == want[1:4], (c, i)


# Goals about 3e-8 radii away where C|CC|C's acos is ill-conditioned: its words undercut the
# shortest length by 3.6e-9, beyond BOUND_ABS (the SHORTEST_SLACK of split_floor keeps them).
UNDERCUT = (((-31.103678622274224, -44.97778538770775, 0.1283379607161641),
             (-31.1036786222772, -44.97778538770813, 0.1283379607171642), 8.940396512002735e-08),
            ((-43.588348242614494, 13.964793331925172, 1.1336726543339877),
             (-43.58834824261492, 13.964793331924266, 1.1336726543349878), 2.1900044757816314e-07),
            ((-34.056407927443985, 48.58532441389791, 3.0743190644194733),
             (-34.05640792744199, 48.58532441389777, 3.0743190644194733), 8.940496565301714e-08))


@pytest.mark.parametrize(("start", "goal", "cost"), UNDERCUT)
def test_words_that_undercut_the_shortest_length_are_kept(start, goal, cost):
    """Where a word of the family is shorter than the kernel's shortest length (rounding in an
    ill-conditioned closed form), a bound built on that length skips nothing: the cheapest such
    word wins, as without the bounds (a C|CC|C at reverse 2; the cost of the kernel before the
    bounds, 21897ce)."""
    c, n, steers, gears, lengths = weighted.weighted_solve(*start, *goal, 1.0, 2.0, 0.0, 0)
    assert n == 4 and gears == (1, -1, -1, 1, 0)
    assert c == cost


def test_turn_floor_is_the_least_turn():
    """The least t + u of arcs in [0, 2 pi) turning ``a`` (sum or difference), by brute force
    on a grid of arcs; 0 a hair below a full turn."""
    arcs = np.linspace(0.0, 2 * math.pi, 721)[:-1]
    t, u = np.meshgrid(arcs, arcs)
    t, u = t.ravel(), u.ravel()
    for a in np.linspace(-3 * math.pi, 3 * math.pi, 73):  # multiples of the grid's step
        for same, turned in ((True, t + u - a), (False, t - u - a)):
            hits = np.abs(np.remainder(turned + math.pi, 2 * math.pi) - math.pi) < 1e-9
            floor = weighted_words.turn_floor(a, same)
            assert floor == pytest.approx((t + u)[hits].min(), abs=1e-9), (a, same)
    assert weighted_words.turn_floor(-1e-10, True) == 0.0


def test_split_floor_and_beaten():
    """forward + reverse backward of the cheapest split against brute force; ``beaten`` keeps
    whatever lies within its margin of the best."""
    rng = np.random.default_rng(31)
    for _ in range(300):
        f0, b0, e, length = rng.uniform(0, 3, 4)
        r = rng.uniform(1, 5)
        best = math.inf
        for ef in np.linspace(0.0, e, 21):  # the free part split between the gears
            for extra in np.linspace(0.0, 6.0, 121):  # either gear lengthened to `length`
                for fwd, bwd in ((f0 + ef + extra, b0 + e - ef), (f0 + ef, b0 + e - ef + extra)):
                    if fwd + bwd >= length - 1e-12:
                        best = min(best, fwd + r * bwd)
        floor = weighted_words.split_floor(f0, b0, e, length, r)
        assert floor <= best + 1e-9
        assert floor >= best - 0.06 * r
    assert weighted_words.beaten(2.0, 1.0)
    assert not weighted_words.beaten(1.0 + 1e-10, 1.0)
    assert not weighted_words.beaten(1.0, 1.0)
    assert not weighted_words.beaten(1.0, math.inf)
