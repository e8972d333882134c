"""Equation (12) of the paper, as written: the switching parameters ``(theta0, psi_s)`` of a
goal in Q1- for the case beta = pi/2, from the goal alone.

With the start at the origin (heading 0, unit radius) and ``lambda0 = 1``, equation (6) at the
start and at the goal gives (12)::

    |sin(-theta0)| + |psi_s| = 1
    |sin(theta_f - theta0)| - sin(theta0) y_f - cos(theta0) x_f + psi_s = 1

and the rule after it excludes false roots: ``chi_s = cos(theta0) >= 0`` requires
``psi_s >= 0`` and ``phi_s = -sin(theta0) <= 0``; ``chi_s <= 0`` requires ``psi_s <= 0``. In each
region of the signs of ``sin(theta0)`` and ``sin(theta_f - theta0)`` the second equation is
``A cos(theta0) + B sin(theta0) = C``, solved in closed form; a root counts only where the
signs it assumed hold.
"""

from __future__ import annotations

import math

_TOL = 1e-12  # a root on a sign border belongs to both regions


def _roots(a: float, b: float, c: float) -> list[float]:
    """The angles t with ``a cos t + b sin t = c``."""
    r = math.hypot(a, b)
    if r == 0.0 or abs(c) > r * (1.0 + _TOL):
        return []
    base = math.atan2(b, a)
    spread = math.acos(max(-1.0, min(1.0, c / r)))
    return [base + spread, base - spread] if spread > 0.0 else [base]


def switching_parameters(x: float, y: float, theta: float) -> list[tuple[float, float]]:
    """All ``(theta0, psi_s)`` solving (12) for the goal ``(x, y, theta)`` (unit radius, Q1-,
    ``theta`` in ``[-pi, 0]``) that pass the paper's sign rule, ``theta0`` in ``(-pi, pi]``."""
    out = []
    sf, cf = math.sin(theta), math.cos(theta)
    for upper in (True, False):  # chi_s >= 0 (psi_s = 1 - |sin|) or chi_s <= 0
        for s1 in (1.0, -1.0):  # sign of sin(theta_f - theta0)
            for s2 in (1.0, -1.0):  # sign of sin(theta0)
                e = 1.0 if upper else -1.0  # sign of psi_s
                # s1 sin(tf - t0) - sin(t0) y - cos(t0) x + e (1 - s2 sin t0) = 1
                a = s1 * sf - x
                b = -s1 * cf - y - e * s2
                for t0 in _roots(a, b, 1.0 - e):
                    t0 = math.remainder(t0, 2.0 * math.pi)
                    st, ct = math.sin(t0), math.cos(t0)
                    psi = e * (1.0 - abs(st))
                    if (s2 * st < -_TOL or s1 * math.sin(theta - t0) < -_TOL
                            or (upper and (ct < -_TOL or st < -_TOL))
                            or (not upper and ct > _TOL)):
                        continue
                    if not any(abs(t0 - o[0]) < 1e-9 for o in out):
                        out.append((t0, psi))
    return out
