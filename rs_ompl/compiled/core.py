"""The compiled RRT* driven from Python in chunks: standalone, on numpy arrays.

:class:`RRTstarCore` holds a tree (:mod:`rs_ompl.compiled.kernel`) and runs its iterations in
compiled chunks of about :data:`CHUNK_SECONDS` each, so a stop condition (time limit, Ctrl-C,
an iteration budget) is honoured between chunks; an iteration that meets a pose only FCL can
settle returns to Python, which asks ``collides`` for the poses in one batch (coarse to fine,
stopping at the first collision) and runs the iteration again.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..rs.cost import Cost
from . import kernel as K
from .footprint import Obstacles, answer_pending, fcl_table
from .index import grid_of

# Seconds of compiled work per chunk (the stop condition is read between chunks).
CHUNK_SECONDS = 0.01
FIRST_CHUNK = 32
# Cell side of the vertex grid, in turning radii.
GRID_CELL_RADII = 0.5
MAX_GRID_CELLS = 1 << 20


@dataclass(frozen=True)
class RRTstarSettings:
    """OMPL RRT*'s parameters (names as its ``params()``): ``range`` (metres of Reeds-Shepp
    length per extension), ``goal_bias``, ``rewire_factor`` (OMPL's default 1.1); the goal
    threshold (OMPL's ``GoalRegion`` default: float epsilon) and the cost threshold (stop
    once the best cost is below it; OMPL's path-length default 0: never). ``cost``
    (:class:`rs_ompl.Cost`) prices each edge's shortest word as the car drives it (default:
    the length), ``backwards`` for a tree grown from the goal (the car drives each edge
    child -> parent)."""

    range: float
    goal_bias: float = 0.05
    rewire_factor: float = 1.1
    goal_threshold: float = sys.float_info.epsilon
    cost_threshold: float = 0.0
    cost: Cost = Cost()
    backwards: bool = False

    def __post_init__(self) -> None:
        if not (math.isfinite(self.range) and self.range > 0):
            raise ValueError(f"range must be a positive number of metres, got {self.range!r}")
        if not 0.0 <= self.goal_bias <= 1.0:
            raise ValueError(f"goal_bias must be in [0, 1], got {self.goal_bias!r}")
        if not (math.isfinite(self.rewire_factor) and self.rewire_factor > 0):
            raise ValueError(f"rewire_factor must be positive, got {self.rewire_factor!r}")
        if not isinstance(self.cost, Cost):
            raise TypeError(f"cost must be a rs_ompl.Cost, got {self.cost!r}")


def next_chunk(done: int, elapsed: float) -> int:
    """Iterations for the next chunk after ``done`` took ``elapsed`` seconds: about
    :data:`CHUNK_SECONDS` of work at that rate (8 to 2**20)."""
    rate = done / max(elapsed, 1e-6)
    return int(min(max(rate * CHUNK_SECONDS, 8), 1 << 20))


def tree_grid(bounds: np.ndarray, turning_radius: float) -> np.ndarray:
    """The vertex grid of a tree over ``bounds`` (cells of :data:`GRID_CELL_RADII` turning
    radii, at most :data:`MAX_GRID_CELLS` of them)."""
    xmin, xmax, ymin, ymax = bounds
    area = (xmax - xmin) * (ymax - ymin)
    return grid_of(bounds, max(GRID_CELL_RADII * turning_radius, math.sqrt(area / MAX_GRID_CELLS)))


def r_rrt(rewire_factor: float, measure: float, dimension: int = 3) -> float:
    """OMPL's ``RRTstar::calculateRewiringLowerBounds`` (r-disc): ``rewire_factor * (2 (1 + 1/d)
    measure / unit_ball(d))^(1/d)``; SE(2) has ``d = 3`` and measure ``area * 2 pi``."""
    d = float(dimension)
    ball = math.pi ** (d / 2.0) / math.gamma(d / 2.0 + 1.0)
    return rewire_factor * (2.0 * (1.0 + 1.0 / d) * (measure / ball)) ** (1.0 / d)


class RRTstarCore:
    """RRT* on ``obstacles`` (:func:`rs_ompl.compiled.footprint.obstacles`) in ``bounds``
    ``(xmin, xmax, ymin, ymax)`` for a vehicle of ``turning_radius``, motions checked every
    ``step`` metres; ``collides(pose) -> bool`` is FCL's answer for the poses the compiled test
    leaves open (e.g. :meth:`rs_ompl.world.World.collides`; without it such poses are
    invalid); ``measure``: the space's measure for the rewiring radius (default: the bounds'
    area times 2 pi, as OMPL's SE(2))."""

    def __init__(self, obstacles: Obstacles, bounds, turning_radius: float, step: float,
                 settings: RRTstarSettings, seed: int = 1,
                 collides: Callable[[np.ndarray], bool] | None = None,
                 measure: float | None = None, dimension: int = 3):
        self.obstacles = obstacles
        self.bounds = np.asarray(bounds, dtype=float)
        xmin, xmax, ymin, ymax = self.bounds
        self.settings = settings
        self.collides = collides
        area = (xmax - xmin) * (ymax - ymin)
        measure = area * 2.0 * math.pi if measure is None else measure
        self.params = np.array([settings.range, settings.goal_bias, turning_radius, step,
                                r_rrt(settings.rewire_factor, measure, dimension),
                                1.0 / dimension, settings.goal_threshold,
                                settings.cost_threshold, settings.cost.reverse, settings.cost.cusp,
                                1.0 if settings.backwards else 0.0])
        self._grid = tree_grid(self.bounds, turning_radius)
        self._seed = seed
        self.goals = np.zeros((0, 3))
        self.fcl_calls = 0
        self.waits = 0
        self.clear()

    def clear(self) -> None:
        """Forget the tree (the goals stay)."""
        self.tree = K.new_tree(1024, self._grid, self._seed)
        self._table = fcl_table()
        self._chunk = FIRST_CHUNK

    def add_start(self, pose) -> int:
        """Add a start vertex; its index."""
        self._reserve(1)
        x, y, yaw = (float(v) for v in pose)
        return int(K.add_start(self.tree, x, y, yaw))

    def set_goals(self, poses, threshold: float | None = None) -> None:
        """The goal states ``(G, 3)`` (a vertex closer than the threshold to one is a goal)."""
        self.goals = np.ascontiguousarray(np.atleast_2d(np.asarray(poses, dtype=float)))
        if threshold is not None:
            self.params[K.GOAL_TOL] = float(threshold)

    def _reserve(self, extra: int) -> None:
        need = int(self.tree.ints[K.N]) + extra + 1
        if need > self.tree.poses.shape[0]:
            self.tree = K.grown(self.tree, max(need, 2 * self.tree.poses.shape[0]))

    @property
    def iterations(self) -> int:
        return int(self.tree.ints[K.ITER])

    @property
    def vertices(self) -> int:
        return int(self.tree.ints[K.N])

    @property
    def best_cost(self) -> float:
        return float(self.tree.reals[K.BEST_COST])

    def counters(self) -> dict:
        """Work done: motion checks, poses tested, exact distance solves, FCL poses, waits."""
        ints = self.tree.ints
        return {"motion_checks": int(ints[K.CHECKS]), "poses_tested": int(ints[K.POSES]),
                "distance_solves": int(ints[K.SOLVES]), "fcl_poses": self.fcl_calls,
                "fcl_waits": self.waits}

    def run(self, stop: Callable[[], bool], max_iterations: int | None = None) -> int:
        """Iterate until ``stop()`` (read between chunks), ``max_iterations`` in all, or the
        cost threshold is met; returns the kernel's last outcome."""
        if self.vertices == 0:
            raise ValueError("start: add a start state before running")
        outcome = K.DONE
        while not stop():
            left = self._chunk if max_iterations is None else \
                min(self._chunk, max_iterations - self.iterations)
            if left <= 0:
                break
            self._reserve(left)
            t0 = time.perf_counter()
            outcome, done = K.run_chunk(self.tree, self.params, self.obstacles, self.bounds,
                                        self.goals, self._table, left)
            if outcome == K.WAIT:
                self.answer_pending()
            elif outcome == K.SATISFIED:
                break
            elapsed = time.perf_counter() - t0
            if outcome == K.DONE and done > 0:
                self._chunk = next_chunk(done, elapsed)
        return outcome

    def answer_pending(self) -> None:
        """FCL's answers for the poses the waiting iteration needs (stops at a collision)."""
        self.waits += 1
        self._table, calls = answer_pending(self._table, self.collides)
        self.fcl_calls += calls

    def path(self, vertex: int | None = None) -> np.ndarray:
        """Poses ``(K, 3)`` from a start to ``vertex`` (default: the best goal vertex, else the
        approximate one); empty when there is none."""
        t = self.tree
        v = int(t.ints[K.BEST] if t.ints[K.BEST] >= 0 else t.ints[K.APPROX]) \
            if vertex is None else vertex
        chain = []
        while v >= 0:
            chain.append(v)
            v = int(t.parent[v])
        return t.poses[chain[::-1]].copy() if chain else np.zeros((0, 3))

    @property
    def solved(self) -> bool:
        """Whether a goal vertex is in the tree."""
        return bool(self.tree.ints[K.BEST] >= 0)

    def edges(self) -> tuple[np.ndarray, np.ndarray]:
        """``(poses (N, 3), parent (N,))`` of the tree (-1 for the starts)."""
        n = self.vertices
        return self.tree.poses[:n].copy(), self.tree.parent[:n].copy()


_WARM = []


def warm_up() -> None:
    """Compile or load the compiled planner's kernels once per process, outside any time limit
    (a tiny problem: one box, 20 iterations, a motion FCL has to answer)."""
    if _WARM:
        return
    from ..world.prefilter import make_pieces
    from .footprint import obstacles

    box = np.array([[[4.0, 4.0], [6.0, 4.0], [6.0, 6.0], [4.0, 6.0]]])
    face = np.array([[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]])  # a mesh's face: FCL answers
    p = make_pieces(np.zeros((0, 3, 2)), box, face, (0.0, 10.0, 0.0, 10.0), 1.0)
    obs = obstacles(np.array([1.0, 0.5, 0.5]), np.array([0.0, 10.0, 0.0, 10.0]), p.verts,
                    p.normals, p.counts, p.boxes, p.mesh_from)
    core = RRTstarCore(obs, (0.0, 10.0, 0.0, 10.0), 1.0, 0.1, RRTstarSettings(range=2.0), 1,
                       lambda pose: False)
    core.add_start((2.0, 2.0, 0.0))
    core.set_goals([(8.0, 8.0, 0.0)])
    core.run(lambda: False, max_iterations=20)
    _WARM.append(True)
