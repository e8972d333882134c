"""Compiled planner cores: RRT*, PRM* and RRT-Connect whose whole loops (sampling, exact neighbours,
steering, motion checks, rewiring or the roadmap and its search) run in numba, offered as
OMPL planners.

:mod:`.core` drives the compiled RRT* kernel on numpy arrays; :mod:`.planner` wraps it as
``ompl.base.Planner`` subclasses for ``SimpleSetup`` and :func:`rs_ompl.planning.plan`;
:mod:`.prm`, :mod:`.prm_search`, :mod:`.prm_core` and :mod:`.prm_planner` do the same for
PRM*; :mod:`.connect`, :mod:`.connect_core` and :mod:`.connect_planner` for RRT-Connect.
"""


def compiled_planner(planner: str, si, world, step: float) -> object:
    """The compiled planner ``planner`` (``"rs-rrtstar"``, ``"rs-prmstar"`` or
    ``"rs-rrtconnect"``, the keys of
    :data:`rs_ompl.ompl_plugin.planners.COMPILED_PLANNERS`) on space information ``si``,
    checking motions on ``world`` every ``step`` metres; its kernels are compiled or loaded
    first (before any clock, as :mod:`rs_ompl.warmup` does for the other kernels)."""
    if planner == "rs-prmstar":
        from .prm_core import warm_up as warm_prmstar
        from .prm_planner import ReedsSheppPRMstar

        warm_prmstar()
        return ReedsSheppPRMstar(si, world, step)
    if planner == "rs-rrtconnect":
        from .connect_core import warm_up as warm_connect
        from .connect_planner import ReedsSheppRRTConnect

        warm_connect()
        return ReedsSheppRRTConnect(si, world, step)
    if planner != "rs-rrtstar":
        raise ValueError("planner must be 'rs-rrtstar', 'rs-prmstar' or 'rs-rrtconnect', got "
                         f"{planner!r}")
    from .core import warm_up
    from .planner import ReedsSheppRRTstar

    warm_up()
    return ReedsSheppRRTstar(si, world, step)
