"""An independent exhaustive Reeds-Shepp reference: all 48 words, vectorised with numpy.

This is the yardstick for the geometric solver and shares none of its candidate logic: it
follows Reeds and Shepp (1990) instead of the paper. Nine base words are solved in closed form
for a goal ``(x, y, phi)`` (unit radius, start at the origin, heading 0), and each is carried to
the other words by the three classic symmetries, applied to the goal before solving:

* timeflip (all gears flipped):     goal ``(-x, y, -phi)``
* reflect (L and R swapped):        goal ``(x, -y, -phi)``
* backwards (segments reversed):    goal ``(x cos phi + y sin phi, x sin phi - y cos phi, phi)``

9 bases x {id, timeflip, reflect, both} = 36 words, plus backwards of the three asymmetric
bases (C|CC, CCSC with L and with R) x 4 = 12: 48 words. Every candidate is integrated and
dropped unless it reaches the goal (to 1e-10 relative), so the reference never returns a
path that is shorter because it is wrong.
"""

from __future__ import annotations

import math

import numpy as np

from .path import STEER_SIGN, Path, Segment, normalize_angle, normalize_angles

HALF_PI = 0.5 * math.pi
TWO_PI = 2.0 * math.pi
_TOL = 1e-12
# A candidate must end within END_TOL * max(|goal position|, |goal heading|) plus rounding
# (ROUNDING per unit of path length) of the goal, at unit radius: relative, so that a word that
# misses a tiny goal by a tiny absolute amount is still rejected.
END_TOL = 1e-10
ROUNDING = 1e-15

# Base words: (steer, gear, length source); the source is "t", "u", "v" or a constant.
_BASES = {
    "LSL": (("L", 1, "t"), ("S", 1, "u"), ("L", 1, "v")),
    "LSR": (("L", 1, "t"), ("S", 1, "u"), ("R", 1, "v")),
    "L|R|L": (("L", 1, "t"), ("R", -1, "u"), ("L", 1, "v")),
    "L|RL": (("L", 1, "t"), ("R", -1, "u"), ("L", -1, "v")),
    "LR|LR": (("L", 1, "t"), ("R", 1, "u"), ("L", -1, "u"), ("R", -1, "v")),
    "L|RL|R": (("L", 1, "t"), ("R", -1, "u"), ("L", -1, "u"), ("R", 1, "v")),
    "L|R90SL": (("L", 1, "t"), ("R", -1, HALF_PI), ("S", -1, "u"), ("L", -1, "v")),
    "L|R90SR": (("L", 1, "t"), ("R", -1, HALF_PI), ("S", -1, "u"), ("R", -1, "v")),
    "L|R90SL90|R": (
        ("L", 1, "t"), ("R", -1, HALF_PI), ("S", -1, "u"), ("L", -1, HALF_PI), ("R", 1, "v"),
    ),
}
_ASYMMETRIC = ("L|RL", "L|R90SL", "L|R90SR")


def _wrap(a):
    r = np.mod(a, TWO_PI)
    return np.where(r > TWO_PI - 1e-12, 0.0, r)


def _centres(x, y, phi):
    sp, cp = np.sin(phi), np.cos(phi)
    return (x - sp, y + cp), (x + sp, y - cp)


def _solve_base(name, x, y, phi):
    """Closed-form (t, u, v) of a base word; NaN where it does not exist."""
    (lx, ly), (rx, ry) = _centres(x, y, phi)
    nan = np.full_like(x, np.nan)
    # Vectors from the start's left circle centre (0, 1) to the goal's circle centres.
    ldx, ldy = lx, ly - 1.0
    rdx, rdy = rx, ry - 1.0
    dl2 = ldx**2 + ldy**2
    dr2 = rdx**2 + rdy**2
    al = np.arctan2(ldy, ldx)
    ar = np.arctan2(rdy, rdx)
    with np.errstate(invalid="ignore"):
        if name == "LSL":
            u = np.sqrt(dl2)
            t = _wrap(al)
            return t, u, _wrap(phi - t)
        if name == "LSR":
            ok = dr2 >= 4.0 - _TOL
            u = np.sqrt(np.maximum(dr2 - 4.0, 0.0))
            t = _wrap(ar + np.arctan2(2.0, u))
            return np.where(ok, t, nan), u, _wrap(t - phi)
        if name in ("L|R|L", "L|RL"):
            ok = dl2 <= 16.0 + _TOL
            u = 2.0 * np.arcsin(np.minimum(np.sqrt(dl2) / 4.0, 1.0))
            t = _wrap(al - 0.5 * u - math.pi)
            v = _wrap(phi - t - u) if name == "L|R|L" else _wrap(t + u - phi)
            return np.where(ok, t, nan), u, v
        if name == "LR|LR":
            # d = 2 |1 - 2 cos u|: try both roots, keep the shorter valid one.
            d = np.sqrt(dr2)
            best = None
            for cu, shift, ok in (
                (0.5 + d / 4.0, HALF_PI, d <= 2.0 + _TOL),
                (0.5 - d / 4.0, -HALF_PI, d <= 6.0 + _TOL),
            ):
                u = np.arccos(np.clip(cu, -1.0, 1.0))
                t = _wrap(ar + shift + u)
                v = _wrap(phi - t + 2.0 * u)
                total = np.where(ok & _ends_ok(name, t, u, v, x, y, phi), t + 2 * u + v, np.inf)
                cand = (total, t, u, v)
                if best is None:
                    best = cand
                else:
                    take = cand[0] < best[0]
                    best = tuple(np.where(take, c, b) for c, b in zip(cand, best, strict=True))
            t = np.where(np.isfinite(best[0]), best[1], nan)
            return t, best[2], best[3]
        if name == "L|RL|R":
            ok = (dr2 >= 4.0 - _TOL) & (dr2 <= 20.0 + _TOL)
            cu = np.clip((20.0 - dr2) / 16.0, 0.0, 1.0)
            u = np.arccos(cu)
            t = _wrap(ar + HALF_PI + np.arctan2(np.sin(u), 2.0 - cu))
            return np.where(ok, t, nan), u, _wrap(t - phi)
        if name == "L|R90SL":
            ok = dl2 >= 8.0 - _TOL
            u = np.maximum(np.sqrt(np.maximum(dl2 - 4.0, 0.0)) - 2.0, 0.0)
            t = _wrap(al + np.arctan2(2.0, 2.0 + u) + HALF_PI)
            return np.where(ok, t, nan), u, _wrap(t + HALF_PI - phi)
        if name == "L|R90SR":
            d = np.sqrt(dr2)
            ok = d >= 2.0 - _TOL
            t = _wrap(ar + HALF_PI)
            return np.where(ok, t, nan), np.maximum(d - 2.0, 0.0), _wrap(phi - t - HALF_PI)
        if name == "L|R90SL90|R":
            ok = dr2 >= 20.0 - _TOL
            u = np.maximum(np.sqrt(np.maximum(dr2 - 4.0, 0.0)) - 4.0, 0.0)
            t = _wrap(ar + np.arctan2(2.0, 4.0 + u) + HALF_PI)
            return np.where(ok, t, nan), u, _wrap(t - phi)
    raise KeyError(name)


def _segments_of(name, t, u, v):
    """The base word's segment lengths as a list of arrays."""
    src = {"t": t, "u": u, "v": v}
    return [src[s] if isinstance(s, str) else np.full_like(t, s) for _, _, s in _BASES[name]]


def _end_of(steps, lengths):
    """Integrate ``steps`` ((steer, gear) pairs) with array ``lengths`` from the origin."""
    x = np.zeros_like(lengths[0])
    y = np.zeros_like(x)
    h = np.zeros_like(x)
    for (steer, gear), s in zip(steps, lengths, strict=True):
        k = STEER_SIGN[steer]
        if k == 0:
            x = x + gear * s * np.cos(h)
            y = y + gear * s * np.sin(h)
        else:
            h1 = h + gear * k * s
            x = x + k * (np.sin(h1) - np.sin(h))
            y = y - k * (np.cos(h1) - np.cos(h))
            h = h1
    return x, y, h


def _reaches(end, x, y, phi, total):
    """Whether integrated ends ``end = (x, y, h)`` reach the goals (see END_TOL)."""
    ex, ey, eh = end
    tol = END_TOL * np.maximum(np.hypot(x, y), np.abs(phi)) + ROUNDING * (1.0 + total)
    dh = np.abs(np.mod(eh - phi + math.pi, TWO_PI) - math.pi)
    return (np.hypot(ex - x, ey - y) <= tol) & (dh <= tol)


def _ends_ok(name, t, u, v, x, y, phi):
    steps = [(st, g) for st, g, _ in _BASES[name]]
    segs = _segments_of(name, t, u, v)
    return _reaches(_end_of(steps, segs), x, y, phi, np.sum(segs, axis=0))


def _build_words():
    words = []
    for name, base in _BASES.items():
        for timeflip in (False, True):
            for reflect in (False, True):
                backs = (False, True) if name in _ASYMMETRIC else (False,)
                for backwards in backs:
                    swap = {"L": "R", "R": "L", "S": "S"} if reflect else {}
                    steps = [(swap.get(st, st), -g if timeflip else g) for st, g, _ in base]
                    if backwards:
                        steps = steps[::-1]
                    words.append((name, timeflip, reflect, backwards, tuple(steps)))
    return tuple(words)


WORDS = _build_words()
assert len(WORDS) == 48
WORD_NAMES = tuple(" ".join(f"{s}{'+' if g > 0 else '-'}" for s, g in w[4]) for w in WORDS)


def solve_unit(goals: np.ndarray):
    """Shortest of the 48 words for each unit-radius goal (rows ``(x, y, phi)``, start at 0).

    Returns ``(length, word_index, segment_lengths)``; ``segment_lengths`` is ``(N, 5)``,
    padded with zeros.
    """
    goals = np.atleast_2d(np.asarray(goals, dtype=float))
    x0, y0, p0 = goals[:, 0], goals[:, 1], goals[:, 2]
    n = goals.shape[0]
    best = np.full(n, np.inf)
    best_word = np.full(n, -1)
    best_seg = np.zeros((n, 5))
    for i, (name, timeflip, reflect, backwards, steps) in enumerate(WORDS):
        x, y, p = x0, y0, p0
        if backwards:
            x, y = x * np.cos(p) + y * np.sin(p), x * np.sin(p) - y * np.cos(p)
        if timeflip:
            x, p = -x, -p
        if reflect:
            y, p = -y, -p
        t, u, v = _solve_base(name, x, y, p)
        segs = _segments_of(name, t, u, v)
        if backwards:
            segs = segs[::-1]
        total = np.sum(segs, axis=0)
        ok = np.isfinite(total)
        end = _end_of(steps, [np.where(ok, s, 0.0) for s in segs])
        ok &= _reaches(end, x0, y0, p0, np.where(ok, total, 0.0))
        take = ok & (total < best)
        best = np.where(take, total, best)
        best_word = np.where(take, i, best_word)
        for j, s in enumerate(segs):
            best_seg[:, j] = np.where(take, s, best_seg[:, j])
    return best, best_word, best_seg


def shortest_path(start, goal, turning_radius: float = 1.0) -> Path:
    """The exhaustive reference's shortest path (same conventions as ``rs_ompl.shortest_path``)."""
    from .validate import as_pose, as_radius

    x0, y0, t0 = as_pose(start, "start")
    x1, y1, t1 = as_pose(goal, "goal")
    r = as_radius(turning_radius)
    c, s = math.cos(t0), math.sin(t0)
    dx, dy = x1 - x0, y1 - y0
    local = np.array([[(c * dx + s * dy) / r, (-s * dx + c * dy) / r, normalize_angle(t1 - t0)]])
    _, word, seg = solve_unit(local)
    steps = WORDS[int(word[0])][4]
    segments = tuple(
        Segment(st, g, float(seg[0, j]) * r) for j, (st, g) in enumerate(steps)
    )
    return Path((x0, y0, normalize_angle(t0)), (x1, y1, normalize_angle(t1)), r, segments)


def lengths(starts, goals, turning_radius: float = 1.0) -> np.ndarray:
    """Exhaustive optimal lengths (metres) for ``(N, 3)`` arrays of start and goal poses."""
    a = np.atleast_2d(np.asarray(starts, dtype=float))
    b = np.atleast_2d(np.asarray(goals, dtype=float))
    a, b = np.broadcast_arrays(a, b)
    c, s = np.cos(a[:, 2]), np.sin(a[:, 2])
    dx, dy = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    phi = normalize_angles(b[:, 2] - a[:, 2])
    local = np.stack(
        [(c * dx + s * dy) / turning_radius, (-s * dx + c * dy) / turning_radius, phi], axis=1
    )
    return solve_unit(local)[0] * turning_radius
