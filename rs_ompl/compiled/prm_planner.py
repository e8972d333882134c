"""The compiled PRM* as an OMPL planner: an ``ob.Planner`` subclass for ``SimpleSetup``,
``ompl.tools.Benchmark`` and :func:`rs_ompl.planning.plan`.

:class:`ReedsSheppPRMstar` reads its start states (every one added since the last call, as
OMPL's ``PlannerInputStates`` does, invalid ones skipped) and its goal states (``GoalState``
or ``GoalStates``; every valid one not yet in the roadmap) from the problem definition in
each ``solve`` and adds them as milestones, grows the roadmap of
:class:`rs_ompl.compiled.prm_core.PRMstarCore` until the termination condition holds (read
between compiled chunks of ~10 ms; the roadmap is kept across solves, as OMPL's PRM keeps
its graph) and hands the shortest path over the roadmap to the problem definition, exact or
approximate as OMPL's PRM does. Progress properties: ``iterations INTEGER`` (roadmap growth
iterations) and ``best cost REAL``. Path length only: any other objective, the weighted
:class:`rs_ompl.ompl_plugin.objective.WeightedLengthObjective` included, is refused.
"""

from __future__ import annotations

import math

from ..ompl_plugin.compat import ob, og, ou, set_pose
from ..ompl_plugin.state_space import GeometricReedsSheppStateSpace
from ..world.collision import World
from .footprint import obstacles
from .prm_core import PRMstarCore


class ReedsSheppPRMstar(ob.Planner):
    """PRM* with its roadmap growth and search compiled (see :mod:`rs_ompl.compiled.prm`).

    ``si``: space information of a :class:`GeometricReedsSheppStateSpace` with bounds;
    ``world``: the :class:`rs_ompl.world.World` its validity checker uses; ``step``: the
    motion validator's ``max_gap`` (metres). Parameters: ``seed`` (OMPL's PRM* has none
    that apply: its ``max_nearest_neighbors`` is removed by the star strategy).
    """

    def __init__(self, si, world: World, step: float, name: str = "RSPRMstar"):
        super().__init__(si, name)
        space = si.getStateSpace()
        if not isinstance(space, GeometricReedsSheppStateSpace):
            raise TypeError("si: the compiled planners plan on GeometricReedsSheppStateSpace, "
                            f"got {type(space).__name__}")
        if not (math.isfinite(step) and step > 0):
            raise ValueError(f"step must be a positive number of metres, got {step!r}")
        self._space = space
        self._world = world
        self._step = float(step)
        self.seed: int | None = None
        #: stop after this many iterations in all (``None``: only the termination condition)
        self.iteration_limit: int | None = None
        self._core: PRMstarCore | None = None
        self._starts = 0
        self._goal_poses: set[tuple[float, float, float]] = set()
        self._data_states: list = []
        self.addPlannerProgressProperty("iterations INTEGER", ob.PlannerProgressProperty(
            lambda: str(self.iterations)))
        self.addPlannerProgressProperty("best cost REAL", ob.PlannerProgressProperty(
            lambda: str(self.best_cost)))

    @property
    def iterations(self) -> int:
        return 0 if self._core is None else self._core.iterations

    @property
    def best_cost(self) -> float:
        return math.inf if self._core is None else self._core.best_cost

    @property
    def core(self) -> PRMstarCore | None:
        """The compiled roadmap (``None`` before the first solve)."""
        return self._core

    def hasParam(self, name: str) -> bool:  # noqa: N802 - ompl.base.ParamSet's name
        """Whether :meth:`set_params` knows ``name``."""
        return name == "seed"

    def set_params(self, params: dict) -> None:
        """``seed`` (an integer); other names are ignored, as :func:`rs_ompl.planning.plan`
        ignores the parameters a planner does not have."""
        if "seed" in params:
            self.seed = int(params["seed"])
        self.clear()

    def setup(self) -> None:
        """OMPL's ``Planner::setup``: the roadmap and obstacle tables are built here, outside
        the time ``solve`` is given (as :meth:`ReedsSheppRRTstar.setup`)."""
        ob.Planner.setup(self)
        if self._core is None:
            self._core = self._build()

    def clear(self) -> None:
        ob.Planner.clear(self)
        self._core = None
        self._starts = 0
        self._goal_poses = set()
        self._data_states = []

    def _build(self) -> PRMstarCore:
        si = self.getSpaceInformation()
        b = self._space.getBounds()
        bounds = (b.low[0], b.high[0], b.low[1], b.high[1])
        seed = self.seed if self.seed is not None else ou.RNG().uniformInt(1, 2**31 - 2)
        return PRMstarCore(obstacles(*self._world.prefilter_arrays), bounds,
                           self._space.turning_radius, self._step, seed, self._world.collides,
                           si.getStateDimension())

    def _check_objective(self, pdef) -> float:
        """The cost threshold of the path-length objective (0 without one); TypeError for
        any other objective (a subclass such as a weighted length included)."""
        if not pdef.hasOptimizationObjective():
            return 0.0
        objective = pdef.getOptimizationObjective()
        if type(objective) is not ob.PathLengthOptimizationObjective:
            raise TypeError(f"objective: {self.getName()} optimises path length only, got "
                            f"{type(objective).__name__}")
        return objective.getCostThreshold().value()

    def _goal_states(self, pdef) -> list:
        goal = pdef.getGoal()
        if hasattr(goal, "getStateCount"):
            return [goal.getState(i) for i in range(goal.getStateCount())]
        if hasattr(goal, "getState"):
            return [goal.getState()]
        raise TypeError(f"goal: {self.getName()} needs a GoalState or GoalStates, got "
                        f"{type(goal).__name__}")

    def _read_problem(self, pdef) -> None:
        """New valid start and goal states as milestones (starts first, as OMPL's PRM)."""
        si = self.getSpaceInformation()
        self._core.cost_threshold = self._check_objective(pdef)
        while self._starts < pdef.getStartStateCount():
            state = pdef.getStartState(self._starts)
            self._starts += 1
            if si.satisfiesBounds(state) and si.isValid(state):
                self._core.add_start(self._space.pose(state))
        for state in self._goal_states(pdef):
            pose = tuple(float(v) for v in self._space.pose(state))
            if pose not in self._goal_poses and si.satisfiesBounds(state) and si.isValid(state):
                self._goal_poses.add(pose)
                self._core.add_goal(pose)

    def solve(self, ptc):
        pdef = self.getProblemDefinition()
        if self._core is None:
            self._core = self._build()
        self._read_problem(pdef)
        if not self._core.starts:
            return ob.PlannerStatus(ob.PlannerStatus.INVALID_START)
        if not self._core.goals:
            return ob.PlannerStatus(ob.PlannerStatus.INVALID_GOAL)
        self._core.run(lambda: bool(ptc()), self.iteration_limit)
        poses = self._core.path()
        if len(poses) == 0:
            return ob.PlannerStatus(ob.PlannerStatus.TIMEOUT)
        path = og.PathGeometric(self.getSpaceInformation())
        for pose in poses:
            state = ob.State(self._space)
            set_pose(state(), pose)
            path.append(state())
        exact = self._core.solved
        pdef.addSolutionPath(path, not exact, 0.0 if exact else self._core.approximate_gap,
                             self.getName())
        return ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION if exact
                                else ob.PlannerStatus.APPROXIMATE_SOLUTION)

    def getPlannerData(self, data) -> None:  # noqa: N802 - OMPL's name
        """The roadmap: start and goal milestones as start and goal vertices, every edge in
        both directions (undirected), without weights, as OMPL's PRM (``computeEdgeWeights``
        prices them; a weight per edge doubled the time of this call)."""
        if self._core is None:
            return
        poses, ends, _ = self._core.edges()
        starts, goals = set(self._core.starts), set(self._core.goals)
        states = []
        for i, pose in enumerate(poses):
            state = ob.State(self._space)
            set_pose(state(), pose)
            states.append(state)
            vertex = ob.PlannerDataVertex(state())
            if i in starts:
                data.addStartVertex(vertex)
            elif i in goals:
                data.addGoalVertex(vertex)
            else:
                data.addVertex(vertex)
        for a, b in ends.tolist():
            data.addEdge(a, b)
            data.addEdge(b, a)
        self._data_states = states  # the vertices point into these states
