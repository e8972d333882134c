"""The result: :class:`PlanResult`, the recovery of each edge's curve, the re-check of the
solution on the true footprint, and the run's counters."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..jsonsafe import dumps
from ..ompl_plugin.compat import ob, to_ompl_yaw
from ..ompl_plugin.ompl_curve import ompl_edge
from ..ompl_plugin.planners import COMPILED_PLANNERS
from ..ompl_plugin.state_space import GeometricReedsSheppStateSpace
from ..rs.metrics import nonempty, path_quality, segments_of
from ..rs.path import Path, Segment
from ..rs.solver import shortest_path
from ..world.collision import World
from ..world.scene import Scene, to_file_frame, to_local_frame
from .problem import PINS_STATES, Problem, Worlds, state_pose
from .quality import plan_quality
from .run import Run
from .tight_end import Stage


@dataclass(frozen=True, eq=False)
class PlanResult:
    """The outcome of :func:`plan`. Poses are in the scene file's frame (metres, radians).

    ``states``: the planner's states ``(K, 3)``; ``segments``: the Reeds-Shepp segments of each
    of the ``K - 1`` edges; ``planning_time`` (s) covers planning and simplification;
    ``stats``: planner and checker counters; ``quality``: what a driver pays for the path
    (:func:`rs_ompl.planning.quality.plan_quality`: cusps, backward metres, weighted cost,
    pieces shorter than the car, least clearance; empty when not solved). Segments of zero
    length (up to :data:`rs_ompl.rs.metrics.EMPTY_LENGTH`) are never listed.
    """

    scene: str
    planner: str
    space: str
    solved: bool
    exact: bool
    reason: str
    length: float
    cusps: int
    states: np.ndarray
    segments: tuple
    planning_time: float
    turning_radius: float
    origin: tuple[float, float] = (0.0, 0.0)
    stats: dict = field(default_factory=dict)
    # the tight-end stage's manoeuvre trees (when it ran): ``(poses (N, 3), parent (N,))`` each,
    # poses in the scene file's frame
    trees: tuple = ()
    quality: dict = field(default_factory=dict)

    def edges(self) -> list[Path]:
        """The Reeds-Shepp path of each edge, in the local frame (origin subtracted)."""
        local = to_local_frame(self.states, self.origin)
        return [Path(tuple(local[i]), tuple(local[i + 1]), self.turning_radius, segs)
                for i, segs in enumerate(self.segments)]

    def poses(self, step: float = 0.1) -> np.ndarray:
        """Poses at most ``step`` metres apart along the whole path, ``(N, 3)``; the first is the
        start state and the last exactly the final state."""
        if len(self.states) == 0:
            return np.zeros((0, 3))
        parts = [to_local_frame(self.states[:1], self.origin)]
        for path in self.edges():
            parts.append(path.sample(step)[1:])
        out = to_file_frame(np.concatenate(parts), self.origin)
        out[-1] = self.states[-1]
        return out

    def to_dict(self, step: float = 0.1) -> dict:
        return {
            "scene": self.scene, "planner": self.planner, "space": self.space,
            "solved": self.solved, "exact": self.exact, "reason": self.reason,
            "length": self.length, "cusps": self.cusps, "planning_time": self.planning_time,
            "turning_radius": self.turning_radius, "quality": self.quality, "stats": self.stats,
            "states": self.states.tolist(),
            "segments": [[{"steer": s.steer, "gear": s.gear, "length": s.length} for s in e]
                         for e in self.segments],
            "poses_step": step, "poses": self.poses(step).tolist() if self.solved else [],
        }

    def to_json(self, step: float = 0.1) -> str:
        """Strict JSON (no ``Infinity``/``NaN``: an unsolved length is ``null``)."""
        return dumps(self.to_dict(step))


def run_stats(problem: Problem, run: Run, worlds: Worlds, planner: str,
               resolution: float, progress_interval: float | None) -> dict:
    """The counters of ``stats`` (see :class:`PlanResult`)."""
    monitor = run.monitor
    stats = {"validity_checks": problem.validity_checks[0],
             "collision_checks": worlds.planning.checks, "resolution_m": resolution,
             "path_step_m": problem.step, "grown_from": problem.root}
    for name, value in (("iterations", monitor.property("iterations INTEGER")),
                        ("best_cost", monitor.best_cost())):
        if not math.isnan(value):
            stats[name] = value
    if progress_interval is not None:
        stats["progress"] = monitor.samples
    stats["first_solution_time"] = monitor.first_solution
    if planner not in PINS_STATES:
        stats["vertices"] = int(planner_data(problem).numVertices())
    if isinstance(problem.space, GeometricReedsSheppStateSpace):
        stats.update(distance_calls=problem.space.distance_calls,
                     interpolate_calls=problem.space.interpolate_calls,
                     solves=problem.space.solves)
    if problem.validator is not None:
        stats.update(motions_checked=problem.validator.motions_checked,
                     motion_poses_checked=problem.validator.poses_checked)
    if run.stage is not None:
        stats.update(stage_stats(run.stage))
    return stats



def planner_data(problem: Problem):
    """The planner's tree (or roadmap) as OMPL's ``PlannerData`` (not for
    :data:`PINS_STATES`, whose data keeps every sample alive)."""
    data = ob.PlannerData(problem.si)
    problem.algo.getPlannerData(data)
    return data


def planner_poses(problem: Problem, planner: str) -> np.ndarray:
    """The planner's tree (or roadmap) vertices as poses ``(K, 3)`` in the planning frame
    (none for the planners whose data is not read, :data:`PINS_STATES`); the compiled
    planners' straight from their arrays (their planner data builds an OMPL state per vertex:
    ~0.1 s per 4,000 vertices, inside the optimizer's budget)."""
    if planner in PINS_STATES:
        return np.zeros((0, 3))
    core = getattr(problem.algo, "core", None) if planner in COMPILED_PLANNERS else None
    if core is not None:  # the compiled planners' vertices, without an OMPL state each
        return np.asarray(core.edges()[0], dtype=float).reshape(-1, 3)
    data = planner_data(problem)
    poses = [state_pose(data.getVertex(k).getState()) for k in range(data.numVertices())]
    return np.array(poses, dtype=float).reshape(-1, 3)


def recover_edges(problem: Problem, path, local: list, r: float) -> list[tuple[Path, object]]:
    """Each edge of ``local`` as ``(curve, poses)``. With OMPL's space, an edge between two
    consecutive states of the planner's path (either way round) is OMPL's own curve
    (:func:`ompl_edge`: its segments, and OMPL's poses at a quarter of the planner's step);
    every other edge (the stage's manoeuvres and shots, and all of ours) is our curve, poses
    ``None``. With our space and a cost, an edge of the planner's path is the weighted curve
    the planner checked (from the scene's start towards its goal: the space drives a tree
    grown from the goal backwards), the stage's edges the shortest curves it checked.
    ValueError when OMPL's curve is not recovered."""
    index = {}
    steer = problem.space.cost if problem.kind == "geometric" else None
    if path is not None and (problem.kind != "geometric" or steer is not None):
        keys = [ompl_key(state_pose(path.getState(k))) for k in range(path.getStateCount())]
        index = {pair: k for k, pair in enumerate(zip(keys, keys[1:], strict=False))}
    edges = []
    for a, b in zip(local, local[1:], strict=False):
        k, flipped = index.get((ompl_key(a), ompl_key(b))), False
        if k is None:
            k = index.get((ompl_key(b), ompl_key(a)))
            flipped = k is not None
        if k is None:
            edges.append((shortest_path(a, b, r), None))
            continue
        if problem.kind == "geometric":
            edges.append((shortest_path(a, b, r, cost=steer), None))
            continue
        curve, poses = ompl_edge(problem.space, problem.si, path.getState(k),
                                 path.getState(k + 1), r, problem.step / 4.0)
        edges.append((curve.reversed(), poses[::-1]) if flipped else (curve, poses))
    return edges


def ompl_key(pose) -> tuple[float, float, float]:
    """A pose as OMPL stores it (yaw in ``[-pi, pi)``), to match chain poses to its states."""
    return (float(pose[0]), float(pose[1]), to_ompl_yaw(float(pose[2])))


def recheck_solution(world: World, edges: list[tuple[Path, object]], step: float) -> str | None:
    """Re-check every edge on the true footprint, each on its own curve: our curves sampled
    at ``step``, OMPL's on OMPL's own poses."""
    for i, (edge, poses) in enumerate(edges):
        poses = edge.sample(step) if poses is None else poses
        bad = world.first_invalid(poses)
        if bad >= 0:
            return f"edge {i} invalid at pose {tuple(np.round(poses[bad], 3))}"
    return None


def listed_segments(edges: list[Path]) -> tuple[tuple[Segment, ...], ...]:
    """Each edge's segments as a result lists them: zero-length pieces (up to
    :data:`rs_ompl.rs.metrics.EMPTY_LENGTH`) dropped."""
    return tuple(tuple(Segment(*s) for s in nonempty(e.segments)) for e in edges)


def solved_result(scene: Scene, planner: str, problem: Problem, run: Run, local: list,
                  edges: list[Path], stats: dict, trees: tuple, world: World) -> PlanResult:
    """Result: the solved :class:`PlanResult` in the scene file's frame, its segments without
    zero-length pieces, its quality measured on ``world`` (the true footprint's) and priced
    by the plan's cost (``problem.cost``; ``None``: the length)."""
    r = scene.vehicle.turning_radius
    segments = listed_segments(edges)
    result = PlanResult(scene.name, planner, problem.kind, True, True, "exact solution",
                        math.fsum(e.length for e in edges),
                        path_quality(segments_of(edges), scene.vehicle.length).cusps,
                        scene.to_file_frame(np.array(local)), segments, run.elapsed, r,
                        scene.origin, stats, trees)
    return replace(result, quality=plan_quality(scene, result, problem.cost, world))



def stage_stats(stage: Stage) -> dict:
    trees = (stage.start_tree, stage.goal_tree)
    return {"tight_end_poses": stage.tight_poses, "tight_end_time": stage.seconds,
            "tight_end_nodes": sum(len(t.poses) for t in trees if t.tight),
            "tight_end_checks": sum(t.checks for t in trees),
            "tight_end_shot": stage.shot.length if stage.shot is not None else None}

