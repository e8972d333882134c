"""The compiled RRT* as an OMPL planner: ``ob.Planner`` subclasses for ``SimpleSetup``,
``ompl.tools.Benchmark`` and :func:`rs_ompl.planning.plan`.

:class:`ReedsSheppRRTstar` reads its start states (every one added since the last call, as
OMPL's ``PlannerInputStates`` does, invalid ones skipped) and its goal (``GoalState`` or
``GoalStates`` and its threshold) from the problem definition in each ``solve``, grows the tree
of :class:`rs_ompl.compiled.core.RRTstarCore` until the termination condition holds (read
between compiled chunks of ~10 ms) and hands the best path to the problem definition, exact or
approximate as OMPL's RRT* does. Progress properties: ``iterations INTEGER`` and ``best cost
REAL``. Its motions are checked on ``world`` (the world the validity checker uses) at ``step``
metres, on the curves of :class:`rs_ompl.ompl_plugin.state_space.GeometricReedsSheppStateSpace`.
"""

from __future__ import annotations

import numpy as np

from ..ompl_plugin.compat import ob, ou
from ..world.collision import World
from . import kernel as K
from .base import CompiledPlanner
from .core import RRTstarCore, RRTstarSettings
from .footprint import obstacles

# OMPL's SelfConfig::configurePlannerRange: a fifth of the space's maximum extent by default.
RANGE_OF_EXTENT = 0.2
# The options of OMPL's RRT* this planner has (others are refused): its values are fixed.
FIXED_OPTIONS = {"use_k_nearest": 0, "delay_collision_checking": 1, "tree_pruning": 0,
                 "informed_sampling": 0, "sample_rejection": 0, "new_state_rejection": 0}


def flag_value(value) -> int:
    """0 or 1 from an option value given as a number or a string (ValueError otherwise)."""
    text = str(value).strip().lower()
    if text in ("1", "true"):
        return 1
    if text in ("0", "false"):
        return 0
    raise ValueError(f"expected 0 or 1, got {value!r}")


class ReedsSheppRRTstar(CompiledPlanner):
    """RRT* with its whole loop compiled (see :mod:`rs_ompl.compiled.kernel`).

    ``si``: space information of a :class:`GeometricReedsSheppStateSpace` with bounds;
    ``world``: the :class:`rs_ompl.world.World` its validity checker uses; ``step``: the
    motion validator's ``max_gap`` (metres). Parameters as OMPL's RRT*: :meth:`set_params`
    (``range``, ``goal_bias``, ``rewire_factor``, ``seed``).
    """

    def __init__(self, si, world: World, step: float, name: str = "RSRRTstar",
                 progress: bool = True):
        super().__init__(si, world, step, name, progress)
        self.range = 0.0
        self.goal_bias = 0.05
        self.rewire_factor = 1.1

    def hasParam(self, name: str) -> bool:  # noqa: N802 - ompl.base.ParamSet's name
        """Whether :meth:`set_params` knows ``name``."""
        return name in ("range", "goal_bias", "rewire_factor", "seed") or name in FIXED_OPTIONS

    def set_params(self, params: dict) -> None:
        """OMPL RRT*'s parameters by name (values as numbers or strings); the options of
        :data:`FIXED_OPTIONS` only at their fixed values (ValueError otherwise); other names
        are ignored, as :func:`rs_ompl.planning.plan` ignores the parameters a planner does
        not have."""
        for name, value in params.items():
            if name in ("range", "goal_bias", "rewire_factor"):
                setattr(self, name, float(value))
            elif name == "seed":
                self.seed = int(value)
            elif name in FIXED_OPTIONS:
                if flag_value(value) != FIXED_OPTIONS[name]:
                    raise ValueError(f"params: {name}={value} is not offered by the compiled "
                                     f"planners (fixed at {FIXED_OPTIONS[name]})")
        self._core = None
        self._starts = 0

    def _build(self) -> RRTstarCore:
        si = self.getSpaceInformation()
        b = self._space.getBounds()
        bounds = (b.low[0], b.high[0], b.low[1], b.high[1])
        step_range = self.range if self.range > 0 else \
            RANGE_OF_EXTENT * self._space.getMaximumExtent()
        cost, backwards = self._weights()
        settings = RRTstarSettings(range=step_range, goal_bias=self.goal_bias,
                                   rewire_factor=self.rewire_factor, cost=cost,
                                   backwards=backwards)
        seed = self.seed if self.seed is not None else ou.RNG().uniformInt(1, 2**31 - 2)
        return RRTstarCore(obstacles(*self._world.prefilter_arrays), bounds,
                           self._space.turning_radius, self._step, settings, seed,
                           self._world.collides, si.getSpaceMeasure(), si.getStateDimension())

    def _read_problem(self, pdef) -> None:
        """New start states, the goal states and thresholds from the problem definition."""
        self._read_starts(pdef)
        poses = [self._space.pose(state) for state in self._goal_states(pdef)]
        self._core.set_goals(np.array(poses, dtype=float).reshape(-1, 3),
                             pdef.getGoal().getThreshold())
        if pdef.hasOptimizationObjective():
            self._check_weights((self._core.settings.cost, self._core.settings.backwards),
                                "tree")
            objective = pdef.getOptimizationObjective()
            self._core.params[K.COST_TOL] = objective.getCostThreshold().value()

    def solve(self, ptc):
        pdef = self.getProblemDefinition()
        if self._core is None:
            self._core = self._build()
        self._read_problem(pdef)
        if self._core.vertices == 0:
            return ob.PlannerStatus(ob.PlannerStatus.INVALID_START)
        self._core.run(lambda: bool(ptc()), self.iteration_limit)
        return self._hand_over(pdef, self._core.path(), self._core.solved,
                               float(self._core.tree.reals[K.APPROX_DIST]))

    def getPlannerData(self, data) -> None:  # noqa: N802 - OMPL's name
        """The tree: starts as start vertices, the best goal vertex as a goal vertex, every
        edge parent -> child (as OMPL's RRT*)."""
        if self._core is None:
            return
        poses, parent = self._core.edges()
        best = int(self._core.tree.ints[K.BEST]) if self._core.solved else -1
        self._add_vertices(data, poses, set(np.flatnonzero(parent < 0).tolist()),
                           {best} if best >= 0 else set())
        for i in np.flatnonzero(parent >= 0):
            data.addEdge(int(parent[i]), int(i))
