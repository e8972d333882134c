"""Shared test helpers: pose generators and OMPL's own Reeds-Shepp distance as a yardstick."""

from __future__ import annotations

import math

import numpy as np

from rs_ompl.ompl_plugin.compat import ob

THETAS = (0.0, math.pi, -math.pi, math.pi / 2, -math.pi / 2, math.pi / 3, -math.pi / 3,
          2 * math.pi / 3, -2 * math.pi / 3, -2 * math.atan(0.5), 2 * math.atan(0.5))


def ompl_distances(starts: np.ndarray, goals: np.ndarray, radius: float) -> np.ndarray:
    """OMPL's ``ReedsSheppStateSpace(radius).distance`` for each row pair."""
    space = ob.ReedsSheppStateSpace(radius)
    a, b = ob.State(space), ob.State(space)
    out = np.empty(len(starts))
    for i, (s, g) in enumerate(zip(starts, goals, strict=True)):
        a().setX(float(s[0]))
        a().setY(float(s[1]))
        a().setYaw(float(s[2]))
        b().setX(float(g[0]))
        b().setY(float(g[1]))
        b().setYaw(float(g[2]))
        out[i] = space.distance(a(), b())
    return out


def random_pairs(rng: np.random.Generator, n: int, scale: float) -> tuple[np.ndarray, np.ndarray]:
    """``n`` random start/goal pairs with positions in ``[-scale, scale]^2``, any heading."""
    def poses():
        return np.column_stack([
            rng.uniform(-scale, scale, n), rng.uniform(-scale, scale, n),
            rng.uniform(-math.pi, math.pi, n),
        ])
    return poses(), poses()


def structured_goals() -> np.ndarray:
    """Goals from the origin on the special sets of the paper and the numeric extremes.

    The Delta lines of each theta, the special headings, goal = start, tiny and huge distances.
    """
    rows = [(0.0, 0.0, 0.0)]
    radii = np.concatenate([np.geomspace(1e-9, 1e-3, 7), np.linspace(0.1, 6.0, 25),
                            np.geomspace(1e3, 1e6, 4)])
    for theta in THETAS + tuple(np.linspace(-math.pi, math.pi, 13)):
        c, s = math.cos(theta / 2), math.sin(theta / 2)
        for r in radii:
            for sign in (1.0, -1.0):
                rows.append((-sign * r * s, sign * r * c, theta))  # on Delta_theta
                rows.append((sign * r * c, sign * r * s, theta))  # on Delta_perp_theta
            for ang in np.linspace(-math.pi, math.pi, 8, endpoint=False):
                rows.append((r * math.cos(ang), r * math.sin(ang), theta))
    return np.array(rows)


def border_goals(rng: np.random.Generator, n: int) -> np.ndarray:
    """Goals reached by random Reeds-Shepp words whose pieces sit on family borders.

    Piece lengths are drawn among 0, 1e-12, pi/2, pi/3, pi, 2 and uniform values, so goals
    fall where one family turns into another (a piece vanishes, an arc reaches pi/2, ...).
    """
    from rs_ompl.rs.exhaustive import WORDS
    from rs_ompl.rs.path import Segment, advance

    specials = np.array([0.0, 1e-12, math.pi / 2, math.pi / 3, math.pi, 2.0, 1e-7])
    rows = []
    for _ in range(n):
        steps = WORDS[rng.integers(len(WORDS))][4]
        pose = (0.0, 0.0, 0.0)
        for steer, gear in steps:
            special = rng.random() < 0.6
            length = specials[rng.integers(len(specials))] if special else rng.uniform(0, 3)
            pose = advance(pose, Segment(steer, gear, float(length)), float(length), 1.0)
        rows.append((pose[0], pose[1], math.remainder(pose[2], 2 * math.pi)))
    return np.array(rows)
