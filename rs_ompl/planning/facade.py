"""``plan(scene, ...) -> PlanResult``: OMPL's planners on an FCL world, our space or OMPL's."""

from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np

from ..ompl_plugin.compat import seed_rng
from ..ompl_plugin.planners import RESOLUTION, default_planner
from ..rs.cost import Cost
from ..warmup import warm_up
from ..world.scene import Scene
from .chain import choose_chain, start_to_goal
from .optimize import OPTIMIZE_SHARE, optimize_solution
from .problem import (
    PARKING_COST,
    Problem,
    Worlds,
    attach_planner,
    build_problem,
    check_cost,
    check_max_iterations,
    planner_ends,
    validated_scene,
)
from .result import (
    PlanResult,
    planner_poses,
    recheck_solution,
    recover_edges,
    run_stats,
    solved_result,
)
from .run import SIMPLIFY_SHARE, Run, solve
from .tight_end import fine_check


def plan(scene, planner: str | None = None, time_limit: float = 2.0, space: str = "geometric",
         seed: int | None = None, simplify: bool = True,
         resolution: float = RESOLUTION, params: dict | None = None,
         progress_interval: float | None = None, grow_from: str = "auto",
         tight_end: bool = True, max_iterations: int | None = None,
         cost: Cost | None = PARKING_COST, optimize: bool = True) -> PlanResult:
    """Plan a path for ``scene`` (a :class:`Scene`, a scene/TPCAP file path or the name of a
    bundled scene).

    ``planner``: a key of :data:`PLANNERS` (``None``: :func:`default_planner`, the compiled RRT*
    on our space); ``time_limit``: seconds of planning (simplification adds at most
    ``SIMPLIFY_SHARE`` of it); ``space``: one of :data:`SPACES` (``"geometric"``,
    ``"ompl-batched"``, ``"ompl"``; with OMPL's space the result is OMPL's own curve, checked on
    its own); ``seed``: seeds OMPL's random numbers (with ``max_iterations`` the same seed
    repeats the same run, also within one process: the planner and its samplers are made after
    the seed); ``resolution``: the largest body motion (metres) between checked footprints;
    ``params``: OMPL planner parameters (e.g. ``{"range": 4.0, "goal_bias": 0.1}``) over the
    defaults of :func:`planner_params`; ``progress_interval``: when given (seconds),
    ``stats["progress"]`` samples ``[time, best cost, iterations]`` during planning (the anytime
    curve) and ``stats["first_solution_time"]`` records when the first exact solution appeared;
    ``grow_from``: ``"start"``, ``"goal"`` or ``"auto"``, the end the planner starts from (see
    :func:`tree_root`); ``tight_end``: when a short first solve (``PROBE_SHARE`` of the time
    limit) finds no exact solution, run the tight-end stage (:mod:`rs_ompl.planning.tight_end`):
    manoeuvres out of each end without room, whose poses with room become extra start or goal
    states of the planner, and exact shots between them; ``max_iterations``: also stop the
    planner after this many iterations in all (the probe after ``PROBE_SHARE`` of them), for
    planners that count them (RRT* and kin, ``"iterations INTEGER"``): with a generous
    ``time_limit`` the run no longer depends on the machine's speed; ``cost``: a
    :class:`rs_ompl.Cost`, what the planner minimises (forward metres + ``reverse`` x backward
    metres + ``cusp`` x gear changes; default :data:`PARKING_COST`; ``None`` or ``Cost()``: the
    length): with our space its edges are the weighted steering function's curves, with OMPL's
    space its shortest words priced by the cost (docs/planning.md, "Objective"); ``optimize``:
    with our space, run the gear-aware optimizer (:mod:`rs_ompl.planning.optimize`) on the
    solution for at most ``OPTIMIZE_SHARE`` of the time limit, taken from the planner's once it
    has a solution (it stops that much before the limit; without one it plans to the limit),
    which also pays the gear changes between edges. The kernels are compiled or loaded
    (:func:`rs_ompl.warmup.warm_up`) before the clock starts.
    """
    planner = default_planner(space) if planner is None else planner
    check_cost(cost, optimize)
    scene = validated_scene(scene, planner, time_limit, space, resolution, grow_from, seed)
    check_max_iterations(max_iterations)
    warm_up()  # before the clock: a fresh install's compilation is not planning time
    worlds = Worlds.of(scene, resolution)
    if seed is not None:
        seed_rng(seed)
    root, ends = planner_ends(worlds.true, scene, grow_from)
    problem = build_problem(space, scene, worlds, resolution, root, ends, cost)
    attach_planner(problem, scene, planner, params)
    if max_iterations is not None and \
            "iterations INTEGER" not in problem.algo.getPlannerProgressProperties():
        raise ValueError(f"max_iterations: planner {planner!r} does not count iterations")
    optimizing = optimize and space == "geometric"
    # once solved, the optimizer's share comes out of the time limit (equal budgets with it)
    reserve = float(time_limit) * (OPTIMIZE_SHARE if optimizing else 0.0)
    run = solve(problem, scene, worlds, planner, float(time_limit), resolution,
                progress_interval, tight_end, simplify, max_iterations, reserve)
    stats = run_stats(problem, run, worlds, planner, resolution, progress_interval)
    return _outcome(scene, planner, problem, run, worlds, stats, time_limit, optimizing)


def _outcome(scene: Scene, planner: str, problem: Problem, run: Run, worlds: Worlds,
             stats: dict, time_limit: float, optimize: bool = False) -> PlanResult:
    """The :class:`PlanResult` of a finished run: the solution's chain of poses from the
    scene's start to its goal, each edge's curve, re-checked on the true footprint; an
    unsolved result (with the reason) when any of that fails."""
    trees = () if run.stage is None else tuple(
        (scene.to_file_frame(t.poses), t.parent)
        for t in (run.stage.start_tree, run.stage.goal_tree) if t.tight)
    r = scene.vehicle.turning_radius
    empty = PlanResult(scene.name, planner, problem.kind, False, False, "", math.inf, 0,
                       np.zeros((0, 3)), (), run.elapsed, r, scene.origin, stats, trees)
    if not (run.exact or run.shot):
        reason = "approximate solution only" if run.solved else f"no solution: {run.status}"
        return replace(empty, reason=f"{reason} within {time_limit} s")
    path = problem.ss.getSolutionPath() if run.exact else None
    chain, source = choose_chain(run.stage, path, run.starts, run.goals, r,
                                 SIMPLIFY_SHARE * float(time_limit))
    stats["solution_from"] = source
    local = start_to_goal(chain, problem.root, scene)
    try:
        edges = recover_edges(problem, path, local, r)
    except ValueError as exc:  # OMPL's curve not recovered as segments (not seen so far)
        return replace(empty, reason=f"OMPL's curve not recovered: {exc}")
    problem_found = recheck_solution(worlds.true, edges, problem.step / 4.0)
    if problem_found:
        return replace(empty, reason=f"re-check failed: {problem_found}")
    curves = [e for e, _ in edges]
    if optimize:
        curves, local = _optimized(scene, curves, local, problem, run, worlds, stats, time_limit,
                                   planner)
    return solved_result(scene, planner, problem, run, local, curves, stats, trees,
                         worlds.true)


def _fine(run: Run, scene: Scene, stats: dict):
    """The finer check of the optimizer's edges: the tight-end stage's, or one like it."""
    if run.stage is not None and run.stage.checks is not None:
        return run.stage.checks.move
    return fine_check(scene, stats["resolution_m"])


def _optimized(scene: Scene, curves: list, local: list, problem: Problem, run: Run, worlds: Worlds,
               stats: dict, time_limit: float, planner: str) -> tuple[list, list]:
    """The solution after the gear-aware optimizer, re-checked on the true footprint (the
    input kept if that fails, which the optimizer's conservative checks should never let
    happen); its time, reading the planner's vertices included, is added to the run's."""
    t0 = time.perf_counter()
    extra = planner_poses(problem, planner)  # the wide round's nodes
    out, info = optimize_solution(curves, problem.cost or Cost(),
                                  worlds.planning, problem.step, _fine(run, scene, stats),
                                  worlds.planning.poses_valid,
                                  t0 + OPTIMIZE_SHARE * float(time_limit), extra)
    stats.update(info)
    if recheck_solution(worlds.true, [(c, None) for c in out], problem.step / 4.0):
        stats["optimizer_rejected"] = True
        out = curves
    else:
        local = [local[0]] + [tuple(c.goal) for c in out[:-1]] + [local[-1]]
    run.elapsed += time.perf_counter() - t0
    return out, local
