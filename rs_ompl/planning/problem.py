"""Problem set-up: argument checks, the worlds, OMPL's space, SimpleSetup, validity checker,
motion validator and planner for one :func:`rs_ompl.planning.plan` call.

``space="geometric"`` plans with :class:`GeometricReedsSheppStateSpace` (our metric and curves)
and :class:`ReedsSheppMotionValidator`; ``space="ompl"`` plans with OMPL's built-in
``ReedsSheppStateSpace`` and the ``ReedsSheppMotionValidator`` OMPL installs for it;
``space="ompl-batched"`` with OMPL's space and OMPL's own curve checked in one batch like ours
(:class:`OmplCurveMotionValidator`); all at the same resolution, on the same world, validity
checker, objective and planner settings.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np

from ..ompl_plugin.compat import ob, og, set_pose
from ..ompl_plugin.motion_validator import ReedsSheppMotionValidator
from ..ompl_plugin.objective import WeightedLengthObjective
from ..ompl_plugin.ompl_curve import OmplCurveMotionValidator
from ..ompl_plugin.planners import (
    COMPILED_PLANNERS,
    MAX_SEED,
    MAX_TIME_LIMIT,
    PARKING_CUSP,
    PARKING_REVERSE,
    PLANNERS,
    RESOLUTION,
    SPACES,
)
from ..ompl_plugin.state_space import GeometricReedsSheppStateSpace
from ..rs.cost import Cost
from ..rs.word_summary import shortest_word_cost
from ..world.collision import World
from ..world.scene import Scene, load_any

GROW_FROM = ("auto", "start", "goal")
# plan()'s default cost: the parking weights (docs/planning.md, "Default weights")
PARKING_COST = Cost(PARKING_REVERSE, PARKING_CUSP)
# With a cost, our space's curves are the weighted steering function's (True) or the shortest
# words, priced by the cost in the objective (False; the optimizer after planning steers with
# the weighted function). False: on three-point-turn (RRT*, 1500 iterations, seeds 1-3, cost
# (1, 3)) the weighted curves solved 1 of 3 runs, the shortest 2 of 3 (the weighted curves
# avoid cusps with loops, which a tree in a narrow street extends poorly); docs/planning.md.
WEIGHTED_STEERING = False

# Planners whose getPlannerData keeps every sample alive in a function-static set (ompl 1.7.0
# BITstar::ImplicitGraph::getGraphAsPlannerData; ABIT* inherits it): those states are freed by
# C++ static destructors after Python has shut down, through the Python-wrapped state space,
# which crashes the interpreter at exit (status 139). Their vertex count is therefore not read.
PINS_STATES = ("bitstar", "abitstar")


def planner_params(scene: Scene) -> dict:
    """Planner settings shared by both spaces (fairness).

    ``range`` (metres of Reeds-Shepp length per extension) is 1.5 turning radii, which did best
    on the bundled scenes among 1, 1.5 and 3 radii (OMPL's default is a fifth of the space's
    extent); ``goal_bias`` 0.2 (OMPL: 0.05) because parking goals sit in tight spots that
    uniform sampling rarely reaches; ``use_k_nearest`` 0
    (RRT* family: rewire within a radius instead of the k nearest), which solved more of the
    bundled scenes. Planners without a parameter ignore it."""
    return {"range": RANGE_RADII * scene.vehicle.turning_radius, "goal_bias": GOAL_BIAS,
            "use_k_nearest": 0}


RANGE_RADII = 1.5
GOAL_BIAS = 0.2
# ompl 1.7.0's FMT::updateNeighborhood takes the last element of a neighbourhood that is empty
# when a sample has no neighbour within the r-disc (use_k_nearest 0): a segfault. FMT keeps its
# k-nearest default; other planners ignore this.
PLANNER_FIXES = {"fmt": {"use_k_nearest": 1}}


def refuse_crashing_params(planner: str, chosen: dict) -> None:
    if planner == "fmt" and str(chosen.get("use_k_nearest", 1)).strip().lower() in ("0", "false"):
        raise ValueError("params: fmt with use_k_nearest=0 crashes ompl 1.7.0 (FMT reads an "
                         "empty r-disc neighbourhood); use the k-nearest default")


def path_step(vehicle, resolution: float = RESOLUTION) -> float:
    """Arc length (metres) of the rear axle between checks so that no body point moves more
    than ``resolution`` metres: a point at distance ``reach`` moves ``1 + reach / r`` times as far
    as the rear-axle midpoint."""
    return resolution / (1.0 + vehicle.reach / vehicle.turning_radius)



def describe_invalid(world: World, pose, what: str) -> str | None:
    if not world.in_bounds(np.asarray([pose]))[0]:
        return f"{what} {tuple(round(v, 3) for v in pose)}: footprint leaves the bounds"
    if world.collides(pose):
        return f"{what} {tuple(round(v, 3) for v in pose)}: footprint collides with an obstacle"
    return None


def check_problem(scene: Scene, world: World, planning_world: World | None = None) -> None:
    """Errors that make planning pointless, raised before it starts.

    ``planning_world`` is the padded world the planner checks against (see :class:`World`).
    """
    for pose, what in ((scene.start, "start"), (scene.goal, "goal")):
        problem = describe_invalid(world, pose, what)
        if problem:
            raise ValueError(problem)
        if planning_world is not None and not planning_world.is_valid(pose):
            raise ValueError(f"{what} {tuple(round(v, 3) for v in pose)}: closer than "
                             f"{planning_world.padding:g} m (half the resolution) to an "
                             "obstacle or the bounds; plan with a smaller resolution")
    xmin, xmax, ymin, ymax = scene.bounds
    r = scene.vehicle.turning_radius
    if 2.0 * r > max(xmax - xmin, ymax - ymin):
        raise ValueError(f"vehicle.turning_radius {r} m: a turning circle ({2 * r} m) does not "
                         f"fit in the bounds ({xmax - xmin} x {ymax - ymin} m)")


# Most poses one motion check may sample (the final re-check at a quarter of the path step):
# each costs ~0.2 kB in the checks, so this bounds a check to a few hundred MB.
MAX_POSES_PER_MOTION = 1_000_000


def check_sampling(scene: Scene, resolution: float) -> None:
    """Refuse a resolution or turning radius whose motion checks would sample more than
    ``MAX_POSES_PER_MOTION`` poses on an edge across the bounds (tiny resolutions or radii
    otherwise allocate tens of GiB in ``Path.sample``)."""
    r = scene.vehicle.turning_radius
    step = path_step(scene.vehicle, resolution) / 4.0
    xmin, xmax, ymin, ymax = scene.bounds
    across = math.hypot(xmax - xmin, ymax - ymin) + 2.0 * math.pi * r
    poses = across / step
    if not poses <= MAX_POSES_PER_MOTION:
        raise ValueError(
            f"resolution {resolution:g} m with turning radius {r:g} m: checking a motion across "
            f"the bounds would sample {poses:.3g} poses (step {step:.3g} m; at most "
            f"{MAX_POSES_PER_MOTION:.0e}); use "
            + ("a smaller turning radius (a larger max_steer)" if 2.0 * math.pi * r > across / 2
               else "a coarser resolution, a larger radius (smaller max_steer) or smaller "
               "bounds"))


def make_space(kind: str, scene: Scene, cost: Cost | None = None, driven_backwards: bool = False):
    """OMPL's space for ``kind``: ours with the weighted curves of ``cost`` (driven backwards
    when the planner grows from the goal), or OMPL's ``ReedsSheppStateSpace``."""
    r = scene.vehicle.turning_radius
    space = GeometricReedsSheppStateSpace(r, cost=cost, driven_backwards=driven_backwards) \
        if kind == "geometric" else ob.ReedsSheppStateSpace(r)
    bounds = ob.RealVectorBounds(2)
    xmin, xmax, ymin, ymax = scene.bounds
    bounds.setLow(0, xmin)
    bounds.setHigh(0, xmax)
    bounds.setLow(1, ymin)
    bounds.setHigh(1, ymax)
    space.setBounds(bounds)
    return space


def make_state(space, pose):
    s = ob.State(space)
    set_pose(s(), pose)
    return s


def state_pose(state) -> tuple[float, float, float]:
    return (state.getX(), state.getY(), state.getYaw())


def tree_root(world: World, scene: Scene) -> str:
    """``"goal"`` when the goal is the tighter end (less clearance than the start), else
    ``"start"``.

    Tree planners grow from their start and reach their goal by sampling it and steering
    towards it from the nearest vertex. A goal in a tight spot (a bay, a gap at the kerb) is
    reached only from the few vertices whose Reeds-Shepp curve into it is free, while a tree
    grown from that spot leaves it easily and then reaches an open end from almost anywhere.
    Reeds-Shepp paths reverse (the same curve, gears flipped, is a path from goal to start of
    the same length), so planning from the tighter end and reversing loses nothing.
    """
    return "goal" if world.clearance(scene.goal) < world.clearance(scene.start) else "start"


def validated_scene(scene, planner: str, time_limit, space: str, resolution, grow_from: str,
               seed) -> Scene:
    """Loading: the scene (loaded when given as a path) once every argument is checked."""
    if not isinstance(scene, (Scene, str, os.PathLike)):
        raise TypeError(f"scene must be a Scene or the path of a scene file, got "
                        f"{type(scene).__name__}")
    if not isinstance(scene, Scene):
        scene = load_any(scene)
    if planner not in PLANNERS:
        raise ValueError(f"planner must be one of {sorted(PLANNERS)}, got {planner!r}")
    if space not in SPACES:
        raise ValueError(f"space must be one of {SPACES}, got {space!r}")
    if planner in COMPILED_PLANNERS and space != "geometric":
        raise ValueError(f"planner {planner!r} plans on space 'geometric' only (our metric and "
                         f"curves, compiled), got space {space!r}")
    if not (isinstance(time_limit, (int, float)) and math.isfinite(time_limit)
            and time_limit > 0):
        raise ValueError(f"time_limit must be a positive number of seconds, got {time_limit!r}")
    if time_limit > MAX_TIME_LIMIT:
        raise ValueError(f"time_limit must be at most {MAX_TIME_LIMIT:g} s (one day), got "
                         f"{time_limit!r}")
    if not (isinstance(resolution, (int, float)) and math.isfinite(resolution)
            and resolution > 0):
        raise ValueError(f"resolution must be a positive number of metres, got {resolution!r}")
    if grow_from not in GROW_FROM:
        raise ValueError(f"grow_from must be one of {GROW_FROM}, got {grow_from!r}")
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int)
                             or not 1 <= seed <= MAX_SEED):
        raise ValueError(f"seed must be an integer in [1, 2**64 - 1] (OMPL's rule), got {seed!r}")
    check_sampling(scene, resolution)
    return scene


@dataclass(frozen=True, eq=False)
class Worlds:
    """World: ``true``, the true footprint (problem checks and the final re-check), and
    ``planning``, padded by half the resolution (the planner's conservative discrete checks)."""

    true: World
    planning: World

    @classmethod
    def of(cls, scene: Scene, resolution: float) -> Worlds:
        worlds = cls(World(scene), World(scene, padding=0.5 * resolution))
        check_problem(scene, worlds.true, worlds.planning)
        return worlds


def planner_ends(world: World, scene: Scene, grow_from: str):
    """Frames: the end the planner grows from (``"start"`` or ``"goal"``) and the planner's
    ``(start, goal)`` poses in that order (local frame)."""
    root = tree_root(world, scene) if grow_from == "auto" else grow_from
    return root, ((scene.start, scene.goal) if root == "start" else (scene.goal, scene.start))


@dataclass(eq=False)
class Problem:
    """Space: the OMPL problem (space, SimpleSetup, validity checker and motion validator)
    for the planner's ends; ``algo`` is set by :func:`attach_planner`."""

    kind: str
    space: object
    ss: object
    si: object
    step: float
    root: str
    ends: tuple
    validity_checks: list
    radius: float
    validator: ReedsSheppMotionValidator | OmplCurveMotionValidator | None = None
    algo: object = None
    cost: Cost | None = None
    objective: object = None
    world: World | None = None  # the planning world the validity checker uses


def build_problem(kind: str, scene: Scene, worlds: Worlds, resolution: float, root: str,
                  ends, cost: Cost | None = None) -> Problem:
    cost = None if cost is None or cost.is_length else cost
    ompl_space = make_space(kind, scene, cost if WEIGHTED_STEERING else None, root == "goal")
    ss = og.SimpleSetup(ompl_space)
    si = ss.getSpaceInformation()
    counter = [0]

    def is_valid(state) -> bool:
        counter[0] += 1
        return worlds.planning.is_valid(state_pose(state))

    ss.setStateValidityChecker(ob.StateValidityCheckerFn(is_valid))
    step = path_step(scene.vehicle, resolution)
    problem = Problem(kind, ompl_space, ss, si, step, root, ends, counter,
                      scene.vehicle.turning_radius, world=worlds.planning)
    if kind == "geometric":
        problem.validator = ReedsSheppMotionValidator(si, ompl_space, worlds.planning.first_invalid,
                                                      step, worlds.planning.any_invalid)
        si.setMotionValidator(problem.validator)
    elif kind == "ompl-batched":
        problem.validator = OmplCurveMotionValidator(si, ompl_space, worlds.planning.first_invalid,
                                                     step, worlds.planning.any_invalid)
        si.setMotionValidator(problem.validator)
    else:
        si.setStateValidityCheckingResolution(step / ompl_space.getMaximumExtent())
    ss.setStartAndGoalStates(*(make_state(ompl_space, pose) for pose in ends))
    problem.cost = cost
    problem.objective = objective(problem)
    ss.setOptimizationObjective(problem.objective)
    return problem


def objective(problem: Problem):
    """The planner's objective: path length, or with a cost the weighted cost of each edge as
    it is driven (a tree grown from the goal is driven backwards): with our space and
    :data:`WEIGHTED_STEERING`, the cost of the weighted curve it interpolates and checks;
    otherwise the cost of the shortest word (with OMPL's space, OMPL's: the penalty in the
    objective only)."""
    if problem.cost is None:
        return ob.PathLengthOptimizationObjective(problem.si)
    if problem.kind == "geometric" and problem.space.cost is not None:
        return WeightedLengthObjective(problem.si, problem.space.edge_cost)
    r, reverse, cusp = problem.radius, problem.cost.reverse, problem.cost.cusp
    backwards = problem.root == "goal"

    def edge_cost(s1, s2) -> float:
        a, b = state_pose(s1), state_pose(s2)
        return shortest_word_cost(*((b, a) if backwards else (a, b)), r, reverse, cusp)

    return WeightedLengthObjective(problem.si, edge_cost, (problem.cost, backwards))


def check_cost(cost, optimize) -> None:
    """``cost`` must be a :class:`rs_ompl.Cost` (or None: the length), ``optimize`` a bool."""
    if cost is not None and not isinstance(cost, Cost):
        raise TypeError(f"cost must be a rs_ompl.Cost or None, got {cost!r}")
    if not isinstance(optimize, bool):
        raise TypeError(f"optimize must be True or False, got {optimize!r}")


def check_max_iterations(max_iterations) -> None:
    """``max_iterations`` must be ``None`` or a positive integer."""
    if max_iterations is not None and (isinstance(max_iterations, bool)
                                       or not isinstance(max_iterations, int)
                                       or max_iterations < 1):
        raise ValueError(f"max_iterations must be a positive integer, got {max_iterations!r}")


# Planner parameters whose values are checked here (OMPL takes a range of -1 silently).
PARAM_RANGES = {"range": (0.0, math.inf, False), "goal_bias": (0.0, 1.0, True)}


def check_params(planner: str, params: dict, known) -> None:
    """Refuse a ``params`` entry the planner does not have (a misspelt name would be
    ignored) or a ``range`` that is not positive or ``goal_bias`` outside ``[0, 1]``."""
    if not isinstance(params, dict):
        raise TypeError(f"params must be a dict of planner parameters, got "
                        f"{type(params).__name__}")
    for name, value in params.items():
        if not (isinstance(name, str) and known.hasParam(name)):
            raise ValueError(f"params: {planner} has no parameter {name!r}")
        if name in PARAM_RANGES:
            lo, hi, closed = PARAM_RANGES[name]
            ok = (isinstance(value, (int, float)) and not isinstance(value, bool)
                  and math.isfinite(value) and (lo <= value if closed else lo < value)
                  and value <= hi)
            if not ok:
                raise ValueError(f"params: {name} must be a number in "
                                 f"{'[' if closed else '('}{lo:g}, {hi:g}], got {value!r}")


def attach_planner(problem: Problem, scene: Scene, planner: str, params: dict | None) -> None:
    """Planner: the OMPL planner (or compiled planner, :data:`COMPILED_PLANNERS`) with
    :func:`planner_params` (and the fixes of :data:`PLANNER_FIXES`) under the caller's
    ``params``."""
    chosen = {**planner_params(scene), **PLANNER_FIXES.get(planner, {}), **(params or {})}
    refuse_crashing_params(planner, chosen)
    if planner in COMPILED_PLANNERS:
        from ..compiled import compiled_planner

        algo = compiled_planner(planner, problem.si, problem.world, problem.step)
        check_params(planner, params or {}, algo)
        algo.set_params(chosen)
    else:
        algo = getattr(og, PLANNERS[planner])(problem.si)
        known = algo.params()
        check_params(planner, params or {}, known)
        for name, value in chosen.items():
            if known.hasParam(name):
                known.setParam(name, str(value))
    problem.ss.setPlanner(algo)
    problem.ss.setup()
    problem.algo = algo



def add_ends(ss, si, space, starts: list, goals: list) -> None:
    """Add ``starts[1:]`` as start states and make the goal ``ob.GoalStates`` of all of
    ``goals`` (the planner picks both up when it solves again)."""
    pdef = ss.getProblemDefinition()
    for pose in starts[1:]:
        pdef.addStartState(make_state(space, pose))
    goal = ob.GoalStates(si)
    for pose in goals:
        goal.addState(make_state(space, pose))
    ss.setGoal(goal)

