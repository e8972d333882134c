"""The math layer: Reeds-Shepp solver and path model (numpy and numba only)."""

from .certificate import Certificate, certify
from .path import Path, Segment, normalize_angle
from .solver import (
    SolveStats,
    distance,
    distances,
    optimal_words,
    shortest_path,
    solve_stats,
)

__all__ = [
    "Certificate",
    "certify",
    "Path",
    "Segment",
    "SolveStats",
    "distance",
    "distances",
    "normalize_angle",
    "optimal_words",
    "shortest_path",
    "solve_stats",
]
