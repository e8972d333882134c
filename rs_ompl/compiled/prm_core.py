"""The compiled PRM* driven from Python in chunks: standalone, on numpy arrays.

:class:`PRMstarCore` grows a roadmap (:mod:`rs_ompl.compiled.prm`) in compiled chunks of
about :data:`rs_ompl.compiled.core.CHUNK_SECONDS` each, so a stop condition (time limit,
Ctrl-C, an iteration budget) is honoured between chunks; an iteration that meets a pose only
FCL can settle returns to Python, which asks ``collides`` for the poses in one batch (as
:class:`rs_ompl.compiled.core.RRTstarCore` does: the same method) and runs it again. Between
chunks, once a start and a goal milestone share a component, the shortest path over the
roadmap (the cheapest one under a weighted cost) is searched
(:mod:`rs_ompl.compiled.prm_search`) while searching has taken at most :data:`SEARCH_SHARE`
of the run; the run ends with a search of the final roadmap.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from ..rs.cost import Cost
from . import prm as P
from .core import FIRST_CHUNK, RRTstarCore, next_chunk, tree_grid
from .footprint import Obstacles, fcl_table
from .prm_search import search_scratch, shortest

# Most of a run's time the searches between chunks may take (OMPL searches in a second
# thread; here the search shares the planner's).
SEARCH_SHARE = 0.2


class PRMstarCore:
    """PRM* on ``obstacles`` (:func:`rs_ompl.compiled.footprint.obstacles`) in ``bounds``
    ``(xmin, xmax, ymin, ymax)`` for a vehicle of ``turning_radius`` (metres), motions
    checked every ``step`` metres; ``collides(pose) -> bool`` is FCL's answer for the poses
    the compiled test leaves open (without it such poses are invalid); ``dimension``: the
    state dimension in OMPL's ``k_PRM = e + e / dimension``; ``cost_threshold`` (metres):
    stop once a path costs less (OMPL's path-length default 0: never); ``cost``
    (:class:`rs_ompl.Cost`): what a path costs, each edge's shortest word priced as the car
    drives it (``None``: the length), ``backwards`` when the car drives the paths from the
    goal milestones to the starts (see :mod:`rs_ompl.compiled.pricing`)."""

    def __init__(self, obstacles: Obstacles, bounds, turning_radius: float, step: float,
                 seed: int = 1, collides: Callable[[np.ndarray], bool] | None = None,
                 dimension: int = 3, cost_threshold: float = 0.0, cost: Cost | None = None,
                 backwards: bool = False):
        for name, value in (("turning_radius", turning_radius), ("step", step)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a positive number of metres, got {value!r}")
        if isinstance(dimension, bool) or not isinstance(dimension, int) or dimension < 1:
            raise ValueError(f"dimension must be a positive integer, got {dimension!r}")
        self.obstacles = obstacles
        self.bounds = np.asarray(bounds, dtype=float)
        self.collides = collides
        self.cost_threshold = float(cost_threshold)
        cost = Cost() if cost is None else cost
        if not isinstance(cost, Cost):
            raise TypeError(f"cost must be a rs_ompl.Cost, got {cost!r}")
        self.cost, self.backwards = cost, bool(backwards)
        self.params = np.array([turning_radius, step, math.e + math.e / dimension,
                                cost.reverse, cost.cusp, float(self.backwards)])
        self._grid = tree_grid(self.bounds, turning_radius)
        self._seed = seed
        self.fcl_calls = 0
        self.waits = 0
        self.clear()

    def clear(self) -> None:
        """Forget the roadmap."""
        self.roadmap = P.new_roadmap(1024, 8192, self._grid, self._seed)
        self._table = fcl_table()
        self._chunk = FIRST_CHUNK
        self.starts: list[int] = []
        self.goals: list[int] = []
        self.best_cost = math.inf
        self.search_seconds = 0.0
        self.searches = 0
        self._searched_edges = -1
        self._path: list[int] = []
        self._approximate: tuple[list[int], float] | None = None

    # FCL answers the waiting iteration's poses (one batch), as for the RRT*
    answer_pending = RRTstarCore.answer_pending

    @property
    def iterations(self) -> int:
        return int(self.roadmap.ints[P.ITER])

    @property
    def vertices(self) -> int:
        return int(self.roadmap.ints[P.N])

    @property
    def edge_count(self) -> int:
        return int(self.roadmap.ints[P.E])

    def counters(self) -> dict:
        """Work done: motion checks, poses tested, exact distance solves, uniform draws,
        connection attempts, FCL poses, waits, searches and their seconds."""
        ints = self.roadmap.ints
        return {"motion_checks": int(ints[P.CHECKS]), "poses_tested": int(ints[P.POSES]),
                "distance_solves": int(ints[P.SOLVES]), "draws": int(ints[P.DRAWS]),
                "connection_attempts": int(ints[P.ATTEMPTS]),
                "fcl_poses": self.fcl_calls, "fcl_waits": self.waits,
                "searches": self.searches, "search_seconds": self.search_seconds}

    def _reserve(self, extra: int) -> None:
        g = self.roadmap
        n = self.vertices + extra + 1
        edges = self.edge_count + extra * P.neighbours_for(self.params[P.K_PRM], n)
        cap, ecap = g.poses.shape[0], g.weight.shape[0]
        if n > cap or edges > ecap:
            self.roadmap = P.grown(g, max(n, 2 * cap if n > cap else cap),
                                   max(edges, 2 * ecap if edges > ecap else ecap))

    def _milestone(self, pose) -> int:
        """Add ``pose`` as a milestone (FCL answering what its checks leave open)."""
        self._reserve(1)
        x, y, yaw = (float(v) for v in pose)
        self._table.n[0] = 0
        while True:
            self._table.n[1] = 0
            if P.connect(self.roadmap, self.params, self.obstacles, self._table, x, y,
                         yaw) == P.DONE:
                return self.vertices - 1
            self.answer_pending()

    def add_start(self, pose) -> int:
        """Add a start milestone (connected to its nearest vertices); its index."""
        v = self._milestone(pose)
        self.starts.append(v)
        return v

    def add_goal(self, pose) -> int:
        """Add a goal milestone (connected to its nearest vertices); its index."""
        v = self._milestone(pose)
        self.roadmap.is_goal[v] = True
        self.goals.append(v)
        return v

    def connected(self) -> bool:
        """Whether a start and a goal milestone share a component."""
        comp = self.roadmap.comp
        tops = {P.find(comp, s) for s in self.starts}
        return any(P.find(comp, g) in tops for g in self.goals)

    def run(self, stop: Callable[[], bool], max_iterations: int | None = None) -> None:
        """Grow until ``stop()`` (read between chunks), ``max_iterations`` in all, or a path
        below the cost threshold; then search the final roadmap."""
        if not self.starts:
            raise ValueError("start: add a start state before running")
        t_run = time.perf_counter()
        while not stop():
            left = self._chunk if max_iterations is None else \
                min(self._chunk, max_iterations - self.iterations)
            if left <= 0:
                break
            self._reserve(left)
            t0 = time.perf_counter()
            outcome, done = P.run_chunk(self.roadmap, self.params, self.obstacles,
                                        self.bounds, self._table, left)
            if outcome == P.WAIT:
                self.answer_pending()
            elapsed = time.perf_counter() - t0
            if outcome == P.DONE and done > 0:
                self._chunk = next_chunk(done, elapsed)
            if self.search_seconds <= SEARCH_SHARE * (time.perf_counter() - t_run):
                self.search(approximate=False)
            if self.best_cost < self.cost_threshold:
                return
        self.search(approximate=True)

    def search(self, approximate: bool) -> None:
        """The shortest path from a start to a goal milestone over the roadmap, when they
        share a component and edges were added since the last search; ``approximate``: else
        the path to the reachable vertex nearest to a goal state."""
        if self._searched_edges == self.edge_count or not self.goals:
            return
        if not (approximate or self.connected()):
            return
        t0 = time.perf_counter()
        g = self.roadmap
        scratch = search_scratch(self.vertices, self.edge_count, len(self.starts))
        goals = g.poses[self.goals].copy()
        reached, nearest = shortest(g, np.array(self.starts, np.int64), goals,
                                    self.params[P.RADIUS], *scratch)
        dist, prev, h = scratch[0], scratch[1], scratch[2]
        self._searched_edges = self.edge_count
        if reached >= 0:
            self._path = _chain(prev, reached)
            self.best_cost = float(dist[reached])
        elif nearest >= 0 and prev[nearest] >= 0:
            self._approximate = (_chain(prev, nearest), float(h[nearest]))
        self.searches += 1
        self.search_seconds += time.perf_counter() - t0

    @property
    def solved(self) -> bool:
        """Whether a path from a start to a goal milestone was found."""
        return bool(self._path)

    def path(self) -> np.ndarray:
        """Poses ``(K, 3)`` of the shortest path found (else the approximate one); empty
        when there is none."""
        chain = self._path or (self._approximate[0] if self._approximate else [])
        return self.roadmap.poses[chain].copy() if chain else np.zeros((0, 3))

    @property
    def approximate_gap(self) -> float:
        """The approximate path's end's distance to the goal (metres; ``inf``: none)."""
        return self._approximate[1] if self._approximate else math.inf

    def edges(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(poses (N, 3), ends (E, 2), weights (E,))`` of the roadmap."""
        g = self.roadmap
        n, e = self.vertices, self.edge_count
        ends = np.column_stack([g.half_to[1:2 * e:2], g.half_to[0:2 * e:2]])
        return g.poses[:n].copy(), ends, g.weight[:e].copy()


def _chain(prev: np.ndarray, v: int) -> list[int]:
    chain = []
    while v >= 0:
        chain.append(int(v))
        v = prev[v]
    return chain[::-1]


_WARM = []


def warm_up() -> None:
    """Compile or load the compiled PRM*'s kernels once per process, outside any time limit
    (a tiny problem: one box, 30 iterations, a motion FCL has to answer, one search)."""
    if _WARM:
        return
    core = PRMstarCore(warm_obstacles(), (0.0, 10.0, 0.0, 10.0), 1.0, 0.1, 1,
                       lambda pose: False)
    core.add_start((2.0, 2.0, 0.0))
    core.add_goal((8.0, 8.0, 0.0))
    core.run(lambda: False, max_iterations=30)
    _WARM.append(True)


def warm_obstacles() -> Obstacles:
    """A 10 m square with one box, as the compiled checks see it."""
    from ..world.collision import World
    from ..world.scene import scene_from_dict
    from .footprint import obstacles

    scene = scene_from_dict({
        "name": "warm-up", "bounds": {"xmin": 0, "xmax": 10, "ymin": 0, "ymax": 10},
        "vehicle": {"wheelbase": 0.5, "front_overhang": 0.25, "rear_overhang": 0.25,
                    "width": 0.5, "turning_radius": 1.0},
        "start": [2.0, 2.0, 0.0], "goal": [8.0, 8.0, 0.0],
        "obstacles": [{"box": {"center": [5, 5], "size": [2, 2]}}]})
    return obstacles(*World(scene).prefilter_arrays)
