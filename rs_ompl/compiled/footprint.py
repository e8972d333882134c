"""Compiled footprint and motion checks: the world's separating-axis test, three-way.

A pose is valid when its padded footprint lies inside the bounds and FCL finds no collision
(:class:`rs_ompl.world.World`). :func:`pose_flag` answers that without FCL wherever it can:

* ``FREE``: the footprint's centre is farther than its circumradius from every obstacle and
  from the outside of the bounds (the clearance grid below), or an axis separates the
  footprint from every convex piece near it by more than ``CLEAR_MARGIN`` (the meshes' faces
  projected on the plane among them: the pre-filter's ``CLEAR``): valid;
* ``OUTSIDE``: a corner leaves the bounds (the pre-filter's own test): invalid;
* ``HIT``: some solid piece (not a mesh's face, whose heights are not compared) overlaps the
  footprint by at least ``HIT_MARGIN`` on every separating axis
  (:func:`rs_ompl.world.prefilter.separated` with the margin negated): by the separating-axis
  theorem they intersect that deeply, and FCL reports the collision: invalid;
* ``UNSURE``: the rest (a mesh's face met, contacts within the margins, degenerate pieces):
  FCL decides.

The pieces are registered in the cells of a grid over the bounds (``CELL`` metres; each
piece in the cells within the footprint's circumradius of its box), so a pose costs a few
separating-axis tests however many obstacles the scene has. Most poses cost less: poses are
binned into voxels (the grid's cells times ``HEADING_BINS`` headings); a pose moves no body
point more than ``delta`` (half the cell's diagonal plus the reach of the body times half a
bin) from where it is at its voxel's centre, so the footprint there grown by ``delta`` is a
superset of the pose's footprint and the one shrunk by ``delta`` a subset. A voxel whose
grown footprint is ``FREE``, or whose shrunk footprint is ``HIT`` or has a corner ``delta``
outside the bounds, settles every pose in it; each voxel is settled on its first visit and
remembered (``voxels``: 0 not visited, ``VOXEL_FREE``, ``OUTSIDE``, ``HIT`` or ``MIXED``; a
free voxel has its own code, as ``FREE`` is 0). :func:`motion_check` reads a settled voxel
inline and tests a pose of a mixed voxel by one call (a call taking :class:`Obstacles` costs
an atomic reference count per array when its callees may raise: most of a pose's cost).

:func:`motion_check` tests the very poses
:class:`rs_ompl.ompl_plugin.motion_validator.ReedsSheppMotionValidator` tests (the rows of
:func:`rs_ompl.rs.path.sample_segments`, each computed from the same knot by the same closed
form), coarse to fine (every 16th, then the rows between...) so a collision anywhere is found
early; a curve it solves itself (``SOLVE``) has its end tested before the solve, as OMPL's
validators do. ``UNSURE`` poses without an answer in the table of FCL's answers are handed back
(``PENDING``) for FCL to answer in one batch.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..rs.angles import wrap_angle
from ..rs.path import advance_jit, row_offset, segment_rows
from ..rs.sampling import curve_word
from ..world.collision import CLEAR_MARGIN
from ..world.prefilter import bin_boxes, boxes_meet, separated
from .jitkey import kjit

FREE, OUTSIDE, HIT, UNSURE = 0, 1, 2, 3
INVALID, VALID, PENDING = 0, 1, 2
# word_check's count for "solve the shortest word first"
SOLVE = -1
# A piece overlapping the footprint by at least this much (metres) on every separating axis
# is a collision without asking FCL: its convex-box tests (GJK) have tolerances of ~1e-6 m,
# far below this; tests/test_compiled.py checks HIT against FCL on poses around obstacles.
HIT_MARGIN = 1e-4
# Cell side (metres) of the grid, its most cells, heading bins of the voxels and most voxels.
CELL = 0.15
MAX_CELLS = 1 << 20
HEADING_BINS = 128
MAX_VOXELS = 1 << 25
# voxel codes besides 0 (not visited), OUTSIDE and HIT: free, and mixed (each pose tested)
VOXEL_FREE = 4
MIXED = 5
# Room for FCL's answers within one iteration (grown when full), and most poses per pause.
KNOWN_CAP = 4096
PENDING_CAP = 1024
# grid: x0, y0, 1 / cell, nx, ny, heading bins, delta (see the module docstring)
GX, GY, GINV, GNX, GNY, GBINS, GDELTA = range(7)


class Obstacles(NamedTuple):
    """The world as the compiled checks see it (see :attr:`World.prefilter_arrays`), with
    ``solid`` (pieces whose HIT can be trusted: positive area, no degenerate edge, not a
    mesh's face), the ``grid`` (see ``GX``...), its cells' pieces in compressed rows ``start
    (nx ny + 1,)``, ``items``, and the ``voxels``' flags (filled as they are visited)."""

    body: np.ndarray
    bounds: np.ndarray
    verts: np.ndarray
    normals: np.ndarray
    counts: np.ndarray
    boxes: np.ndarray
    solid: np.ndarray
    grid: np.ndarray
    start: np.ndarray
    items: np.ndarray
    voxels: np.ndarray


class FclTable(NamedTuple):
    """FCL's answers within one iteration (``known`` poses, ``hit`` 1 = collides) and the
    poses waiting for one (``pending``); ``n = [known, pending]`` counts."""

    known: np.ndarray
    hit: np.ndarray
    pending: np.ndarray
    n: np.ndarray


def fcl_table(known: int = KNOWN_CAP) -> FclTable:
    """An empty table with room for ``known`` answers."""
    return FclTable(np.zeros((known, 3)), np.zeros(known, np.int8),
                    np.zeros((PENDING_CAP, 3)), np.zeros(2, np.int64))


def answer_pending(table: FclTable, collides) -> tuple[FclTable, int]:
    """FCL's answers (``collides(pose) -> bool``; ``None``: every pose collides) for the poses
    waiting in ``table`` (stops at a collision: one is enough to refuse the motion); the table
    (grown when its room is short) and the number of FCL calls made."""
    known = int(table.n[0])
    if known + int(table.n[1]) > table.known.shape[0]:  # room for every answer
        table = grown_table(table, 2 * (known + int(table.n[1])))
    calls = 0
    for pose in table.pending[:int(table.n[1])]:
        hit = True if collides is None else bool(collides(pose))
        calls += 1
        table.known[known] = pose
        table.hit[known] = hit
        known += 1
        if hit:
            break
    table.n[0] = known
    table.n[1] = 0
    return table, calls


def grown_table(table: FclTable, known: int) -> FclTable:
    """``table`` with room for ``known`` answers (the answers and counts kept)."""
    bigger = fcl_table(known)
    bigger.known[:table.known.shape[0]] = table.known
    bigger.hit[:table.hit.shape[0]] = table.hit
    bigger.pending[:] = table.pending
    bigger.n[:] = table.n
    return bigger


def obstacles(body, bounds, verts, normals, counts, boxes, mesh_from: int) -> Obstacles:
    """:class:`Obstacles` from the pre-filter's arrays (:attr:`World.prefilter_arrays`; pieces
    ``mesh_from`` on are meshes' faces)."""
    body = np.asarray(body, dtype=float)
    bounds = np.asarray(bounds, dtype=float)
    verts = np.ascontiguousarray(verts, dtype=float).reshape(-1, 4, 2)
    normals = np.ascontiguousarray(normals, dtype=float).reshape(-1, 4, 2)
    counts = np.asarray(counts, dtype=np.int64)
    boxes = np.asarray(boxes, dtype=float).reshape(-1, 4)
    solid = np.zeros(len(counts), np.bool_)
    for j, n in enumerate(counts):
        v = verts[j, :n]
        area = 0.5 * np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1])
        solid[j] = abs(area) > 0.0 and bool(np.all(np.hypot(*normals[j, :n].T) > 0.5)) and \
            j < mesh_from
    xmin, xmax, ymin, ymax = bounds
    area = (xmax - xmin) * (ymax - ymin)
    cell = max(CELL, math.sqrt(area / MAX_CELLS), math.sqrt(area * HEADING_BINS / MAX_VOXELS))
    nx = max(1, math.ceil((xmax - xmin) / cell))
    ny = max(1, math.ceil((ymax - ymin) / cell))
    front, rear, half = body
    rounding = 1e-9 * (1.0 + float(np.abs(bounds).max()))
    delta = (cell / math.sqrt(2.0) + math.hypot(max(front, rear), half) * math.pi / HEADING_BINS
             + rounding)
    reach = (math.hypot(0.5 * (front + rear) + delta, half + delta) + CLEAR_MARGIN + rounding)
    grown = boxes + np.array([-reach, reach, -reach, reach])
    start, items = bin_boxes(grown, np.array([xmin, ymin]), cell, nx, ny)  # cell i * ny + k
    grid = np.array([xmin, ymin, 1.0 / cell, nx, ny, HEADING_BINS, delta])
    return Obstacles(body, bounds, verts, normals, counts, boxes, solid, grid,
                     start, items, np.zeros(nx * ny * HEADING_BINS, np.uint8))


@kjit
def _cell(grid, x, y):
    nx, ny = int(grid[GNX]), int(grid[GNY])
    i = min(max(int(math.floor((x - grid[GX]) * grid[GINV])), 0), nx - 1)
    k = min(max(int(math.floor((y - grid[GY]) * grid[GINV])), 0), ny - 1)
    return i * ny + k  # the layout of rs_ompl.world.prefilter.bin_boxes


@kjit
def pose_flag(obs, x, y, yaw, margin, hit_margin):
    """``FREE``, ``OUTSIDE``, ``HIT`` or ``UNSURE`` (see the module docstring) of one pose."""
    return _flag(obs, x, y, yaw, 0.0, margin, hit_margin)


@kjit
def _flag(obs, x, y, yaw, grow, margin, hit_margin):
    """:func:`pose_flag` of the footprint grown by ``grow`` metres on every side for ``FREE``
    and ``UNSURE``, shrunk by ``grow`` for ``HIT``, and with corners ``grow`` beyond the
    bounds for ``OUTSIDE`` (``grow = 0``: the pose itself)."""
    c, s = math.cos(yaw), math.sin(yaw)
    front, rear, half = obs.body[0], obs.body[1], obs.body[2]
    b = obs.bounds
    outside = False
    lo_x = lo_y = math.inf
    hi_x = hi_y = -math.inf
    for lx, ly in ((-rear, -half), (front, -half), (front, half), (-rear, half)):
        px = x + c * lx - s * ly
        py = y + s * lx + c * ly
        if not (b[0] + grow <= px <= b[1] - grow and b[2] + grow <= py <= b[3] - grow):
            outside = True
            if not (b[0] - grow <= px <= b[1] + grow and b[2] - grow <= py <= b[3] + grow):
                return OUTSIDE
        lo_x, hi_x = min(lo_x, px), max(hi_x, px)
        lo_y, hi_y = min(lo_y, py), max(hi_y, py)
    extent = (lo_x - grow, hi_x + grow, lo_y - grow, hi_y + grow)  # (a tuple: no allocation)
    m = 0.5 * (front - rear)
    hl, hw = 0.5 * (front + rear), half
    cx, cy = x + c * m, y + s * m
    cell = _cell(obs.grid, cx, cy)
    unsure = outside
    for t in range(obs.start[cell], obs.start[cell + 1]):
        j = obs.items[t]
        if boxes_meet(extent, obs.boxes[j], margin) and not separated(
                cx, cy, c, s, hl + grow, hw + grow, obs.verts[j], obs.normals[j], obs.counts[j],
                margin):
            if obs.solid[j] and hl > grow and hw > grow and not separated(
                    cx, cy, c, s, hl - grow, hw - grow, obs.verts[j], obs.normals[j],
                    obs.counts[j], -hit_margin):
                return HIT
            unsure = True
    return UNSURE if unsure else FREE


@kjit
def voxel_index(x, y, yaw, x0, y0, inv, nx, ny, bins):
    """The voxel of a pose (yaw in ``(-pi, pi]``) on a grid at ``(x0, y0)`` of ``1 / inv``
    metre cells, ``nx`` by ``ny``, ``bins`` headings; -1 outside the grid."""
    fi, fk = (x - x0) * inv, (y - y0) * inv
    if not (0.0 <= fi < nx and 0.0 <= fk < ny):
        return -1
    h = min(int((yaw + math.pi) / (2.0 * math.pi / bins)), bins - 1)
    return (int(fk) * nx + int(fi)) * bins + h


@kjit
def fast_flag(obs, x, y, yaw):
    """:func:`pose_flag` through the pose's voxel: its settled flag when it has one (see the
    module docstring), else the pose's own test."""
    g = obs.grid
    nx, ny, bins = int(g[GNX]), int(g[GNY]), int(g[GBINS])
    v = voxel_index(x, y, yaw, g[GX], g[GY], g[GINV], nx, ny, bins)
    if v < 0:
        return pose_flag(obs, x, y, yaw, CLEAR_MARGIN, HIT_MARGIN)
    flag = obs.voxels[v]
    if flag == 0:
        cell, width = 1.0 / g[GINV], 2.0 * math.pi / bins
        h, i, k = v % bins, (v // bins) % nx, v // (bins * nx)
        flag = _flag(obs, g[GX] + (i + 0.5) * cell, g[GY] + (k + 0.5) * cell,
                     -math.pi + (h + 0.5) * width, g[GDELTA], CLEAR_MARGIN, HIT_MARGIN)
        flag = MIXED if flag == UNSURE else VOXEL_FREE if flag == FREE else flag
        obs.voxels[v] = flag
    if flag == VOXEL_FREE:
        return FREE
    if flag != MIXED:
        return flag
    return pose_flag(obs, x, y, yaw, CLEAR_MARGIN, HIT_MARGIN)


@kjit
def _known(table, x, y, h):
    """FCL's answer for a pose (1 collides, 0 free) or -1 when it was not asked."""
    for i in range(table.n[0]):
        if table.known[i, 0] == x and table.known[i, 1] == y and table.known[i, 2] == h:
            return table.hit[i]
    return -1


@kjit
def _wait_for(table, x, y, h):
    p = table.n[1]
    if p < table.pending.shape[0]:
        table.pending[p, 0], table.pending[p, 1], table.pending[p, 2] = x, y, h
        table.n[1] = p + 1


@kjit
def row_check(obs, x, y, h, table):
    """One pose of a motion: ``VALID``, ``INVALID`` or ``PENDING`` (FCL's answer is needed:
    the pose is added to ``table.pending``)."""
    return settle(fast_flag(obs, x, y, h), x, y, h, table)


@kjit
def settle(flag, x, y, h, table):
    """:func:`row_check` of a pose whose flag is known: FCL's answer in the table for an
    ``UNSURE`` one, else ``PENDING``."""
    if flag == FREE:
        return VALID
    if flag != UNSURE:
        return INVALID
    known = _known(table, x, y, h)
    if known == 1:
        return INVALID
    if known == 0:
        return VALID
    _wait_for(table, x, y, h)
    return PENDING


class Workspace(NamedTuple):
    """Scratch of :func:`motion_check` (allocated once: allocation is a large share of a
    check): a word's ``steer``, ``gear``, ``seg`` (5 each), ``knots (5, 3)`` and ``last (6,)``
    (the last row of each segment)."""

    steer: np.ndarray
    gear: np.ndarray
    seg: np.ndarray
    knots: np.ndarray
    last: np.ndarray


def workspace() -> Workspace:
    return Workspace(np.zeros(5, np.int64), np.zeros(5, np.int64), np.zeros(5),
                     np.zeros((5, 3)), np.zeros(6, np.int64))


@kjit
def motion_check(obs, a, b, radius, step, table, counter, work, start_valid=False):
    """``VALID``, ``INVALID`` or ``PENDING`` for the shortest curve from pose ``a`` to ``b``
    sampled every ``step`` metres or less (the motion validator's rows, both ends included;
    see the module docstring); ``counter[0]`` counts the poses tested. ``PENDING``: no pose
    is invalid, but some wait for FCL (in ``table.pending``). ``work``: a :class:`Workspace`.
    ``start_valid``: ``a`` is known valid (a vertex of the caller's tree), so its row is not
    tested (the answer is the same: a valid pose never makes a motion invalid; the test, or
    the FCL call it may need, is saved)."""
    return word_check(obs, a, b, radius, step, table, counter, work, SOLVE, start_valid)


@kjit
def word_check(obs, a, b, radius, step, table, counter, work, count, start_valid=False):
    """:func:`motion_check` of the curve from ``a`` to ``b`` made of the first ``count``
    segments of ``work.steer``, ``work.gear``, ``work.seg`` (metres) (e.g. the weighted
    steering's word, :mod:`rs_ompl.compiled.curve_check`), or of the shortest curve, solved
    here after its end is found not invalid, when ``count`` is ``SOLVE`` (the planner's
    kernels call this directly: a call taking :class:`Obstacles` costs reference counts)."""
    steer, gear, seg, knots, last = work.steer, work.gear, work.seg, work.knots, work.last
    end, count_solved = VALID, count == SOLVE
    if count_solved:  # the end first (module docstring)
        counter[0] += 1
        end = _row_answer(obs, b[0], b[1], wrap_angle(b[2]), table)
        if end == INVALID:
            return INVALID
        count = curve_word(a[0], a[1], a[2], b[0], b[1], b[2], radius, steer, gear, seg)
        if count == 0:  # outside the solver's domain: no curve to drive
            return INVALID
    last[0] = 0
    x, y, h = a[0], a[1], wrap_angle(a[2])
    for i in range(count):
        knots[i, 0], knots[i, 1], knots[i, 2] = x, y, h
        last[i + 1] = last[i] + segment_rows(seg[i], step)
        x, y, h = advance_jit(x, y, h, steer[i], gear[i], seg[i], radius)
    rows = last[count] + 1
    waiting = end == PENDING
    stride = 16
    skip = 16 if start_valid and rows > 1 else 0  # row 0 (a itself) tested first, or never
    while stride >= 1:
        for r in range(skip if stride == 16 else stride, rows, 16 if stride == 16 else 2 * stride):
            if r == rows - 1 and count_solved:
                continue  # the end, tested first
            counter[0] += 1
            if r == rows - 1:
                px, py, ph = b[0], b[1], wrap_angle(b[2])
            elif r == 0:
                px, py, ph = a[0], a[1], wrap_angle(a[2])
            else:
                i = 0
                while last[i + 1] < r:
                    i += 1
                n = last[i + 1] - last[i]
                px, py, ph = advance_jit(knots[i, 0], knots[i, 1], knots[i, 2], steer[i],
                                         gear[i], row_offset(seg[i], n, r - last[i]), radius)
                ph = wrap_angle(ph)
            ok = _row_answer(obs, px, py, ph, table)
            if ok == INVALID:
                return INVALID
            waiting = waiting or ok == PENDING
        stride //= 2
    return PENDING if waiting else VALID


@kjit(inline="always")
def _row_answer(obs, px, py, ph, table):
    """``VALID``, ``INVALID`` or ``PENDING`` of one pose of a motion (inlined: a settled
    voxel is read here, without a call taking :class:`Obstacles`)."""
    g = obs.grid
    v = voxel_index(px, py, ph, g[GX], g[GY], g[GINV], int(g[GNX]), int(g[GNY]), int(g[GBINS]))
    code = obs.voxels[v] if v >= 0 else 0
    if code == VOXEL_FREE:
        return VALID
    if code == OUTSIDE or code == HIT:
        return INVALID
    # a mixed voxel: the pose's own test (pose_flag), called directly
    flag = _flag(obs, px, py, ph, 0.0, CLEAR_MARGIN, HIT_MARGIN) if code == MIXED \
        else fast_flag(obs, px, py, ph)
    return settle(flag, px, py, ph, table)
