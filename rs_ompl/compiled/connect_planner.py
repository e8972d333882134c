"""The compiled RRT-Connect as an OMPL planner (``ob.Planner``) for ``SimpleSetup``,
``ompl.tools.Benchmark`` and :func:`rs_ompl.planning.plan`.

:class:`ReedsSheppRRTConnect` reads its start states (every one added since the last call,
invalid ones skipped) and its goal (``GoalState`` or ``GoalStates``: the valid states, the
goal tree's roots in their order) from the problem definition in each ``solve``, grows both
trees of :class:`rs_ompl.compiled.connect_core.RRTConnectCore` until they meet or the
termination condition holds (read between compiled chunks of ~10 ms), and hands the path to
the problem definition: exact once the trees met, else approximate (the start-tree vertex
nearest a goal), as OMPL's RRT-Connect. Like it, it minimises nothing: a problem's objective
is not read. Progress properties: ``iterations INTEGER`` and ``best cost REAL``.
"""

from __future__ import annotations

import numpy as np

from ..ompl_plugin.compat import ob
from ..world.collision import World
from .base import CompiledPlanner
from .connect_core import RRTConnectCore
from .footprint import obstacles
from .planner import RANGE_OF_EXTENT, flag_value

# The option of OMPL's RRT-Connect this planner has at one value only.
FIXED_OPTIONS = {"intermediate_states": 0}


class ReedsSheppRRTConnect(CompiledPlanner):
    """RRT-Connect with its whole loop compiled (see :mod:`rs_ompl.compiled.connect`).

    ``si``: space information of a :class:`GeometricReedsSheppStateSpace` with bounds;
    ``world``: the :class:`rs_ompl.world.World` its validity checker uses; ``step``: the
    motion validator's ``max_gap`` (metres). Parameters as OMPL's RRT-Connect:
    :meth:`set_params` (``range``, ``seed``).
    """

    def __init__(self, si, world: World, step: float, name: str = "RSRRTConnect",
                 progress: bool = True):
        super().__init__(si, world, step, name, progress)
        self.range = 0.0
        self._goals = 0

    def hasParam(self, name: str) -> bool:  # noqa: N802 - ompl.base.ParamSet's name
        """Whether :meth:`set_params` knows ``name``."""
        return name in ("range", "seed") or name in FIXED_OPTIONS

    def set_params(self, params: dict) -> None:
        """OMPL RRT-Connect's parameters by name (``intermediate_states`` only at 0,
        ValueError otherwise); other names are ignored, as :func:`rs_ompl.planning.plan`
        ignores those a planner does not have."""
        for name, value in params.items():
            if name == "range":
                self.range = float(value)
            elif name == "seed":
                self.seed = int(value)
            elif name in FIXED_OPTIONS and flag_value(value) != FIXED_OPTIONS[name]:
                raise ValueError(f"params: {name}={value} is not offered by the compiled "
                                 f"planners (fixed at {FIXED_OPTIONS[name]})")
        self.clear()

    def clear(self) -> None:
        super().clear()
        self._goals = 0

    def _build(self) -> RRTConnectCore:
        from ..ompl_plugin.compat import ou

        b = self._space.getBounds()
        step_range = self.range if self.range > 0 else \
            RANGE_OF_EXTENT * self._space.getMaximumExtent()
        seed = self.seed if self.seed is not None else ou.RNG().uniformInt(1, 2**31 - 2)
        return RRTConnectCore(obstacles(*self._world.prefilter_arrays),
                              (b.low[0], b.high[0], b.low[1], b.high[1]),
                              self._space.turning_radius, self._step, step_range, seed,
                              self._world.collides)

    def _read_problem(self, pdef) -> None:
        """New start states, and the valid goal states, from the problem definition."""
        si = self.getSpaceInformation()
        self._read_starts(pdef)
        poses = [self._space.pose(s) for s in self._goal_states(pdef)
                 if si.satisfiesBounds(s) and si.isValid(s)]
        self._core.set_goals(np.array(poses, dtype=float).reshape(-1, 3))

    def solve(self, ptc):
        pdef = self.getProblemDefinition()
        if self._core is None:
            self._core = self._build()
        self._read_problem(pdef)
        if self._core.start_vertices == 0:
            return ob.PlannerStatus(ob.PlannerStatus.INVALID_START)
        if len(self._core.goals) == 0:
            return ob.PlannerStatus(ob.PlannerStatus.INVALID_GOAL)
        self._core.run(lambda: bool(ptc()), self.iteration_limit)
        return self._hand_over(pdef, self._core.path(), self._core.solved,
                               self._core.approximate_gap)

    def getPlannerData(self, data) -> None:  # noqa: N802 - OMPL's name
        """Both trees: the start tree's roots as start vertices, the goal tree's as goal
        vertices; start-tree edges parent -> child, goal-tree edges child -> parent (as OMPL's
        RRT-Connect), and the edge where the trees met."""
        if self._core is None:
            return
        poses, parent = self._core.edges()
        na = self._core.start_vertices
        roots = np.flatnonzero(parent < 0)
        self._add_vertices(data, poses, set(roots[roots < na].tolist()),
                           set(roots[roots >= na].tolist()))
        for i in np.flatnonzero(parent >= 0):
            if i < na:
                data.addEdge(int(parent[i]), int(i))
            else:
                data.addEdge(int(i), int(parent[i]))
        meet = self._core.meeting()
        if meet is not None and meet[1] >= 0:
            data.addEdge(meet[0], meet[1] + na)
