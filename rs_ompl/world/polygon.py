"""Plane polygon helpers: orientation, simplicity check, ear-clipping triangulation."""

from __future__ import annotations

import numpy as np


def signed_area(vertices: np.ndarray) -> float:
    """Signed area (m^2) of a polygon, positive when counter-clockwise."""
    x, y = vertices[:, 0], vertices[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def _cross(o, a, b) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _segments_cross(p1, p2, p3, p4) -> bool:
    """Whether segments p1p2 and p3p4 properly intersect or touch."""
    d1, d2 = _cross(p3, p4, p1), _cross(p3, p4, p2)
    d3, d4 = _cross(p1, p2, p3), _cross(p1, p2, p4)
    if ((d1 > 0) != (d2 > 0)) and ((d3 > 0) != (d4 > 0)) and d1 * d2 < 0 and d3 * d4 < 0:
        return True
    return False


def is_simple(vertices: np.ndarray) -> bool:
    """Whether no two non-adjacent edges of the polygon cross (O(n^2), fine for obstacles)."""
    n = len(vertices)
    for i in range(n):
        a, b = vertices[i], vertices[(i + 1) % n]
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue
            if _segments_cross(a, b, vertices[j], vertices[(j + 1) % n]):
                return False
    return True


def triangulate(vertices: np.ndarray) -> list[tuple[int, int, int]]:
    """Ear-clipping triangulation of a simple polygon: index triples, counter-clockwise."""
    pts = np.asarray(vertices, dtype=float)
    idx = list(range(len(pts)))
    if signed_area(pts) < 0:
        idx.reverse()
    triangles = []
    guard = 0
    while len(idx) > 3 and guard < 10 * len(pts) ** 2:
        guard += 1
        n = len(idx)
        for k in range(n):
            i, j, m = idx[k - 1], idx[k], idx[(k + 1) % n]
            a, b, c = pts[i], pts[j], pts[m]
            if _cross(a, b, c) <= 0:  # reflex or degenerate corner: not an ear
                if abs(_cross(a, b, c)) <= 1e-12 * (1 + np.abs(pts).max()) ** 2:
                    idx.pop(k)  # drop a collinear vertex, it adds no area
                    break
                continue
            inside = False
            for q in idx:
                if q in (i, j, m):
                    continue
                p = pts[q]
                if _cross(a, b, p) >= 0 and _cross(b, c, p) >= 0 and _cross(c, a, p) >= 0:
                    inside = True
                    break
            if not inside:
                triangles.append((i, j, m))
                idx.pop(k)
                break
        else:
            raise ValueError("polygon could not be triangulated (is it simple?)")
    if len(idx) == 3:
        triangles.append(tuple(idx))
    return triangles


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise convex hull of 2-D points (monotone chain)."""
    pts = sorted(map(tuple, np.asarray(points, dtype=float)))
    if len(pts) <= 2:
        return np.array(pts)

    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and _cross(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(reversed(pts))
    return np.array(lower[:-1] + upper[:-1])
