"""Exact nearest, k-nearest and near neighbours under the Reeds-Shepp metric, without
solving for every vertex: a grid over positions and a lower bound of the metric.

The shortest path between two poses is no shorter than the straight line between their
positions, nor than ``r |wrap(yaw1 - yaw0)|`` (the heading turns at most 1/r per metre); a
vertex whose bound exceeds the ``k``-th best distance found so far (nearest: ``k = 1``) or
the radius (near) cannot be a neighbour, and only the others are solved exactly. Those
passing it face a second bound before their solve, the lateral one (:func:`lateral_reach`):
a path of length ``L`` with curvature at most ``1/r`` ends no farther than
``r (1 - cos(L / r))`` (up to a quarter turn; beyond it, one metre per metre) from the line
through its start along the start's heading, in any gear, and, driven backwards, from the
line through its end; a vertex off either line by more than the reach of the bound's length
cannot be a neighbour either (measured: about a third of the solves remain). Each cell
keeps its vertices in ``HEADING_BINS`` lists by heading, so whole lists are skipped on the
heading bound too. Cells are visited in rings around the query's cell, nearest rings first,
until a ring's distance exceeds the best. Ties are broken by vertex index (the lower wins,
and comes first), as brute force over the vertices in index order does. Also a seeded
random number generator (SplitMix64)."""

from __future__ import annotations

import math

import numpy as np

from ..rs.angles import wrap_angle
from ..rs.geometric import distance_one
from .heap import heap_pop, heap_push
from .jitkey import kjit

# The bound is shrunk by this much (relative, plus this many turning radii absolute) so that
# rounding of the kernel's length (~1e-15 relative, angles clamped by 2e-15 rad) never puts
# it above the computed distance: exactness costs a few more solves, nothing else.
BOUND_SLACK = 1e-12
GOLDEN = np.uint64(0x9E3779B97F4A7C15)
HEADING_BINS = 8
BIN_WIDTH = 2.0 * math.pi / HEADING_BINS
# where the grid array keeps the box of occupied cells (see grid_of)
OCC_I_LO, OCC_I_HI, OCC_K_LO, OCC_K_HI = 5, 6, 7, 8


def grid_of(bounds, cell: float) -> np.ndarray:
    """The grid ``(x0, y0, 1 / cell, nx, ny, i_lo, i_hi, k_lo, k_hi)`` over ``bounds``
    ``(xmin, xmax, ymin, ymax)`` (its lists: ``nx * ny * HEADING_BINS``); the last four are
    the box of the cells holding a vertex (empty: ``nx, -1, ny, -1``), grown by
    :func:`insert`, so that the nearest search visits no ring of empty cells around it. Each
    tree gets its own copy (:func:`rs_ompl.compiled.kernel.new_tree`)."""
    xmin, xmax, ymin, ymax = (float(v) for v in bounds)
    nx = max(1, math.ceil((xmax - xmin) / cell))
    ny = max(1, math.ceil((ymax - ymin) / cell))
    return np.array([xmin, ymin, 1.0 / cell, nx, ny, nx, -1, ny, -1], dtype=float)


def lists_of(grid: np.ndarray) -> int:
    """How many vertex lists a grid has (cells times heading bins)."""
    return int(grid[3] * grid[4]) * HEADING_BINS


@kjit
def heading_bin(yaw):
    """The heading bin of a yaw in ``(-pi, pi]``."""
    return min(max(int((yaw + math.pi) / BIN_WIDTH), 0), HEADING_BINS - 1)


@kjit
def bin_gap(yaw, radius, h):
    """``radius`` times the least turn from ``yaw`` into heading bin ``h`` (a lower bound of
    the distance to any vertex in it), slightly shrunk as the bound is."""
    lo = -math.pi + h * BIN_WIDTH
    if lo <= yaw <= lo + BIN_WIDTH:
        return 0.0
    turn = min(abs(wrap_angle(yaw - lo)), abs(wrap_angle(yaw - lo - BIN_WIDTH)))
    return radius * turn * (1.0 - BOUND_SLACK) - BOUND_SLACK * radius


@kjit
def bin_gaps(yaw, radius):
    """:func:`bin_gap` of every heading bin, as a tuple (no array to allocate per query)."""
    return (bin_gap(yaw, radius, 0), bin_gap(yaw, radius, 1), bin_gap(yaw, radius, 2),
            bin_gap(yaw, radius, 3), bin_gap(yaw, radius, 4), bin_gap(yaw, radius, 5),
            bin_gap(yaw, radius, 6), bin_gap(yaw, radius, 7))


@kjit
def next_uniform(state):
    """A uniform number in ``[0, 1)`` from the SplitMix64 generator ``state`` (uint64[1])."""
    state[0] += GOLDEN
    z = state[0]
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    z = z ^ (z >> np.uint64(31))
    return float(z >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@kjit
def planar(dx, dy):
    """``hypot(dx, dy)`` within rounding (~1e-16 relative, far inside ``BOUND_SLACK``) at a
    fraction of libm's cost (it was a tenth of an iteration); libm's beyond ``1e150``."""
    e = math.sqrt(dx * dx + dy * dy)
    return e if e < 1e150 else math.hypot(dx, dy)


@kjit
def lower_bound(a, b, radius):
    """A lower bound of the Reeds-Shepp distance between poses ``a`` and ``b`` (metres)."""
    d = max(planar(b[0] - a[0], b[1] - a[1]), radius * abs(wrap_angle(b[2] - a[2])))
    return d - BOUND_SLACK * (d + radius)


@kjit
def lateral_reach(length, radius):
    """The farthest a path of ``length`` metres with curvature at most ``1 / radius`` gets from
    the line through its start along the start's heading, in any gear: ``|y(L)| <= int_0^L
    |sin theta(s)| ds`` with ``|theta(s)| <= s / radius``, i.e. ``radius (1 - cos(L /
    radius))`` up to a quarter turn and one metre per metre after it; the length is first
    grown as :func:`lower_bound` shrinks the bound (``inf`` stays ``inf``)."""
    length = length + BOUND_SLACK * (length + radius)
    if length <= 0.5 * math.pi * radius:
        return radius * (1.0 - math.cos(length / radius))
    return radius + (length - 0.5 * math.pi * radius)


@kjit
def beyond_reach(q, cq, sq, b, reach, radius):
    """Whether pose ``b`` lies farther than ``reach`` (a :func:`lateral_reach`) from the
    heading line of pose ``q`` (``cq, sq``: the cosine and sine of its yaw) or ``q`` from
    ``b``'s: then no path between them is as short as the length of that reach. The offsets
    are shrunk by ``BOUND_SLACK`` times the radius and ``q``'s coordinates (their rounding is
    ~1e-16 of those)."""
    dx, dy = b[0] - q[0], b[1] - q[1]
    slack = BOUND_SLACK * (radius + abs(q[0]) + abs(q[1]))
    if abs(dy * cq - dx * sq) - slack > reach:
        return True
    return abs(dy * math.cos(b[2]) - dx * math.sin(b[2])) - slack > reach


@kjit
def cell_xy(grid, x, y):
    """The cell ``(i, k)`` of a position (clamped to the grid)."""
    nx, ny = int(grid[3]), int(grid[4])
    i = min(max(int(math.floor((x - grid[0]) * grid[2])), 0), nx - 1)
    k = min(max(int(math.floor((y - grid[1]) * grid[2])), 0), ny - 1)
    return i, k


@kjit
def cell_gap(grid, i, k, x, y):
    """The distance from ``(x, y)`` to cell ``(i, k)`` (the border cells reach to infinity,
    so clamped positions are inside them)."""
    inv = 1.0 / grid[2]
    nx, ny = int(grid[3]), int(grid[4])
    lo_x = -math.inf if i == 0 else grid[0] + i * inv
    hi_x = math.inf if i == nx - 1 else grid[0] + (i + 1) * inv
    lo_y = -math.inf if k == 0 else grid[1] + k * inv
    hi_y = math.inf if k == ny - 1 else grid[1] + (k + 1) * inv
    dx = max(lo_x - x, 0.0, x - hi_x)
    dy = max(lo_y - y, 0.0, y - hi_y)
    return planar(dx, dy) * (1.0 - BOUND_SLACK)


@kjit
def insert(grid, head, nxt, poses, v):
    """Put vertex ``v`` (row of ``poses``) into its cell's list of its heading bin."""
    i, k = cell_xy(grid, poses[v, 0], poses[v, 1])
    c = (k * int(grid[3]) + i) * HEADING_BINS + heading_bin(poses[v, 2])
    nxt[v] = head[c]
    head[c] = v
    grid[OCC_I_LO], grid[OCC_I_HI] = min(grid[OCC_I_LO], i), max(grid[OCC_I_HI], i)
    grid[OCC_K_LO], grid[OCC_K_HI] = min(grid[OCC_K_LO], k), max(grid[OCC_K_HI], k)


@kjit
def nearest(grid, head, nxt, poses, q, radius, cand, cand_lb, counter):
    """The vertex nearest to pose ``q`` and its distance (``(-1, inf)`` when there is none):
    :func:`nearest_k` with ``k = 1``."""
    out, dist = np.empty(1, np.int64), np.empty(1)
    if nearest_k(grid, head, nxt, poses, q, radius, 1, out, dist, cand, cand_lb, counter) == 0:
        return -1, math.inf
    return out[0], dist[0]


@kjit
def nearest_k(grid, head, nxt, poses, q, radius, k, out, dist, cand, cand_lb, counter):
    """The ``k`` vertices nearest to pose ``q`` (fewer when the tree has fewer), written to
    ``out`` with their distances in ``dist``, sorted by distance then index (brute force's
    first ``k`` by ``(distance, index)``); their count.

    Ring by ring, the vertices whose bound does not exceed the ``k``-th best distance so far
    (infinite while fewer are found) are solved in increasing order of their bound (``cand``,
    ``cand_lb``: scratch of the tree's size, a heap), until the next bound exceeds it, save
    those beyond the lateral reach of it (:func:`beyond_reach`); ``counter[0]`` counts exact
    solves."""
    if k <= 0:
        return 0
    found, bound = 0, math.inf
    nx = int(grid[3])
    i_lo, i_hi = int(grid[OCC_I_LO]), int(grid[OCC_I_HI])
    k_lo, k_hi = int(grid[OCC_K_LO]), int(grid[OCC_K_HI])
    if i_hi < 0:
        return 0
    qi, qk = cell_xy(grid, q[0], q[1])
    cell = 1.0 / grid[2]
    gaps = bin_gaps(q[2], radius)
    cq, sq, reach = math.cos(q[2]), math.sin(q[2]), math.inf
    # rings nearer than the occupied box or beyond its far side hold no vertex: skipped, and
    # so are the cells of a ring outside it (the rest visited in the same order)
    first = max(i_lo - qi, qi - i_hi, k_lo - qk, qk - k_hi, 0)
    last = max(qi - i_lo, i_hi - qi, qk - k_lo, k_hi - qk)
    for ring in range(first, last + 1):
        if ring > 0 and (ring - 1) * cell * (1.0 - BOUND_SLACK) > bound:
            break
        m = 0
        for kk in range(max(qk - ring, k_lo), min(qk + ring, k_hi) + 1):
            if ring == 0 or kk == qk - ring or kk == qk + ring:  # the ring's edge rows
                i_from, i_to, step = max(qi - ring, i_lo), min(qi + ring, i_hi), 1
            else:  # its two sides
                i_from, i_to, step = qi - ring, qi + ring, 2 * ring
            for i in range(i_from, i_to + 1, step):
                if i < i_lo or i > i_hi or cell_gap(grid, i, kk, q[0], q[1]) > bound:
                    continue
                # an empty list is skipped before the call (a call costs its arrays'
                # reference counts, and most lists of a young tree are empty)
                for h in range(HEADING_BINS):
                    v = head[(kk * nx + i) * HEADING_BINS + h]
                    if v >= 0 and gaps[h] <= bound:
                        m = _bounded(v, nxt, poses, q, radius, bound, cand, cand_lb, m)
        while m > 0:  # the candidate of least bound next
            lb, v, m = heap_pop(cand_lb, cand, m)
            if lb > bound:
                break
            if beyond_reach(q, cq, sq, poses[v], reach, radius):
                continue
            counter[0] += 1
            d = distance_one(poses[v, 0], poses[v, 1], poses[v, 2], q[0], q[1], q[2], radius,
                             True)
            found = _keep(out, dist, found, k, v, d)
            if found == k and dist[k - 1] < bound:
                bound = dist[k - 1]
                reach = lateral_reach(bound, radius)
    return found


@kjit
def _bounded(v, nxt, poses, q, radius, bound, cand, cand_lb, m):
    """Push the vertices of one list (from vertex ``v``) whose bound is at most ``bound``
    onto the candidate heap of size ``m``; its new size."""
    while v >= 0:
        lb = lower_bound(q, poses[v], radius)
        if lb <= bound:
            m = heap_push(cand_lb, cand, m, lb, v)
        v = nxt[v]
    return m


@kjit
def _keep(out, dist, found, k, v, d):
    """Insert ``(d, v)`` into the sorted best ``found`` of at most ``k``; the new count."""
    if found == k and (d > dist[k - 1] or (d == dist[k - 1] and v > out[k - 1])):
        return found
    j = found if found < k else k - 1
    while j > 0 and (dist[j - 1] > d or (dist[j - 1] == d and out[j - 1] > v)):
        out[j], dist[j] = out[j - 1], dist[j - 1]
        j -= 1
    out[j], dist[j] = v, d
    return min(found + 1, k)


@kjit
def near(grid, head, nxt, poses, q, radius, r, out, dist, counter):
    """The vertices within Reeds-Shepp distance ``r`` of ``q`` (``<= r``, OMPL's nearestR),
    written to ``out`` with their distances in ``dist``, sorted by distance then index; their
    count (at most ``out.size``: the caller sizes it to the tree). The lists are walked here,
    not in a function per list: each call of a compiled function costs an atomic reference
    count increment and decrement per array it takes (measured: a tenth of an iteration)."""
    nx = int(grid[3])
    i0, k0 = cell_xy(grid, q[0] - r, q[1] - r)
    i1, k1 = cell_xy(grid, q[0] + r, q[1] + r)
    gaps = bin_gaps(q[2], radius)
    cq, sq, reach = math.cos(q[2]), math.sin(q[2]), lateral_reach(r, radius)
    n = 0
    for k in range(k0, k1 + 1):
        for i in range(i0, i1 + 1):
            if cell_gap(grid, i, k, q[0], q[1]) > r:
                continue
            for h in range(HEADING_BINS):
                v = head[(k * nx + i) * HEADING_BINS + h] if gaps[h] <= r else -1
                while v >= 0:
                    if lower_bound(q, poses[v], radius) <= r and not beyond_reach(
                            q, cq, sq, poses[v], reach, radius):
                        counter[0] += 1
                        d = distance_one(poses[v, 0], poses[v, 1], poses[v, 2], q[0], q[1],
                                         q[2], radius, True)
                        if d <= r:
                            n = _sorted_insert(out, dist, n, v, d)
                    v = nxt[v]
    return n


@kjit
def _sorted_insert(out, dist, n, v, d):
    """Insert ``(d, v)`` into the ``n`` pairs sorted by (distance, index); the new count."""
    j = n
    while j > 0 and (dist[j - 1] > d or (dist[j - 1] == d and out[j - 1] > v)):
        out[j], dist[j] = out[j - 1], dist[j - 1]
        j -= 1
    out[j], dist[j] = v, d
    return n + 1
