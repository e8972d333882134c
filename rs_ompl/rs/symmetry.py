"""Table II of the paper: the symmetries that bring any goal into Q1-, and back.

The start is the origin with heading 0 and the turning radius is 1. For a goal
``(x, y, theta)`` with ``theta`` in ``[-pi, 0]`` the paper splits the plane by the lines

    Delta_theta:      x cos(theta/2) + y sin(theta/2) = 0
    Delta_perp_theta: y cos(theta/2) - x sin(theta/2) = 0

Write ``u = x cos(theta/2) + y sin(theta/2)`` and ``w = -x sin(theta/2) + y cos(theta/2)``
(coordinates in a frame turned by ``theta/2``); Q1- is ``u >= 0, w >= 0``.

Three operations on words change the end pose but keep the length (derived in
``docs/solver.md``; in our steering notation):

* ``lr(w)``: swap L and R.                 End pose ``(x, -y, -theta)``.
* ``-(w)``: swap + and -, and L and R.     End pose ``(-x, -y, theta)``: ``(u, w) -> (-u, -w)``.
  (The paper's ``-(w)`` only swaps the signs; its letters name the angular velocity, which a
  gear change with the same steering would flip, hence the extra L/R swap in our notation.)
* ``reverse(w)``: segments in reverse order. End pose ``(x cos theta + y sin theta,
  x sin theta - y cos theta, theta)``, the mirror image in Delta_perp: ``(u, w) -> (u, -w)``.

All three are involutions and commute, so the word for the original goal is obtained by applying
to the Q1- word the same operations that brought the goal into Q1-.

Table II, as used here (``theta <= 0``; for ``theta > 0`` first apply ``lr``):

    quadrant   u    w    word
    Q1-        >=0  >=0  w
    Q4-        >=0  <0   reverse(w)
    Q2-        <0   <0   -(w)
    Q3-        <0   >=0  -(reverse(w))
"""

from __future__ import annotations

import math

from numba import njit

from .path import Segment

LR = 1  # bit flags of a transform code
MINUS = 2
REVERSE = 4


@njit(cache=True, inline="always")
def reduce_to_q1(x: float, y: float, theta: float):
    """Step 1 of Section IV: map a unit-radius goal into Q1- with theta in ``[-pi, 0]``.

    ``theta`` must already be in ``(-pi, pi]``. Returns ``(x', y', theta', code, sin(theta'/2),
    cos(theta'/2))``, ``code`` a bit set of ``LR``, ``MINUS``, ``REVERSE`` (the half angle is
    needed anyway, and gives the circle centres without cancellation).
    """
    code = 0
    if theta > 0.0:
        y = -y
        theta = -theta
        code |= LR
    c = math.cos(0.5 * theta)
    s = math.sin(0.5 * theta)
    u = x * c + y * s
    w = -x * s + y * c
    if u < 0.0:
        code |= MINUS
        if w >= 0.0:
            code |= REVERSE
    elif w < 0.0:
        code |= REVERSE
    u = abs(u)
    w = abs(w)
    return u * c - w * s, u * s + w * c, theta, code, s, c


_SWAP = {"L": "R", "R": "L", "S": "S"}


def apply_transform(segments: list[Segment], code: int) -> list[Segment]:
    """Step 3 of Section IV: map a Q1- word back with the operations of ``code``."""
    out = segments
    if code & LR:
        out = [Segment(_SWAP[s.steer], s.gear, s.length) for s in out]
    if code & MINUS:
        out = [Segment(_SWAP[s.steer], -s.gear, s.length) for s in out]
    if code & REVERSE:
        out = out[::-1]
    return out


def transform_name(code: int) -> str:
    """The Table II name of a transform code, in the paper's notation, e.g. ``-(lr(w))``."""
    word = "w"
    if code & LR:
        word = f"lr({word})"
    if code & REVERSE:
        word = f"reverse({word})"
    if code & MINUS:
        word = f"-({word})"
    return word
