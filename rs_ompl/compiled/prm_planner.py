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
iterations) and ``best cost REAL``. Objectives: the path length, or the shortest words priced
by a cost (:class:`rs_ompl.ompl_plugin.objective.WeightedLengthObjective` as
:func:`rs_ompl.planning.plan` builds it: each edge weighed by its ``motionCost``, as OMPL's
PRM* weighs it); others are refused.
"""

from __future__ import annotations

from ..ompl_plugin.compat import ob, ou
from ..world.collision import World
from .base import CompiledPlanner
from .footprint import obstacles
from .prm_core import PRMstarCore


class ReedsSheppPRMstar(CompiledPlanner):
    """PRM* with its roadmap growth and search compiled (see :mod:`rs_ompl.compiled.prm`).

    ``si``: space information of a :class:`GeometricReedsSheppStateSpace` with bounds;
    ``world``: the :class:`rs_ompl.world.World` its validity checker uses; ``step``: the
    motion validator's ``max_gap`` (metres). Parameters: ``seed`` (OMPL's PRM* has none
    that apply: its ``max_nearest_neighbors`` is removed by the star strategy).
    """

    def __init__(self, si, world: World, step: float, name: str = "RSPRMstar",
                 progress: bool = True):
        super().__init__(si, world, step, name, progress)
        self._goal_poses: set[tuple[float, float, float]] = set()

    def hasParam(self, name: str) -> bool:  # noqa: N802 - ompl.base.ParamSet's name
        """Whether :meth:`set_params` knows ``name``."""
        return name == "seed"

    def set_params(self, params: dict) -> None:
        """``seed`` (an integer); other names are ignored, as :func:`rs_ompl.planning.plan`
        ignores the parameters a planner does not have."""
        if "seed" in params:
            self.seed = int(params["seed"])
        self.clear()

    def clear(self) -> None:
        super().clear()
        self._goal_poses = set()

    def _build(self) -> PRMstarCore:
        si = self.getSpaceInformation()
        b = self._space.getBounds()
        bounds = (b.low[0], b.high[0], b.low[1], b.high[1])
        seed = self.seed if self.seed is not None else ou.RNG().uniformInt(1, 2**31 - 2)
        cost, backwards = self._weights()
        return PRMstarCore(obstacles(*self._world.prefilter_arrays), bounds,
                           self._space.turning_radius, self._step, seed, self._world.collides,
                           si.getStateDimension(), cost=cost, backwards=backwards)

    def _check_objective(self, pdef) -> float:
        """The objective's cost threshold (0 without an objective); ValueError when its
        weights differ from the roadmap's (TypeError for an objective it does not offer)."""
        self._check_weights((self._core.cost, self._core.backwards), "roadmap")
        if not pdef.hasOptimizationObjective():
            return 0.0
        return pdef.getOptimizationObjective().getCostThreshold().value()

    def _read_problem(self, pdef) -> None:
        """New valid start and goal states as milestones (starts first, as OMPL's PRM)."""
        si = self.getSpaceInformation()
        self._core.cost_threshold = self._check_objective(pdef)
        self._read_starts(pdef)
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
        return self._hand_over(pdef, self._core.path(), self._core.solved,
                               self._core.approximate_gap)

    def getPlannerData(self, data) -> None:  # noqa: N802 - OMPL's name
        """The roadmap: start and goal milestones as start and goal vertices, every edge in
        both directions (undirected), without weights, as OMPL's PRM (``computeEdgeWeights``
        prices them; a weight per edge doubled the time of this call)."""
        if self._core is None:
            return
        poses, ends, _ = self._core.edges()
        self._add_vertices(data, poses, set(self._core.starts), set(self._core.goals))
        for a, b in ends.tolist():
            data.addEdge(a, b)
            data.addEdge(b, a)
