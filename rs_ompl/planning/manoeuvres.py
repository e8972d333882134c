"""Manoeuvre trees: short manoeuvres out of a tight start or goal (the tight-end stage's search).

A tree planner leaves its root only along Reeds-Shepp extensions of its range that are free;
from a car wedged in a parallel gap or a bay, none is, and the tree never grows. The stage
grows a small *manoeuvre tree* from such an end instead: a Dijkstra search (by length driven)
over six motion primitives, full lock left, straight and full lock right, forwards and
backwards, each driven as far as it is free, at most ``max_move``. (Fixed shorter moves as
well, 0.05, 0.15 and 0.4 m, made the search on TPCAP Case 7 three times slower, 840 against
254 poses, for a final path 14 % shorter, 8.9 against 10.3 m.) A pose has *room* when at
least ``room_needed`` of the six primitives are free over the planner's whole range by the
planner's own motion check (so the pose is valid for the planner); a pose with room is a
leaf. The search stops at ``max_room`` poses with room, when the poses left are
``room_slack`` longer to reach than the first pose with room, at ``max_nodes`` expanded
poses, or at its time budget; it runs on a coarse grid first and on finer ones only when that
finds no room (:func:`grow_refining`).

Moves are certified by either of two checks, both conservative for the true footprint (no
body point moves more than twice the padding between two checked footprints): the planner's
own (its resolution and padding), and a finer one
(:data:`rs_ompl.planning.stage_settings.STAGE_RESOLUTION`), because the ways out of the
tightest slots (TPCAP Case 7) pass closer to the walls than the planner's padding allows.

Independent of OMPL and of the state space; the caller passes the checks.
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from ..rs.path import Path, Segment, advance
from ..rs.solver import shortest_path
from .stage_settings import LONG_MOVE_MIN, LONG_MOVE_NODES, PRIMITIVES, StageSettings

# ``first_invalid(poses) -> index of the first invalid pose or -1`` and ``any_invalid(poses)``
FirstInvalid = Callable[[np.ndarray], int]
AnyInvalid = Callable[[np.ndarray], bool]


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
    """A motion check for the stage: exact curves sampled every ``step`` metres of rear-axle
    travel, checked by ``first_invalid`` / ``any_invalid`` (a padded world); ``world``: that
    world, when there is one (for compiled checks of the same poses)."""

    def __init__(self, first_invalid: FirstInvalid, any_invalid: AnyInvalid, step: float,
                 turning_radius: float, world=None):
        self.first_invalid = first_invalid
        self.any_invalid = any_invalid
        self.world = world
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

    def path_free(self, path: Path) -> bool:
        self.checks += 1
        return not self.any_invalid(path.sample(self.step))


def grid_key(pose, settings: StageSettings) -> tuple[int, int, int]:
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
        if extent >= settings.min_move:
            seg = Segment(steer, gear, extent)
            moves.append((advance(pose, seg, extent, checks.move.radius), extent))
    return moves, free


@dataclass(frozen=True, eq=False)
class Checks:
    """The stage's checks: ``move``, the fine one (see
    :data:`~rs_ompl.planning.stage_settings.STAGE_RESOLUTION`), and ``room``, the planner's
    own motion check (its resolution and padding); a primitive free by ``room`` starts at a
    pose that is valid for the planner, so every pose with room can be a start or goal state.
    ``targets``
    ``(K, 3)``: states drawn as the planner draws its samples (uniform in the bounds), for
    :func:`free_extensions`; ``None``: room by the primitives alone."""

    move: MotionCheck
    room: MotionCheck
    targets: np.ndarray | None = None


def path_head(path: Path, length: float) -> Path:
    """The first ``length`` metres of ``path`` (all of it if shorter)."""
    if path.length <= length:
        return path
    segments, left = [], length
    for seg in path.segments:
        take = min(seg.length, left)
        segments.append(Segment(seg.steer, seg.gear, take))
        left -= take
        if left <= 0.0:
            break
    return Path(path.start, path.pose_at(length), path.turning_radius, tuple(segments))


def free_extensions(pose, checks: Checks, reach: float, enough: int) -> int:
    """How many of the planner's extensions from ``pose`` towards ``checks.targets`` are free
    by the planner's check (counting stops at ``enough``). A tree planner extends its nearest
    vertex along the exact curve towards a random sample, cut at its range: this is the share
    of those that would succeed from ``pose``. A pose whose only free way out is a primitive
    the planner's curves almost never begin with (a straight reverse out of a bay: Reeds-Shepp
    words begin with an arc) has room by the primitives but not by this."""
    free = 0
    for target in checks.targets:
        path = path_head(shortest_path(tuple(pose), tuple(target), checks.room.radius), reach)
        free += checks.room.path_free(path)
        if free >= enough:
            break
    return free


def grow(end, checks: Checks, settings: StageSettings, deadline: float | None = None,
         cancelled: Callable[[], bool] | None = None) -> ManoeuvreTree:
    """The manoeuvre tree from ``end`` (see the module docstring): Dijkstra by length driven;
    ``deadline`` is a ``time.perf_counter()`` value after which the search stops."""
    t0 = time.perf_counter()
    deadline = t0 + settings.time_limit if deadline is None else deadline
    checks0 = checks.move.checks + checks.room.checks
    poses, parent, cost = [tuple(end)], [-1], [0.0]
    seen = {grid_key(end, settings): 0}
    heap = [(0.0, 0)]
    room: list[int] = []
    done = set()
    while heap and len(room) < settings.max_room and len(done) < settings.max_nodes \
            and time.perf_counter() < deadline and not (cancelled is not None and cancelled()):
        _, i = heapq.heappop(heap)
        if i in done:
            continue
        c = cost[i]
        if room and c > cost[room[0]] + settings.room_slack:
            break  # the rest would be longer ways out than the cheapest by more than the slack
        done.add(i)
        moves, free = _moves(checks, poses[i], settings)
        if free >= settings.room_needed and (
                checks.targets is None or free_extensions(
                    poses[i], checks, settings.reach, settings.min_free_extensions)
                >= settings.min_free_extensions):
            room.append(i)
            continue  # a pose with room is a leaf (the end itself: no manoeuvre needed)
        for pose, length in moves:
            k = grid_key(pose, settings)
            j = seen.get(k)
            if j is None:
                seen[k] = j = len(poses)
                poses.append(pose)
                parent.append(i)
                cost.append(c + length)
                heapq.heappush(heap, (c + length, j))
            elif j not in done and c + length < cost[j]:
                poses[j], parent[j], cost[j] = pose, i, c + length
                heapq.heappush(heap, (c + length, j))
    return ManoeuvreTree(tuple(end), np.array(poses, dtype=float), np.array(parent, dtype=int),
                         np.array(cost), tuple(room), time.perf_counter() - t0,
                         checks.move.checks + checks.room.checks - checks0)


def grow_refining(end, checks: Checks, settings: StageSettings, deadline: float,
                  cancelled: Callable[[], bool] | None = None) -> ManoeuvreTree:
    """:func:`grow` on each grid of ``settings.cells`` in turn (coarse first) until one finds
    a pose with room: a coarse grid merges poses a tight way out needs apart, a fine one
    spends its node budget close to the end."""
    if checks.targets is not None and _moves(checks, end, settings)[1] >= settings.room_needed:
        # room by the primitives, not by the planner's extensions: long moves first (see
        # :data:`LONG_MOVE_NODES`)
        cell, yaw_cell = settings.cells[0]
        tree = grow(end, checks, replace(settings, cell=cell, yaw_cell=yaw_cell,
                                         max_move=settings.reach, max_nodes=LONG_MOVE_NODES,
                                         min_move=LONG_MOVE_MIN * settings.reach),
                    deadline, cancelled)
        if tree.room:
            return tree
    tree = None
    for cell, yaw_cell in settings.cells:
        tree = grow(end, checks, replace(settings, cell=cell, yaw_cell=yaw_cell), deadline,
                    cancelled)
        if tree.room:
            break
    return tree
