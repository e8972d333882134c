"""Compile (or load from numba's cache) every kernel the planner uses, before a clock starts.

numba compiles a kernel on its first call and keeps the machine code in its on-disk cache
(``__pycache__`` beside the sources of this install, so one cache per install, shared by every
process of it). On a fresh install the first compilation takes tens of seconds; a time-limited
plan that paid it would spend its budget compiling. :func:`warm_up` therefore calls each kernel
once on a tiny problem, outside any time limit: ``rs-ompl plan`` and :func:`rs_ompl.plan` call
it before planning starts. When something has to be compiled (not merely loaded from the
cache) it says so, once, on stderr: ``compiling kernels (first run only) ...``.

A new kernel the planner calls belongs in :func:`_exercise`; ``tests/test_warmup.py`` plans
after :func:`warm_up` and fails if any kernel is compiled or loaded during planning.
"""

from __future__ import annotations

import sys
import threading
import time

from numba.core import event

MESSAGE = "compiling kernels (first run only) ..."
_LOCK = threading.Lock()
_DONE = False


class CompileNotice(event.Listener):
    """A numba compile-event listener that prints :data:`MESSAGE` at the first compilation
    (cache loads raise no event)."""

    def __init__(self, stream):
        super().__init__()
        self.stream = stream
        self.compiled = False

    def on_start(self, event) -> None:
        if not self.compiled:
            self.compiled = True
            if self.stream is not None:
                print(MESSAGE, file=self.stream, flush=True)

    def on_end(self, event) -> None:
        pass


def warm_up(stream=sys.stderr) -> float:
    """Compile or load every kernel of the solver, the world check and the OMPL state space,
    once per process; later calls return at once.

    ``stream``: where the one-time compile notice goes (None: nowhere). Returns the seconds
    spent (0.0 when already warm in this process).

    >>> from rs_ompl.warmup import warm_up
    >>> seconds = warm_up(stream=None)
    >>> warm_up(stream=None)
    0.0
    """
    global _DONE
    with _LOCK:
        if _DONE:
            return 0.0
        listener = CompileNotice(stream)
        t0 = time.perf_counter()
        with event.install_listener("numba:compile", listener):
            _exercise()
        _DONE = True
        elapsed = time.perf_counter() - t0
        if listener.compiled and stream is not None:
            print(f"kernels compiled in {elapsed:.0f} s (cached: later runs load them)",
                  file=stream, flush=True)
        return elapsed


def _exercise() -> None:
    """One call of each compiled function with the argument types planning uses."""
    import numpy as np

    from .ompl_plugin.compat import ob, set_pose
    from .ompl_plugin.state_space import GeometricReedsSheppStateSpace
    from .rs.sampling import curve_samples
    from .rs.solver import shortest_path
    from .world.collision import World
    from .world.scene import scene_from_dict

    a, b = (0.0, 0.0, 0.0), (-4.0, 3.0, 1.0)
    path = shortest_path(a, b, 1.0)  # rs/geometric.py: solve, solve_q1, distance_one
    path.sample(0.5)  # rs/path.py: sample_segments
    curve_samples(a, b, 1.0, 0.5)  # rs/sampling.py: the motion check's sampler
    world = World(scene_from_dict(_SCENE), padding=0.05)
    world.flags(np.array([a, b]))  # world/collision.py: the pre-filter
    space = GeometricReedsSheppStateSpace(1.0)  # state_reads: the layout probe
    s1, s2 = ob.State(space), ob.State(space)
    set_pose(s1(), a)
    set_pose(s2(), b)
    space.distance(s1(), s2())  # state_reads: the compiled distance on OMPL's states
    from .rs.word_summary import shortest_word_cost, weighted_summaries

    pair = np.array([a]), np.array([b])
    weighted_summaries(*pair, 1.0, 1.0, 3.0, 1)  # the optimizer's weighted batch
    shortest_word_cost(a, b, 1.0, 1.0, 3.0)  # the objective's price of a shortest word
    from . import Cost

    nodes = np.array([a, b, a])
    shortest_path(a, b, 1.0, cost=Cost(1.0, 3.0), start_gear=1)  # the optimizer's edges
    from .compiled.curve_check import CurveCheck
    from .planning.lazy_search import cheapest_chain
    from .planning.optimize import Steering, tree_nodes

    CurveCheck(world, 0.1).free(Steering(1.0, Cost(1.0, 3.0)), a, b, 1)  # the edges' checks
    from .compiled.curve_check import PoseCheck

    PoseCheck(world).first_invalid(np.array([a, b, (10.0, 10.0, 0.0)]))  # the stage's checks

    tree_nodes(nodes, a, b, 1.0, np.inf)  # the wide round's choice: distances from a tuple
    from .rs.solver import PARALLEL_MIN_PAIRS

    tree = np.zeros((PARALLEL_MIN_PAIRS, 3))  # a big tree: the threaded batches
    tree_nodes(tree, a, b, 1.0, np.inf)
    cost = np.full((2, 2, 2), np.inf)
    cost[:, 0, 1] = 1.0
    cheapest_chain(cost, np.full((2, 2, 2), -1, np.int64), 0, 1)  # the optimizer's A*
    from .compiled.core import warm_up as warm_rrtstar

    warm_rrtstar()  # the default planner's loop (rs-rrtstar)


# A scene with one of each obstacle kind the pre-filter handles (a polygon, a box).
_SCENE = {
    "name": "warm-up",
    "bounds": {"xmin": -20, "xmax": 20, "ymin": -20, "ymax": 20},
    "vehicle": {"wheelbase": 2.8, "front_overhang": 0.96, "rear_overhang": 0.929,
                "width": 1.942, "turning_radius": 3.0},
    "start": [0.0, 0.0, 0.0], "goal": [-4.0, 3.0, 1.0],
    "obstacles": [{"polygon": [[8, 8], [12, 8], [12, 12], [8, 12]]},
                  {"box": {"center": [-10, -10], "size": [2, 1]}}],
}
