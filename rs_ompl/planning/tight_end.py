"""The tight-end stage: manoeuvre trees out of each end without room, exact shots between
them, and the glue that runs it for a scene.

The poses with room of each manoeuvre tree (:mod:`rs_ompl.planning.manoeuvres`) become extra
start states (or goal states) of OMPL's planner, and the manoeuvre from the end to the pose the
planner's path uses is stitched to that path. Exact shots (Hybrid A*'s analytic expansion,
:func:`best_shot`): between the poses of the two trees (every pose of one to the end and the
room poses of the other), the exact Reeds-Shepp curve is tried, shortest total first; the first
free one is a complete path without the planner. Its constants:
:mod:`rs_ompl.planning.stage_settings`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..compiled.curve_check import PoseCheck
from ..rs.solver import shortest_path
from ..world.collision import World
from ..world.scene import Scene
from .manoeuvres import Checks, ManoeuvreTree, MotionCheck, grow_refining
from .problem import path_step, planner_params
from .stage_settings import (
    EXTENSION_SEED,
    EXTENSION_TARGETS,
    STAGE_RESOLUTION,
    STAGE_SHARE,
    StageSettings,
)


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
    checks: Checks | None = None

    def shortcut(self, chain: list, deadline: float) -> list:
        """``chain`` with detours cut: from each pose, the exact curve to the farthest later
        pose of the chain that is free (by either check) replaces the poses in between;
        until ``deadline`` (``time.perf_counter()``), then the rest is kept as it is."""
        assert self.checks is not None
        r = self.checks.move.radius
        out, i = [chain[0]], 0
        while i < len(chain) - 1:
            j = i + 1
            for k in range(len(chain) - 1, i + 1, -1):
                if time.perf_counter() > deadline:
                    break
                path = shortest_path(chain[i], chain[k], r)
                if self.checks.room.path_free(path) or self.checks.move.path_free(path):
                    j = k
                    break
            out.append(chain[j])
            i = j
        return out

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
              cancelled: Callable[[], bool] | None = None, grow_start: bool = True) -> Stage:
    """Grow both manoeuvre trees (the start end's first; not at all when ``grow_start`` is
    false) and look for an exact shot, within ``settings.time_limit`` seconds in all;
    ``cancelled()`` (e.g. Ctrl-C) stops it early."""
    t0 = time.perf_counter()
    deadline = t0 + settings.time_limit
    if grow_start:
        a = grow_refining(start, checks, settings, deadline, cancelled)
    else:
        a = ManoeuvreTree(tuple(start), np.array([start], dtype=float), np.array([-1]),
                          np.zeros(1), (0,), 0.0, 0)
    b = grow_refining(goal, checks, settings, deadline, cancelled)
    shot = None
    if (a.tight or b.tight) and not (cancelled is not None and cancelled()):
        shot = best_shot(a, b, checks, settings, deadline)
    return Stage(a, b, shot, time.perf_counter() - t0, checks)


def fine_check(scene: Scene, resolution: float) -> MotionCheck:
    """The stage's motion check: curves sampled and checked at :data:`STAGE_RESOLUTION` (or
    the planner's ``resolution``, metres, if finer) in a world padded by half of it (the
    gear-aware optimizer's finer check too, whether the stage ran or not)."""
    fine = min(resolution, STAGE_RESOLUTION)
    return compiled_check(World(scene, padding=0.5 * fine), path_step(scene.vehicle, fine),
                          scene.vehicle.turning_radius)


def compiled_check(world: World, step: float, radius: float) -> MotionCheck:
    """A :class:`MotionCheck` of ``world`` whose answers are the world's, by the compiled
    footprint test (:class:`rs_ompl.compiled.curve_check.PoseCheck`: FCL only for the poses
    it leaves open; in a tight slot the world's own pre-filter leaves every pose to FCL)."""
    rows = PoseCheck(world)
    return MotionCheck(rows.first_invalid, rows.any_invalid, step, radius, world)


def run_scene_stage(scene: Scene, planning_world: World, ends, resolution: float,
               time_limit: float, cancelled=None, grow_start: bool = True) -> Stage:
    """The tight-end stage for the planner's start end ``ends[0]`` (only if ``grow_start``)
    and goal end ``ends[1]``: manoeuvres checked at :data:`STAGE_RESOLUTION` (or the
    planner's, if finer) or by the planner's own check, the room test with the planner's."""
    r = scene.vehicle.turning_radius
    move = fine_check(scene, resolution)
    room = compiled_check(planning_world, path_step(scene.vehicle, resolution), r)
    settings = StageSettings(reach=planner_params(scene)["range"],
                             time_limit=STAGE_SHARE * time_limit)
    return run_stage(ends[0], ends[1], Checks(move, room, extension_targets(scene)), settings,
                     cancelled, grow_start)


def extension_targets(scene: Scene, count: int = EXTENSION_TARGETS) -> np.ndarray:
    """``count`` states ``(x, y, yaw)`` uniform in the bounds (as OMPL's uniform sampler
    draws them) from a fixed seed, so the room test does not depend on OMPL's random
    numbers and is the same on every run."""
    rng = np.random.default_rng(EXTENSION_SEED)
    xmin, xmax, ymin, ymax = scene.bounds
    return np.column_stack([rng.uniform(xmin, xmax, count), rng.uniform(ymin, ymax, count),
                            rng.uniform(-math.pi, math.pi, count)])


def end_poses(stage: Stage | None, ends) -> tuple[list, list]:
    """The planner's start states and goal states: each end, and the poses with room of its
    manoeuvre tree when it was tight."""
    starts, goals = [tuple(ends[0])], [tuple(ends[1])]
    if stage is not None:
        for tree, out in ((stage.start_tree, starts), (stage.goal_tree, goals)):
            if tree.tight:
                out.extend(tree.room_poses())
    return starts, goals

