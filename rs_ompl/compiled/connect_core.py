"""The compiled RRT-Connect driven from Python in chunks: standalone, on numpy arrays.

:class:`RRTConnectCore` holds a start tree and a goal tree (:mod:`rs_ompl.compiled.kernel`'s
arrays) and runs :func:`rs_ompl.compiled.connect.run_connect` in chunks of about
:data:`rs_ompl.compiled.core.CHUNK_SECONDS`, so a stop condition is honoured between chunks;
a step that meets a pose only FCL can settle returns to Python, which asks ``collides`` for
the poses in one batch and runs the step again.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from . import connect as C
from . import kernel as K
from .core import FIRST_CHUNK, next_chunk, tree_grid
from .footprint import Obstacles, answer_pending, fcl_table


class RRTConnectCore:
    """RRT-Connect on ``obstacles`` (:func:`rs_ompl.compiled.footprint.obstacles`) in
    ``bounds`` ``(xmin, xmax, ymin, ymax)`` for a vehicle of ``turning_radius``, motions
    checked every ``step`` metres, extensions of at most ``range`` metres of Reeds-Shepp
    length; ``collides(pose) -> bool`` is FCL's answer for the poses the compiled test leaves
    open (without it such poses are invalid)."""

    def __init__(self, obstacles: Obstacles, bounds, turning_radius: float, step: float,
                 range: float, seed: int = 1,  # noqa: A002 - OMPL's parameter name
                 collides: Callable[[np.ndarray], bool] | None = None):
        if not (math.isfinite(range) and range > 0):
            raise ValueError(f"range must be a positive number of metres, got {range!r}")
        self.obstacles = obstacles
        self.bounds = np.asarray(bounds, dtype=float)
        self.collides = collides
        # the kernel's parameter vector (only RANGE, RADIUS and STEP are read)
        self.params = np.zeros(11)
        self.params[K.RANGE], self.params[K.RADIUS], self.params[K.STEP] = \
            range, turning_radius, step
        self._grid = tree_grid(self.bounds, turning_radius)
        self._seed = seed
        self.goals = np.zeros((0, 3))
        self.fcl_calls = 0
        self.waits = 0
        self.clear()

    def clear(self) -> None:
        """Forget both trees (the goals stay)."""
        self.start_tree = K.new_tree(1024, self._grid, self._seed)
        self.goal_tree = K.new_tree(1024, self._grid, self._seed)
        self.state = np.zeros(7, np.int64)
        self.state[C.MEET_START] = self.state[C.MEET_GOAL] = -1
        self._target = np.zeros(3)
        self._table = fcl_table()
        self._chunk = FIRST_CHUNK

    def add_start(self, pose) -> int:
        """Add a root to the start tree; its index."""
        self._reserve(1)
        x, y, yaw = (float(v) for v in pose)
        return int(K.add_start(self.start_tree, x, y, yaw))

    def set_goals(self, poses) -> None:
        """The goal states ``(G, 3)``, the goal tree's roots in this order (valid poses)."""
        self.goals = np.ascontiguousarray(np.atleast_2d(np.asarray(poses, dtype=float)))

    def _reserve(self, extra: int) -> None:
        need = max(int(self.start_tree.ints[K.N]), int(self.goal_tree.ints[K.N])) + extra + 2
        size = self.start_tree.poses.shape[0]
        if need > size:
            size = max(need, 2 * size)
            self.start_tree = K.grown(self.start_tree, size)
            self.goal_tree = K.grown(self.goal_tree, size)

    @property
    def iterations(self) -> int:
        return int(self.start_tree.ints[K.ITER])

    @property
    def vertices(self) -> int:
        """Vertices of both trees."""
        return int(self.start_tree.ints[K.N] + self.goal_tree.ints[K.N])

    @property
    def solved(self) -> bool:
        """Whether the trees have met."""
        return bool(self.state[C.MEET_START] >= 0)

    @property
    def best_cost(self) -> float:
        """The path's length (metres) once solved, else ``inf``."""
        if not self.solved:
            return math.inf
        from ..rs.geometric import distance_one

        poses = self.path()
        r = float(self.params[K.RADIUS])
        return math.fsum(distance_one(*a, *b, r, True) for a, b in zip(poses, poses[1:],
                                                                       strict=False))

    @property
    def approximate_gap(self) -> float:
        """The approximate path's end's distance to the goal (metres; ``inf``: none)."""
        return float(self.start_tree.reals[K.APPROX_DIST])

    def counters(self) -> dict:
        """Work done: motion checks, poses tested, exact distance solves, FCL poses, waits."""
        a, b = self.start_tree.ints, self.goal_tree.ints
        return {"motion_checks": int(a[K.CHECKS] + b[K.CHECKS]),
                "poses_tested": int(a[K.POSES] + b[K.POSES]),
                "distance_solves": int(a[K.SOLVES] + b[K.SOLVES]),
                "fcl_poses": self.fcl_calls, "fcl_waits": self.waits}

    def run(self, stop: Callable[[], bool], max_iterations: int | None = None) -> int:
        """Iterate until ``stop()`` (read between chunks), ``max_iterations`` in all, or the
        trees meet; returns the kernel's last outcome."""
        if self.start_tree.ints[K.N] == 0:
            raise ValueError("start: add a start state before running")
        if len(self.goals) == 0:
            raise ValueError("goals: set at least one goal state before running")
        outcome = C.DONE
        while not self.solved and not stop():
            left = self._chunk if max_iterations is None else \
                min(self._chunk, max_iterations - self.iterations)
            if left <= 0 and self.state[C.PHASE] == C.EXTEND:
                break
            self._reserve(max(left, 16))
            t0 = time.perf_counter()
            outcome, done = C.run_connect(self.start_tree, self.goal_tree, self.state,
                                          self._target, self.params, self.obstacles,
                                          self.bounds, self.goals, self._table, max(left, 0))
            if outcome == C.WAIT:
                self.waits += 1
                self._table, calls = answer_pending(self._table, self.collides)
                self.fcl_calls += calls
            elif outcome == C.FULL:
                self._reserve(2 * self.start_tree.poses.shape[0])
            elapsed = time.perf_counter() - t0
            if outcome == C.DONE and done > 0:
                self._chunk = next_chunk(done, elapsed)
        return outcome

    def meeting(self) -> tuple[int, int] | None:
        """Where the path crosses from the start tree to the goal tree, ``(start-tree vertex,
        goal-tree vertex)``: the trees met at one pose, kept once as OMPL's RRT-Connect does
        (the start tree's copy left out unless it is a root, else the goal tree's); ``None``
        before they meet."""
        a, b = self.start_tree, self.goal_tree
        meet_a, meet_b = int(self.state[C.MEET_START]), int(self.state[C.MEET_GOAL])
        if meet_a < 0:
            return None
        if a.parent[meet_a] >= 0:
            return int(a.parent[meet_a]), meet_b
        return meet_a, int(b.parent[meet_b])

    def path(self) -> np.ndarray:
        """Poses ``(K, 3)`` from a start root to a goal root through :meth:`meeting`, else to
        the approximate vertex; empty when there is none."""
        a, b = self.start_tree, self.goal_tree
        meet = self.meeting()
        if meet is None:
            v = int(a.ints[K.APPROX])
            return a.poses[_chain(a.parent, v)[::-1]].copy() if v >= 0 else np.zeros((0, 3))
        ahead = _chain(a.parent, meet[0])[::-1]
        behind = _chain(b.parent, meet[1]) if meet[1] >= 0 else []
        return np.vstack([a.poses[ahead], b.poses[behind].reshape(-1, 3)])

    @property
    def start_vertices(self) -> int:
        """Vertices of the start tree (the first rows of :meth:`edges`)."""
        return int(self.start_tree.ints[K.N])

    def edges(self) -> tuple[np.ndarray, np.ndarray]:
        """``(poses (N, 3), parent (N,))`` of both trees, the start tree's
        :attr:`start_vertices` rows first, then the goal tree's (its parents offset to these
        rows); -1 for the roots. The car drives a start-tree edge parent -> child, a goal-tree
        edge child -> parent."""
        na, nb = self.start_vertices, int(self.goal_tree.ints[K.N])
        parent_b = self.goal_tree.parent[:nb].copy()
        parent_b[parent_b >= 0] += na
        return (np.vstack([self.start_tree.poses[:na], self.goal_tree.poses[:nb]]),
                np.concatenate([self.start_tree.parent[:na], parent_b]))


def _chain(parent: np.ndarray, v: int) -> list[int]:
    """``v`` and its ancestors up to a root."""
    chain = []
    while v >= 0:
        chain.append(v)
        v = int(parent[v])
    return chain


_WARM = []


def warm_up() -> None:
    """Compile or load the compiled RRT-Connect's kernels once per process, outside any time
    limit (a tiny problem: one box, until the trees meet)."""
    if _WARM:
        return
    from .prm_core import warm_obstacles

    core = RRTConnectCore(warm_obstacles(), (0.0, 10.0, 0.0, 10.0), 1.0, 0.1, 2.0, 1,
                          lambda pose: False)
    core.add_start((2.0, 2.0, 0.0))
    core.set_goals([(8.0, 8.0, 0.0)])
    core.run(lambda: False, max_iterations=200)
    _WARM.append(True)
