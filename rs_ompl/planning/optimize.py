"""A gear-aware path optimizer after planning: Dijkstra over poses on and near the found path.

In the spirit of Vlasák, Sojka and Hanzálek (2019, Dijkstra optimisation over the RRT* graph):
the nodes are the found path's vertices, its poses every ``spacing`` metres, and random
perturbations of those (valid poses only); an edge is the exact weighted steering curve
between two nodes near each other, and from every node to the goal at any distance (Hybrid
A*'s analytic expansion) (:class:`Steering`: :func:`rs_ompl.shortest_path` with the cost), paid at
its weighted cost (forward metres + ``reverse`` x backward metres + ``cusp`` x gear changes).
A node is reached *with a gear* (that of the last segment that arrived) and the curve out of
it is the least-cost one for that arrival gear, so a cusp at a junction (arriving backward,
leaving forward) costs the cusp weight as a cusp inside a curve does. Collisions are checked
lazily: an edge when the search is about to settle the state it leads to (lazy weighted A*,
:mod:`rs_ompl.planning.lazy_search`), colliding ones dropped, so that one search per round
finds the cheapest chain whose edges are all free. The input's own edges are in the
graph as they are (known free), so the result never costs more than the input. Rounds repeat
around the new path while it gains at least ``min_gain``, until the deadline; then one wide
round adds more nodes (the planner's tree vertices: ways the found path does not pass near),
and local rounds follow again if it gained. The search
depends only on its input and settings (a fixed seed), not on the machine's speed, unless the
deadline stops it.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

from ..compiled.curve_check import CurveCheck
from ..rs.cost import Cost
from ..rs.metrics import nonempty
from ..rs.path import Path
from ..rs.solver import distances
from .edges import EdgeCheck, SampledCheck, Steering
from .lazy_search import DONE, NONE, SearchState, chain_of, search

GEARS = (1, -1)  # gear index 0: arrived forward, 1: arrived backward
# Every node is also joined to the goal at any distance (Hybrid A*'s analytic expansion: the
# direct shot to the goal, often free where the found path detoured). On 16 paired runs
# (benchmarks/results/optimizer_goal_shots.json) it took TPCAP Case 10 seed 1 from 3 cusps
# (58.4 m of cost) to 0 (27.9 m) and changed no other result.
GOAL_SHOTS = True
# Escape rounds (after the local and wide ones, while time is left): perturbations this many
# times wider than the local rounds', until this many in a row gain nothing.
ESCAPE_SCALE = 3.0
ESCAPES = 3


@dataclass(frozen=True)
class OptimizeSettings:
    """Knobs of :func:`optimize` (metres, radians).

    ``spacing``: poses of the path this far apart become nodes; ``perturbations``: random
    poses around each (normal, ``sigma_xy`` metres, ``sigma_yaw`` radians); ``max_nodes``:
    nodes at most per round; ``reach_radii``: only nodes at most this many turning radii
    apart are joined; ``max_rounds``: rounds at most; ``min_gain``: a round that gains less
    (metres of weighted cost) ends the search; ``seed``: of the perturbations."""

    spacing: float = 1.0
    perturbations: int = 2
    sigma_xy: float = 0.35
    sigma_yaw: float = 0.2
    max_nodes: int = 240
    reach_radii: float = 4.0
    max_rounds: int = 5
    min_gain: float = 0.05
    seed: int = 20261217


def chain_cost(paths: list[Path], cost: Cost) -> float:
    """Weighted cost of curves driven one after the other (a gear change at a junction is a
    cusp like any other)."""
    if not paths:
        return 0.0
    segments = tuple(s for p in paths for s in p.segments)
    return cost.of(Path(paths[0].start, paths[-1].goal, paths[0].turning_radius, segments))


@dataclass
class EdgeGraph:
    """Dense edge tables over ``nodes`` (N, 3): ``cost[g]`` (N, N), the cost of edge i -> j
    after arriving at i in gear index g (junction cusp included; inf: no edge), ``last[g]``
    the gear index it arrives at j in (-1: an empty curve, the gear stays); ``paths[(i, j,
    g)]`` the curves known free; ``checked[g]`` (N, N) whether an edge's cost is final
    (checked, or known free); ``fallback`` the input's curves standing in for a cheaper
    steering curve that may collide."""

    nodes: np.ndarray
    cost: np.ndarray
    last: np.ndarray
    heuristic: np.ndarray
    checked: np.ndarray
    paths: dict = field(default_factory=dict)
    fallback: dict = field(default_factory=dict)


def _gear_index(gears) -> np.ndarray:
    gears = np.asarray(gears)
    return np.where(gears > 0, 0, np.where(gears < 0, 1, -1))


def build_graph(nodes: np.ndarray, steering: Steering, reach: float, target: int) -> EdgeGraph:
    """The graph over ``nodes`` (N, 3): every pair at most ``reach`` metres apart joined (and
    every node to ``target``, :data:`GOAL_SHOTS`) by the steering's curve for each arrival
    gear, unchecked; the heuristic :func:`goal_heuristic`."""
    n = len(nodes)
    i, j = (k.ravel() for k in np.meshgrid(np.arange(n), np.arange(n), indexing="ij"))
    gap = np.hypot(nodes[i, 0] - nodes[j, 0], nodes[i, 1] - nodes[j, 1])
    near = ((gap <= reach) | ((j == target) & GOAL_SHOTS)) & (i != j)
    cost = np.full((2, n, n), np.inf)
    last = np.full((2, n, n), -1, np.int64)
    for g, gear in enumerate(GEARS):
        c, _, end = steering.batch(nodes[i[near]], nodes[j[near]], gear)
        cost[g, i[near], j[near]] = np.where(np.isfinite(c), c, np.inf)
        last[g, i[near], j[near]] = _gear_index(end)
    # with GOAL_SHOTS the target's column already holds every node's curve to it
    heuristic = goal_heuristic(nodes, target, steering, cost[:, :, target] if GOAL_SHOTS else None)
    return EdgeGraph(nodes, cost, last, heuristic, np.zeros(cost.shape, np.bool_))


def goal_heuristic(nodes: np.ndarray, target: int, steering: Steering,
                   to_target: np.ndarray | None = None) -> np.ndarray:
    """``h[i, g]``: the weighted cost of the obstacle-free curve from node i, arrived at in
    gear index g, to the target (metres of cost), a hair below (1e-9 relative, for rounding);
    ``to_target`` ``(2, N)``: those curves' costs when already computed (0 at the target).

    The weighted steering is optimal among all curves, so no chain from i in gear g costs less
    (admissible), and ``h[i, g] <= cost of edge i -> j + h[j, arrival gear]`` (consistent): a
    lower bound that knows the cusps a node's pose and gear force, where the shortest length
    to the target (this heuristic's predecessor) knows none."""
    if to_target is None:
        goal = np.broadcast_to(nodes[target], nodes.shape).copy()
        to_target = np.stack([steering.batch(nodes, goal, gear)[0] for gear in GEARS])
    h = np.array(np.transpose(to_target), dtype=float, order="C")  # the A* kernel's one layout
    h[target] = 0.0
    return h * (1.0 - 1e-9)


def _set_edge(graph: EdgeGraph, i: int, j: int, g: int, path: Path, cost: Cost) -> None:
    """Edge i -> j after arriving in gear index ``g`` becomes ``path`` (known free)."""
    graph.cost[g, i, j] = cost.of(path, GEARS[g])
    gears = [s.gear for s in nonempty(path.segments)]
    graph.last[g, i, j] = _gear_index(gears[-1]) if gears else -1
    graph.paths[(i, j, g)] = path
    graph.checked[g, i, j] = True


def _keep_edge(graph: EdgeGraph, i: int, j: int, path: Path, cost: Cost) -> None:
    """Edge i -> j of the input: ``path``, unless the steering's curve for an arrival gear is
    cheaper there (then ``path`` stands in for it if that one collides)."""
    for g, gear in enumerate(GEARS):
        if graph.cost[g, i, j] < cost.of(path, gear):
            graph.fallback[(i, j, g)] = path
        else:
            _set_edge(graph, i, j, g, path, cost)


def _free_chain(graph: EdgeGraph, source: int, target: int, steering: Steering,
                check: EdgeCheck, deadline: float, memo: dict):
    """The cheapest chain whose edges are all free, as curves; ``None`` at the deadline or
    when none is left. Edges are checked as the search settles the states they lead to
    (:mod:`rs_ompl.planning.lazy_search`). ``memo``: ``(start, goal, gear) -> free curve or
    None`` of the edges checked in earlier rounds (the best path's poses stay nodes)."""
    state = SearchState.start(len(graph.nodes), source, graph.heuristic)
    while time.perf_counter() < deadline:
        status, at = search(graph.cost, graph.last, graph.checked, graph.heuristic, target,
                            state.dist, state.done, state.prev, state.keys, state.vals,
                            state.ints)
        if status == NONE:
            return None
        if status == DONE:
            chain = chain_of(state.prev, source, target, at)
            return [graph.paths[(i, j, g)] for (i, g), (j, _) in itertools.pairwise(chain)]
        j, gj = divmod(int(at), 2)
        i, g = (int(v) for v in state.prev[j, gj])
        _check_edge(graph, i, j, g, steering, check, memo)
    return None


def _check_edge(graph: EdgeGraph, i: int, j: int, g: int, steering: Steering, check: EdgeCheck,
                memo: dict) -> None:
    """Check edge i -> j after arriving in gear index ``g``: free, it keeps its curve;
    colliding, the input's stand-in curve if there is one, else no edge."""
    graph.checked[g, i, j] = True
    key = (*graph.nodes[i], *graph.nodes[j], g)
    if key not in memo:  # the curve is built only when it is free
        a, b = graph.nodes[i], graph.nodes[j]
        memo[key] = steering.path(a, b, GEARS[g]) if check.free_curve(steering, a, b, GEARS[g]) \
            else None
    path = memo[key]
    if path is not None:
        _set_edge(graph, i, j, g, path, steering.cost)
    elif (i, j, g) in graph.fallback:
        _set_edge(graph, i, j, g, graph.fallback.pop((i, j, g)), steering.cost)
    else:
        graph.cost[g, i, j] = np.inf


def _sample_nodes(paths: list[Path], settings: OptimizeSettings, valid, rng,
                  extra=None) -> tuple:
    """Nodes: the chain's vertices (their indices returned), poses every ``spacing`` metres
    along each curve, perturbations of those that ``valid`` accepts, and ``extra``."""
    nodes, vertex, along = [tuple(paths[0].start)], [0], []
    for path in paths:
        count = int(path.length // settings.spacing)
        for k in range(1, count + 1):
            along.append(path.pose_at(path.length * k / (count + 1)))
            nodes.append(along[-1])
        vertex.append(len(nodes))
        nodes.append(tuple(path.goal))
    room = max(0, settings.max_nodes - len(nodes))
    if along and room and settings.perturbations:
        centres = np.array(along)[rng.permutation(len(along))]
        centres = np.repeat(centres, settings.perturbations, axis=0)[:room]
        noise = rng.normal(size=centres.shape) * [settings.sigma_xy, settings.sigma_xy,
                                                  settings.sigma_yaw]
        moved = centres + noise
        moved[:, 2] = np.remainder(moved[:, 2] + math.pi, 2 * math.pi) - math.pi
        nodes.extend(map(tuple, moved[np.asarray(valid(moved), bool)]))
    if extra is not None and len(extra):
        nodes.extend(map(tuple, np.asarray(extra, dtype=float).reshape(-1, 3)))
    return np.array(nodes, dtype=float), vertex


def _round(best: list[Path], steering: Steering, check: EdgeCheck, valid, deadline: float,
           settings: OptimizeSettings, rng, memo: dict, extra) -> tuple[list[Path] | None, float]:
    """One round: the graph over nodes on and around ``best`` (and ``extra``), the input's
    own edges in it, and its cheapest free chain (``None`` at the deadline); and the seconds
    the graph took (the part of a round that does not look at the deadline)."""
    t0 = time.perf_counter()
    nodes, vertex = _sample_nodes(best, settings, valid, rng, extra)
    graph = build_graph(nodes, steering, settings.reach_radii * steering.radius, vertex[-1])
    for k, path in enumerate(best):  # the input's own edges: known free
        _keep_edge(graph, vertex[k], vertex[k + 1], path, steering.cost)
    built = time.perf_counter() - t0
    return _free_chain(graph, 0, vertex[-1], steering, check, deadline, memo), built


@dataclass(frozen=True)
class OptimizeResult:
    """What :func:`optimize` did: the curves, their weighted cost before and after, rounds
    run, edges checked and seconds."""

    paths: list
    cost_before: float
    cost_after: float
    rounds: int
    checks: int
    seconds: float


@dataclass
class _Search:
    """What the optimizer's rounds share: the problem, the best chain so far, rounds run and
    the checked edges' memo."""

    steering: Steering
    check: EdgeCheck
    valid: Callable[[np.ndarray], np.ndarray]
    deadline: float
    rng: np.random.Generator
    best: list
    best_cost: float
    rounds: int = 0
    memo: dict = field(default_factory=dict)
    last_build: float = 0.0  # seconds the last round's graph took

    def improve(self, settings: OptimizeSettings, rounds: int, extra=None) -> float:
        """Up to ``rounds`` rounds with ``settings`` (and ``extra`` nodes) while each gains at
        least ``min_gain``; the cost gained. A round is not begun when less time is left than
        the last one's graph took (built before the deadline is looked at again)."""
        total = 0.0
        for _ in range(rounds):
            if not self.best or self.deadline - time.perf_counter() <= self.last_build:
                break
            self.rounds += 1
            found, self.last_build = _round(self.best, self.steering, self.check, self.valid,
                                            self.deadline, settings, self.rng, self.memo, extra)
            if found is None:
                break
            gained = self.best_cost - chain_cost(found, self.steering.cost)
            if gained > 0.0:
                self.best, self.best_cost = found, self.best_cost - gained
                total += gained
            if gained < settings.min_gain:
                break
        return total


def optimize(paths: list[Path], steering: Steering, check: EdgeCheck,
             valid: Callable[[np.ndarray], np.ndarray], deadline: float,
             settings: OptimizeSettings | None = None, extra=None) -> OptimizeResult:
    """The gear-aware optimizer (module docstring) on ``paths``, free curves driven in order.

    ``check``: the collision check of new edges (conservative for the true footprint);
    ``valid(poses)``: per-pose validity of an ``(N, 3)`` array (for perturbed nodes);
    ``deadline``: a ``time.perf_counter()`` value; ``extra``: more nodes ``(K, 3)``, valid
    poses (the planner's tree vertices), used in one wide round once the local rounds (nodes
    on and around the path) stop gaining. Then, while time is left, escape rounds (the
    perturbations :data:`ESCAPE_SCALE` times wider, ``extra`` too) until :data:`ESCAPES` in a
    row gain nothing, each gain followed by local rounds. Returns curves from the same start
    to the same goal whose weighted cost (:func:`chain_cost`) is at most the input's."""
    settings = settings or OptimizeSettings()
    t0 = time.perf_counter()
    before = chain_cost(list(paths), steering.cost)
    run = _Search(steering, check, valid, deadline, np.random.default_rng(settings.seed),
                  list(paths), before)
    min_gain = settings.min_gain
    run.improve(settings, settings.max_rounds)  # nodes on and around the path
    if extra is not None and len(extra) and run.improve(settings, 1, extra) >= min_gain:
        run.improve(settings, settings.max_rounds)  # around the wide round's new path
    wider = replace(settings, sigma_xy=ESCAPE_SCALE * settings.sigma_xy,
                    sigma_yaw=ESCAPE_SCALE * settings.sigma_yaw)
    misses = 0
    while misses < ESCAPES and run.best and time.perf_counter() < deadline:
        if run.improve(wider, 1, extra) >= min_gain:
            run.improve(settings, settings.max_rounds)
            misses = 0
        else:
            misses += 1
    return OptimizeResult(run.best, before, run.best_cost, run.rounds, len(run.memo),
                          time.perf_counter() - t0)


# The optimizer after planning may use at most this share of plan()'s time limit (it counts in
# planning_time); with max_iterations and a generous limit, its rounds and seed bound it.
OPTIMIZE_SHARE = 0.2
# Of the planner's vertices handed to optimize_solution, at most this many become nodes of the
# wide round (the ways around an obstacle that the found path does not pass near): this share
# of them the vertices with the least lower bound of a path through them, the rest a
# fixed-seed sample of the others.
TREE_NODES = 120
PROMISING_SHARE = 0.5


def tree_nodes(extra: np.ndarray, start, goal, radius: float, bound: float,
               count: int | None = None) -> np.ndarray:
    """At most ``count`` (default :data:`TREE_NODES`) of the planner's vertices ``extra``
    ``(K, 3)`` for the wide round.

    Only vertices ``v`` with ``d(start, v) + d(v, goal) < bound`` (Reeds-Shepp distances,
    metres) can lie on a path cheaper than ``bound``: every path through ``v`` is at least
    that long, and its weighted cost at least its length (``reverse >= 1``, ``cusp >= 0``).
    Of those, :data:`PROMISING_SHARE` of ``count`` with the least such sum (ties by index),
    the rest a fixed-seed sample of the others, in index order.
    """
    count = TREE_NODES if count is None else count
    extra = np.asarray(extra, dtype=float).reshape(-1, 3)
    through = distances(start, extra, radius) + distances(extra, goal, radius)
    eligible = np.flatnonzero(through < bound)
    if len(eligible) <= count:
        return extra[eligible]
    ranked = eligible[np.argsort(through[eligible], kind="stable")]
    best = ranked[:int(PROMISING_SHARE * count)]
    rest = ranked[len(best):]
    pick = np.random.default_rng(OptimizeSettings.seed).choice(len(rest), count - len(best),
                                                               replace=False)
    return extra[np.sort(np.concatenate([best, rest[pick]]))]


def optimize_solution(curves: list[Path], cost: Cost, planning_world, step: float, fine,
                      valid, deadline: float, extra=None) -> tuple[list[Path], dict]:
    """:func:`optimize` on a solution's curves for :func:`rs_ompl.plan`: new edges are free in
    the planner's padded world ``planning_world`` sampled every ``step`` metres or by the
    finer check ``fine`` (the tight-end stage's :class:`~rs_ompl.planning.manoeuvres.
    MotionCheck`, :func:`rs_ompl.planning.tight_end.fine_check`; ``None``: none), both
    compiled (:class:`rs_ompl.compiled.curve_check.CurveCheck`) where they have a world;
    ``extra``: more nodes (the planner's vertices, of which at most :data:`TREE_NODES`,
    chosen by :func:`tree_nodes`); returns the curves and the optimizer's statistics."""
    checks = [CurveCheck(planning_world, step)]
    if fine is not None:
        checks.append(CurveCheck(fine.world, fine.step) if fine.world is not None
                      else SampledCheck(fine.any_invalid, fine.step))
    steering = Steering(curves[0].turning_radius, cost)
    if extra is not None and len(extra):
        extra = tree_nodes(extra, curves[0].start, curves[-1].goal, steering.radius,
                           chain_cost(curves, cost))
    out = optimize(curves, steering, EdgeCheck(tuple(checks)), valid, deadline, extra=extra)
    stats = {"optimizer_cost_before": out.cost_before, "optimizer_cost_after": out.cost_after,
             "optimizer_rounds": out.rounds, "optimizer_checks": out.checks,
             "optimizer_time": out.seconds}
    return out.paths, stats
