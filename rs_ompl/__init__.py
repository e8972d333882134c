"""rs_ompl: exact time-optimal Reeds-Shepp paths (Wang, Chen, Soueres) as an OMPL state space."""

from .rs import (
    Path,
    Segment,
    SolveStats,
    distance,
    distances,
    normalize_angle,
    shortest_path,
    solve_stats,
)

__version__ = "0.1.0"

__all__ = [
    "Path",
    "Segment",
    "SolveStats",
    "distance",
    "distances",
    "normalize_angle",
    "shortest_path",
    "solve_stats",
]
