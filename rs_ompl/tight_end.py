"""The tight-end stage: short manoeuvres out of a tight start or goal, grown before planning.

A tree planner leaves its root only along Reeds-Shepp extensions of its range that are free;
from a car wedged in a parallel gap or a bay, none is, and the tree never grows. This stage
grows a small *manoeuvre tree* from such an end instead: a Dijkstra search (by path length)
over six motion primitives, full lock left, straight and full lock right, forwards and
backwards, each driven as far as it is free (up to the planner's range) and also half as far.
Every primitive is checked with the planner's motion check (the exact curve, sampled at the
planner's step, against the planner's padded world), so what the stage finds the planner could
have driven. A pose has *room* when at least ``room_needed`` of the six primitives are free
over the whole range; the search stops at ``max_room`` poses with room, at ``max_nodes``
poses, or at its time budget. The poses with room become extra start states (or goal states)
of OMPL's planner, and the manoeuvre from the end to the pose the solution uses is stitched in
front of (or behind) the planner's path.

Exact shots (Hybrid A*'s analytic expansion, :func:`best_shot`): from every pose of one tree,
the exact Reeds-Shepp curve to the other end and to its poses with room is tried, shortest
total first; the first free one is a complete path that needs no planner.

Everything here is independent of OMPL and of the state space (``geometric`` and ``ompl``
share it); the caller passes the motion check.
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from .rs.path import Path, Segment, advance
from .rs.solver import distance, shortest_path

PRIMITIVES = tuple((steer, gear) for gear in (1, -1) for steer in "LSR")

# ``first_invalid(poses) -> index of the first invalid pose or -1`` and ``any_invalid(poses)``
FirstInvalid = Callable[[np.ndarray], int]
AnyInvalid = Callable[[np.ndarray], bool]


@dataclass(frozen=True)
class StageSettings:
    """Knobs of the stage (metres, seconds).

    ``reach``: the room test length (the planner's range); ``room_needed``: free primitives
    (of six) for a pose to have room; ``max_room``: stop after this many poses with room;
    ``max_nodes``: poses expanded at most; ``time_limit``: seconds for both ends together;
    ``min_move``: shorter free moves are not added; ``cell`` and ``yaw_cell``: the grid
    (metres, radians) under which two poses count as the same (``cells``: the cell sizes
    :func:`grow_refining` tries in turn); ``shot_reach``: exact shots are
    tried only between poses at most this far apart (Reeds-Shepp length); ``max_shots``: shots
    checked at most.
    """

    reach: float
    room_needed: int = 1
    max_room: int = 6
    max_nodes: int = 3000
    time_limit: float = 2.0
    min_move: float = 0.02
    cell: float = 0.05
    cells: tuple[tuple[float, float], ...] = ((0.1, math.radians(3.0)),
                                              (0.05, math.radians(1.5)),
                                              (0.04, math.radians(1.0)))
    yaw_cell: float = math.radians(1.0)
    shot_reach: float = 15.0
    max_shots: int = 300
    short_moves: tuple[float, ...] = (0.05, 0.15, 0.4, 1.0)
    pull: float = 0.0
    gate_shots: int = 40
    gate_share: float = 0.05
    max_move: float = 0.5


@dataclass(frozen=True, eq=False)
class ManoeuvreTree:
    """A manoeuvre tree grown from ``end``: ``poses`` ``(N, 3)``, ``parent`` (-1 at the root),
    ``cost`` (metres driven from ``end``), ``room``: indices of the poses with room (``(0,)``
    when the end itself has room: no manoeuvre needed), ``seconds`` spent, ``checks``: motion
    checks made."""

    end: tuple[float, float, float]
    poses: np.ndarray
    parent: np.ndarray
    cost: np.ndarray
    room: tuple[int, ...]
    seconds: float
    checks: int

    @property
    def tight(self) -> bool:
        """Whether the end lacked room (the stage grew a manoeuvre tree)."""
        return self.room != (0,)

    def chain(self, index: int) -> list[tuple[float, float, float]]:
        """Poses from ``end`` to pose ``index`` along the tree."""
        out = []
        while index >= 0:
            out.append(tuple(float(v) for v in self.poses[index]))
            index = int(self.parent[index])
        return out[::-1]

    def room_poses(self) -> list[tuple[float, float, float]]:
        return [tuple(float(v) for v in self.poses[i]) for i in self.room]


class MotionCheck:
    """The planner's motion check for the stage: exact curves sampled every ``step`` metres
    of rear-axle travel, checked by ``first_invalid`` / ``any_invalid`` (the padded world)."""

    def __init__(self, first_invalid: FirstInvalid, any_invalid: AnyInvalid, step: float,
                 turning_radius: float):
        self.first_invalid = first_invalid
        self.any_invalid = any_invalid
        self.step = float(step)
        self.radius = float(turning_radius)
        self.checks = 0

    def free_extent(self, pose, steer: str, gear: int, length: float) -> float:
        """How far (metres, at most ``length``) the primitive from ``pose`` is free: the arc
        length of the last valid sample before the first invalid one."""
        seg = Segment(steer, gear, length)
        path = Path(tuple(pose), advance(pose, seg, length, self.radius), self.radius, (seg,))
        poses = path.sample(self.step)
        self.checks += 1
        bad = int(self.first_invalid(poses))
        if bad < 0:
            return length
        return length * max(bad - 1, 0) / (len(poses) - 1)

    def prefix_free(self, path: Path, length: float) -> bool:
        """Whether the first ``length`` metres of ``path`` are free."""
        end = min(length, path.length)
        n = max(1, math.ceil(end / self.step))
        poses = np.array([path.pose_at(s) for s in np.linspace(0.0, end, n + 1)])
        self.checks += 1
        return not self.any_invalid(poses)

    def path_free(self, path: Path) -> bool:
        self.checks += 1
        return not self.any_invalid(path.sample(self.step))


def _key(pose, settings: StageSettings) -> tuple[int, int, int]:
    return (round(pose[0] / settings.cell), round(pose[1] / settings.cell),
            round(pose[2] / settings.yaw_cell) % round(2 * math.pi / settings.yaw_cell))


def _moves(checks: Checks, pose, settings: StageSettings):
    """Free moves from ``pose`` (successor pose, length) and how many primitives are free over
    the whole reach for the planner (its padded world).

    A move is certified free by either check: the planner's (cheap, coarse, padded by half its
    resolution) or the fine one; both are conservative for the true footprint, so the fine
    check runs only where the planner's stops short."""
    moves, free = [], 0
    for steer, gear in PRIMITIVES:
        extent = checks.room.free_extent(pose, steer, gear, settings.max_move)
        if extent < settings.max_move:
            extent = max(extent, checks.move.free_extent(pose, steer, gear, settings.max_move))
        elif checks.room.free_extent(pose, steer, gear, settings.reach) >= settings.reach:
            free += 1
        for length in (extent, *(m for m in settings.short_moves if m < extent)):
            if length >= settings.min_move:
                seg = Segment(steer, gear, length)
                moves.append((advance(pose, seg, length, checks.move.radius), length))
    return moves, free


@dataclass(frozen=True)
class Checks:
    """The stage's checks: ``move`` for manoeuvres (a fine resolution, see
    :data:`rs_ompl.planning.STAGE_RESOLUTION`), ``room`` the planner's own motion check for
    the room test, ``valid`` the planner's state validity (a pose with room must pass it)."""

    move: MotionCheck
    room: MotionCheck
    valid: Callable[[tuple], bool]


def free_share(end, check: MotionCheck, settings: StageSettings, bounds) -> float:
    """The share of ``gate_shots`` extensions from ``end`` (the first ``reach`` metres of the
    exact curve towards random poses in ``bounds``, a fixed random sequence) that the planner's
    check passes; it stops counting once ``gate_share`` is reached."""
    rng = np.random.default_rng(12345)
    xmin, xmax, ymin, ymax = bounds
    need = math.ceil(settings.gate_share * settings.gate_shots)
    free = 0
    for k in range(settings.gate_shots):
        target = (rng.uniform(xmin, xmax), rng.uniform(ymin, ymax), rng.uniform(-math.pi, math.pi))
        if check.prefix_free(shortest_path(tuple(end), target, check.radius), settings.reach):
            free += 1
            if free >= need:
                return free / (k + 1)
    return free / settings.gate_shots


def grow(end, checks: Checks, settings: StageSettings,
         deadline: float | None = None, towards=None,
         cancelled: Callable[[], bool] | None = None) -> ManoeuvreTree:
    """The manoeuvre tree from ``end`` (see the module docstring); ``deadline`` is a
    ``time.perf_counter()`` value after which the search stops; ``towards``: the other end,
    whose Reeds-Shepp distance (times ``settings.pull``) is added to the search order."""
    def order(cost: float, pose) -> float:
        if towards is None or settings.pull <= 0.0:
            return cost
        return cost + settings.pull * distance(pose, towards, checks.move.radius)

    t0 = time.perf_counter()
    deadline = t0 + settings.time_limit if deadline is None else deadline
    checks0 = checks.move.checks + checks.room.checks
    poses, parent, cost = [tuple(end)], [-1], [0.0]
    seen = {_key(end, settings): 0}
    heap = [(0.0, 0)]
    room: list[int] = []
    done = set()
    while heap and len(room) < settings.max_room and len(done) < settings.max_nodes \
            and time.perf_counter() < deadline and not (cancelled is not None and cancelled()):
        _, i = heapq.heappop(heap)
        if i in done:
            continue
        c = cost[i]
        done.add(i)
        moves, free = _moves(checks, poses[i], settings)
        if free >= settings.room_needed and checks.valid(poses[i]):
            room.append(i)
            if i == 0:
                break  # the end has room: no manoeuvre needed
            continue  # a pose with room is a leaf: the planner goes on from there
        for pose, length in moves:
            k = _key(pose, settings)
            j = seen.get(k)
            if j is None:
                seen[k] = j = len(poses)
                poses.append(pose)
                parent.append(i)
                cost.append(c + length)
                heapq.heappush(heap, (order(c + length, pose), j))
            elif j not in done and c + length < cost[j]:
                poses[j], parent[j], cost[j] = pose, i, c + length
                heapq.heappush(heap, (order(c + length, pose), j))
    return ManoeuvreTree(tuple(end), np.array(poses, dtype=float), np.array(parent, dtype=int),
                         np.array(cost), tuple(room), time.perf_counter() - t0,
                         checks.move.checks + checks.room.checks - checks0)


def grow_refining(end, checks: Checks, settings: StageSettings, deadline: float, towards,
                  cancelled: Callable[[], bool] | None = None) -> ManoeuvreTree:
    """:func:`grow` on each grid of ``settings.cells`` in turn (coarse first) until one finds
    a pose with room: a coarse grid merges poses a tight way out needs apart, a fine one
    spends its node budget close to the end."""
    tree = None
    for cell, yaw_cell in settings.cells:
        tree = grow(end, checks, replace(settings, cell=cell, yaw_cell=yaw_cell), deadline,
                    towards, cancelled)
        if tree.room:
            break
    return tree


@dataclass(frozen=True)
class Shot:
    """A complete path found by an exact shot: pose ``i`` of the first tree, pose ``j`` of the
    second, and the total length (manoeuvres and shot)."""

    i: int
    j: int
    length: float


def best_shot(a: ManoeuvreTree, b: ManoeuvreTree, checks: Checks,
              settings: StageSettings, deadline: float) -> Shot | None:
    """The shortest free complete path made of a manoeuvre of ``a``, one exact Reeds-Shepp
    shot, and a manoeuvre of ``b`` (driven backwards), trying the shots from every pose of
    ``a`` to the end and the room poses of ``b`` and from the room poses of ``a`` to every pose
    of ``b``, shortest total first; ``None`` when none of the first ``max_shots`` is free
    (by the planner's check or, where that fails, the fine one)."""
    r = checks.move.radius
    pairs = {(i, j) for i in range(len(a.poses)) for j in (0, *b.room)}
    pairs |= {(i, j) for i in (0, *a.room) for j in range(len(b.poses))}
    candidates = []
    for i, j in pairs:
        gap = float(np.hypot(*(a.poses[i, :2] - b.poses[j, :2])))
        if gap <= settings.shot_reach:
            candidates.append((a.cost[i] + gap + b.cost[j], i, j))
    candidates.sort()
    tried = 0
    best: Shot | None = None
    for bound, i, j in candidates:
        if best is not None and bound >= best.length:
            break
        if tried >= settings.max_shots or time.perf_counter() > deadline:
            break
        path = shortest_path(tuple(a.poses[i]), tuple(b.poses[j]), r)
        total = a.cost[i] + path.length + b.cost[j]
        if path.length > settings.shot_reach or (best is not None and total >= best.length):
            continue
        tried += 1
        if checks.room.path_free(path) or checks.move.path_free(path):
            best = Shot(i, j, float(total))
    return best


@dataclass(frozen=True, eq=False)
class Stage:
    """What the stage found: the manoeuvre trees of the planner's start end and goal end, the
    best exact shot between them (``None`` if none is free) and the seconds it took."""

    start_tree: ManoeuvreTree
    goal_tree: ManoeuvreTree
    shot: Shot | None
    seconds: float

    @property
    def tight_poses(self) -> int:
        """Poses with room handed to the planner besides the ends themselves."""
        return sum(len(t.room) for t in (self.start_tree, self.goal_tree) if t.tight)

    def shot_chain(self) -> list[tuple[float, float, float]]:
        """The poses of the shot's complete path, from the start end to the goal end."""
        assert self.shot is not None
        return (self.start_tree.chain(self.shot.i)
                + self.goal_tree.chain(self.shot.j)[::-1])


def run_stage(start, goal, checks: Checks, settings: StageSettings,
              cancelled: Callable[[], bool] | None = None) -> Stage:
    """Grow both manoeuvre trees (the start end's first) and look for an exact shot, within
    ``settings.time_limit`` seconds in all; ``cancelled()`` (e.g. Ctrl-C) stops it early."""
    t0 = time.perf_counter()
    deadline = t0 + settings.time_limit
    a = grow_refining(start, checks, settings, deadline, goal, cancelled)
    b = grow_refining(goal, checks, settings, deadline, start, cancelled)
    shot = None
    if (a.tight or b.tight) and not (cancelled is not None and cancelled()):
        shot = best_shot(a, b, checks, settings, deadline)
    return Stage(a, b, shot, time.perf_counter() - t0)
