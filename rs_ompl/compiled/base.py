"""What the compiled planners share as OMPL planners: :class:`CompiledPlanner`, an
``ob.Planner`` on :class:`rs_ompl.ompl_plugin.state_space.GeometricReedsSheppStateSpace` whose
work is done by a compiled core (a tree or a roadmap) built in ``setup``."""

from __future__ import annotations

import math

from ..ompl_plugin.compat import ob, og, set_pose
from ..ompl_plugin.objective import WeightedLengthObjective
from ..ompl_plugin.state_space import GeometricReedsSheppStateSpace
from ..rs.cost import Cost
from ..world.collision import World


class CompiledPlanner(ob.Planner):
    """The common part of :class:`rs_ompl.compiled.planner.ReedsSheppRRTstar` and
    :class:`rs_ompl.compiled.prm_planner.ReedsSheppPRMstar`.

    ``si``: space information of a :class:`GeometricReedsSheppStateSpace` with bounds;
    ``world``: the :class:`rs_ompl.world.World` its validity checker uses; ``step``: the
    motion validator's ``max_gap`` (metres). Progress properties ``iterations INTEGER`` and
    ``best cost REAL`` (``progress=False``: none, for ``ompl.tools.Benchmark``, whose sampler
    thread can deadlock with progress properties written in Python: docs/compiled.md);
    ``iteration_limit`` stops it after that many iterations in all.
    Subclasses give ``_build()`` (their compiled core, with ``iterations`` and
    ``best_cost``) and may extend :meth:`clear`.
    """

    def __init__(self, si, world: World, step: float, name: str, progress: bool = True):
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
        self._core = None
        self._starts = 0
        self._data_states: list = []
        if progress:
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
    def core(self):
        """The compiled core (``None`` before ``setup`` or the first solve)."""
        return self._core

    def _build(self):  # pragma: no cover - every subclass has its own
        raise NotImplementedError

    def setup(self) -> None:
        """OMPL's ``Planner::setup``: the compiled core and its obstacle tables are built here
        (about 0.1 s on a TPCAP case), outside the time ``solve`` is given, as OMPL's planners
        prepare in ``setup``; a ``solve`` without it builds them itself."""
        ob.Planner.setup(self)
        if self._core is None:
            self._core = self._build()

    def clear(self) -> None:
        ob.Planner.clear(self)
        self._core = None
        self._starts = 0
        self._data_states = []

    def _read_starts(self, pdef) -> None:
        """The start states added to ``pdef`` since the last call, the valid ones (in bounds)
        handed to the core's ``add_start``, as OMPL's ``PlannerInputStates::nextStart``."""
        si = self.getSpaceInformation()
        while self._starts < pdef.getStartStateCount():
            state = pdef.getStartState(self._starts)
            self._starts += 1
            if si.satisfiesBounds(state) and si.isValid(state):
                self._core.add_start(self._space.pose(state))

    def _weights(self) -> tuple[Cost, bool]:
        """``(cost, backwards)`` of the problem's objective: the length, or the shortest words
        priced by a :class:`WeightedLengthObjective`; other objectives are refused."""
        pdef = self.getProblemDefinition()
        if pdef is None or not pdef.hasOptimizationObjective():
            return Cost(), False
        objective = pdef.getOptimizationObjective()
        if isinstance(objective, WeightedLengthObjective) and objective.shortest_word:
            cost, backwards = objective.shortest_word
            return (cost or Cost()), bool(backwards)
        if type(objective) is ob.PathLengthOptimizationObjective:
            return Cost(), False
        raise TypeError(f"objective: {self.getName()} optimises path length or shortest words "
                        f"priced by a cost, got {type(objective).__name__}")

    def _check_weights(self, grown: tuple[Cost, bool], what: str) -> None:
        """ValueError when the objective's weights (:meth:`_weights`) are no longer ``grown``,
        those the ``what`` (tree, roadmap) was grown with."""
        if self._weights() != grown:
            raise ValueError(f"objective: its weights changed since the {what} was grown "
                             "(call clear() first)")

    def _goal_states(self, pdef) -> list:
        """The states of ``pdef``'s goal (a ``GoalState`` or ``GoalStates``; TypeError for
        other goals)."""
        goal = pdef.getGoal()
        if hasattr(goal, "getStateCount"):
            return [goal.getState(i) for i in range(goal.getStateCount())]
        if hasattr(goal, "getState"):
            return [goal.getState()]
        raise TypeError(f"goal: {self.getName()} needs a GoalState or GoalStates, got "
                        f"{type(goal).__name__}")

    def _state(self, pose):
        """An OMPL state of this space at ``pose``."""
        state = ob.State(self._space)
        set_pose(state(), pose)
        return state

    def _hand_over(self, pdef, poses, exact: bool, gap: float):
        """The path through ``poses`` to the problem definition, exact or approximate at
        ``gap`` from the goal; the status OMPL's planners return (TIMEOUT without poses)."""
        if len(poses) == 0:
            return ob.PlannerStatus(ob.PlannerStatus.TIMEOUT)
        path = og.PathGeometric(self.getSpaceInformation())
        for pose in poses:
            state = self._state(pose)  # alive while the path copies it
            path.append(state())
        pdef.addSolutionPath(path, not exact, 0.0 if exact else gap, self.getName())
        return ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION if exact
                                else ob.PlannerStatus.APPROXIMATE_SOLUTION)

    def _add_vertices(self, data, poses, starts: set, goals: set) -> None:
        """Every pose as a vertex of the planner data ``data`` (indices in ``starts`` as start
        vertices, in ``goals`` as goal vertices); the states are kept alive with the planner,
        as the vertices point into them."""
        states = []
        for i, pose in enumerate(poses):
            states.append(self._state(pose))
            vertex = ob.PlannerDataVertex(states[-1]())
            if i in starts:
                data.addStartVertex(vertex)
            elif i in goals:
                data.addGoalVertex(vertex)
            else:
                data.addVertex(vertex)
        self._data_states = states
