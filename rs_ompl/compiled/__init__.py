"""Compiled planner cores: RRT* and PRM* whose whole loops (sampling, exact neighbours,
steering, motion checks, rewiring or the roadmap and its search) run in numba, offered as
OMPL planners.

:mod:`.core` drives the compiled RRT* kernel on numpy arrays; :mod:`.planner` wraps it as
``ompl.base.Planner`` subclasses for ``SimpleSetup`` and :func:`rs_ompl.planning.plan`;
:mod:`.prm`, :mod:`.prm_search`, :mod:`.prm_core` and :mod:`.prm_planner` do the same for
PRM*.
"""
