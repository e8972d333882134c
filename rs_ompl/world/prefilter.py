"""The compiled pre-filter of the world check: footprints far from every obstacle are cleared
without FCL.

The obstacles are kept as convex pieces (the polygons' triangles, the boxes and the meshes'
faces projected on the plane) with their edge normals and bounding boxes, binned in a
uniform grid over the bounds (CSR tables), so a footprint is tested only against the pieces
of the cells it overlaps: a world of 10^5 pieces costs a batch of footprints what one of a
hundred did (the pieces list was scanned whole for every batch).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

# Pose flags.
CLEAR, OUTSIDE, NEAR = 0, 1, 2
# Most grid cells (the cell side grows until the bounds need at most this many).
MAX_CELLS = 1 << 20


@dataclass(frozen=True)
class Pieces:
    """Convex pieces: ``verts (M, 4, 2)`` (triangles use 3), unit edge normals ``(M, 4, 2)``
    (zero for a degenerate edge: no axis, it separates nothing), vertex ``counts (M,)``,
    bounding ``boxes (M, 4)`` (xmin, xmax, ymin, ymax), ``mesh_from``: pieces ``mesh_from``
    on are the meshes' faces projected on the plane (separated from them, a footprint is
    apart from the mesh whatever its heights; overlapping one, it may pass above or below),
    and the grid: ``origin (2,)``, ``cell`` (m), ``shape`` ``(nx, ny)``, ``start (nx * ny +
    1,)`` and ``items``: the pieces of cell ``k`` are ``items[start[k]:start[k + 1]]``."""

    verts: np.ndarray
    normals: np.ndarray
    counts: np.ndarray
    boxes: np.ndarray
    mesh_from: int
    origin: np.ndarray
    cell: float
    shape: tuple[int, int]
    start: np.ndarray
    items: np.ndarray

    def tables(self) -> tuple:
        """The arguments of :func:`flags_kernel` after ``poses, body, bounds``."""
        return (self.verts, self.normals, self.counts, self.boxes, self.origin, self.cell,
                self.shape[0], self.shape[1], self.start, self.items)


def make_pieces(triangles: np.ndarray, quads: np.ndarray, mesh_faces: np.ndarray,
                bounds, cell: float) -> Pieces:
    """:class:`Pieces` of ``triangles (T, 3, 2)`` and convex ``quads (Q, 4, 2)``, all
    counter-clockwise, and the meshes' faces projected on the plane ``(F, 3, 2)`` (either
    orientation, degenerate ones too), with a grid of side at least ``cell`` metres over
    ``bounds``."""
    groups = [(np.asarray(triangles, float).reshape(-1, 3, 2), 3),
              (np.asarray(quads, float).reshape(-1, 4, 2), 4),
              (np.asarray(mesh_faces, float).reshape(-1, 3, 2), 3)]
    m = sum(len(g) for g, _ in groups)
    mesh_from = m - len(groups[2][0])
    verts, nxt = np.zeros((m, 4, 2)), np.zeros((m, 4, 2))  # a triangle's 4th edge: no normal
    counts = np.empty(m, np.int64)
    at = 0
    for g, k in groups:
        verts[at:at + len(g), :k] = g
        nxt[at:at + len(g), :k] = np.roll(g, -1, axis=1)
        counts[at:at + len(g)] = k
        at += len(g)
    edge = nxt - verts
    norm = np.hypot(edge[..., 0], edge[..., 1])
    normals = np.zeros_like(verts)
    good = norm > 0.0
    normals[good] = np.stack([edge[..., 1], -edge[..., 0]], axis=-1)[good] / norm[good, None]
    used = np.arange(4)[None, :] < counts[:, None]
    xs = np.where(used, verts[..., 0], np.nan)
    ys = np.where(used, verts[..., 1], np.nan)
    boxes = (np.column_stack([np.nanmin(xs, 1), np.nanmax(xs, 1), np.nanmin(ys, 1),
                              np.nanmax(ys, 1)]) if m else np.zeros((0, 4)))
    xmin, xmax, ymin, ymax = (float(b) for b in bounds)
    side = max(cell, math.sqrt((xmax - xmin) * (ymax - ymin) / MAX_CELLS))
    nx = max(1, math.ceil((xmax - xmin) / side))
    ny = max(1, math.ceil((ymax - ymin) / side))
    origin = np.array([xmin, ymin])
    start, items = bin_boxes(boxes, origin, side, nx, ny)
    return Pieces(verts, normals, counts, boxes, mesh_from, origin, side, (nx, ny), start, items)


@njit(cache=True)
def _cell_range(lo, hi, origin, side, n):
    """The cells ``[a, b]`` that the interval ``[lo, hi]`` overlaps, clipped to ``[0, n-1]``."""
    a = min(max((lo - origin) / side, 0.0), n - 1.0)
    b = min(max((hi - origin) / side, 0.0), n - 1.0)
    return int(math.floor(a)), int(math.floor(b))


@njit(cache=True)
def bin_boxes(boxes, origin, side, nx, ny):
    """CSR tables ``start (nx ny + 1,)``, ``items`` of the boxes ``(M, 4)`` (xmin, xmax, ymin,
    ymax) of each cell of the grid at ``origin`` with ``side`` metre cells: box ``j`` is in
    every cell ``ix * ny + iy`` it overlaps, the cells' items in box order."""
    count = np.zeros(nx * ny + 1, np.int64)
    for j in range(boxes.shape[0]):
        x0, x1 = _cell_range(boxes[j, 0], boxes[j, 1], origin[0], side, nx)
        y0, y1 = _cell_range(boxes[j, 2], boxes[j, 3], origin[1], side, ny)
        for ix in range(x0, x1 + 1):
            for iy in range(y0, y1 + 1):
                count[ix * ny + iy + 1] += 1
    start = np.cumsum(count)
    fill = start[:-1].copy()
    items = np.empty(start[-1], np.int64)
    for j in range(boxes.shape[0]):
        x0, x1 = _cell_range(boxes[j, 0], boxes[j, 1], origin[0], side, nx)
        y0, y1 = _cell_range(boxes[j, 2], boxes[j, 3], origin[1], side, ny)
        for ix in range(x0, x1 + 1):
            for iy in range(y0, y1 + 1):
                k = ix * ny + iy
                items[fill[k]] = j
                fill[k] += 1
    return start, items


@njit(cache=True)
def flags_kernel(poses, body, bounds, verts, normals, counts, boxes, origin, side, nx, ny,
                 start, items, margin):
    """Per pose ``CLEAR``, ``OUTSIDE`` or ``NEAR`` (see :meth:`World.flags`); ``body`` is
    ``(front, rear, half width)`` of the padded footprint from the rear axle. A footprint
    inside the bounds is tested against the pieces of the grid cells its box (grown by
    ``margin``) overlaps: box test, then separating axes."""
    n = poses.shape[0]
    out = np.zeros(n, np.int8)
    front, rear, half = body[0], body[1], body[2]
    m = 0.5 * (front - rear)  # the footprint as a centre, two unit axes and half extents
    hl, hw = 0.5 * (front + rear), half
    extent = np.empty(4)
    for i in range(n):
        c, s = math.cos(poses[i, 2]), math.sin(poses[i, 2])
        extent[0] = extent[2] = math.inf
        extent[1] = extent[3] = -math.inf
        for lx, ly in ((-rear, -half), (front, -half), (front, half), (-rear, half)):
            px = poses[i, 0] + c * lx - s * ly
            py = poses[i, 1] + s * lx + c * ly
            if not (bounds[0] <= px <= bounds[1] and bounds[2] <= py <= bounds[3]):
                out[i] = OUTSIDE
            extent[0], extent[1] = min(extent[0], px), max(extent[1], px)
            extent[2], extent[3] = min(extent[2], py), max(extent[3], py)
        if out[i] == OUTSIDE:
            continue
        cx, cy = poses[i, 0] + c * m, poses[i, 1] + s * m
        x0, x1 = _cell_range(extent[0] - margin, extent[1] + margin, origin[0], side, nx)
        y0, y1 = _cell_range(extent[2] - margin, extent[3] + margin, origin[1], side, ny)
        for ix in range(x0, x1 + 1):
            for iy in range(y0, y1 + 1):
                k = ix * ny + iy
                for t in range(start[k], start[k + 1]):
                    j = items[t]
                    if boxes_meet(extent, boxes[j], margin) and not separated(
                            cx, cy, c, s, hl, hw, verts[j], normals[j], counts[j], margin):
                        out[i] = NEAR
                        break
                if out[i] == NEAR:
                    break
            if out[i] == NEAR:
                break
    return out


@njit(cache=True, inline="always")
def boxes_meet(a, b, margin):
    """Whether boxes ``(xmin, xmax, ymin, ymax)`` come within ``margin`` of each other."""
    return (a[0] <= b[1] + margin and a[1] >= b[0] - margin
            and a[2] <= b[3] + margin and a[3] >= b[2] - margin)


@njit(cache=True, inline="always")
def separated(cx, cy, c, s, hl, hw, verts, normals, n, margin):
    """Whether an axis (the footprint's two, the piece's edge normals) separates the footprint
    (centre, heading ``(c, s)``, half extents ``hl``, ``hw``) from a convex piece by more than
    ``margin`` metres."""
    for ax, ay, h in ((c, s, hl), (-s, c, hw)):  # the footprint's axes
        lo, hi = project(verts, n, cx, cy, ax, ay)
        if lo > h + margin or hi < -h - margin:
            return True
    for e in range(n):  # the piece's edge normals
        ax, ay = normals[e, 0], normals[e, 1]
        r = hl * abs(c * ax + s * ay) + hw * abs(-s * ax + c * ay)
        lo, hi = project(verts, n, cx, cy, ax, ay)
        if lo > r + margin or hi < -r - margin:
            return True
    return False


@njit(cache=True, inline="always")
def project(verts, n, cx, cy, ax, ay):
    """The interval of the first ``n`` vertices projected on the axis ``(ax, ay)`` through the
    centre ``(cx, cy)``."""
    lo, hi = math.inf, -math.inf
    for k in range(n):
        p = (verts[k, 0] - cx) * ax + (verts[k, 1] - cy) * ay
        lo, hi = min(lo, p), max(hi, p)
    return lo, hi
