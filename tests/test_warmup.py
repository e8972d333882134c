"""warm_up(): every kernel the planner uses is compiled or loaded before planning starts, and
the terminal hears about a compilation once."""

from __future__ import annotations

import io
import subprocess
import sys
from pathlib import Path

from numba import njit
from numba.core import event

from rs_ompl.warmup import MESSAGE, CompileNotice, warm_up

ROOT = Path(__file__).resolve().parents[1]

# In a fresh process: warm up, then plan (a tight-end scene, so the stage runs, OMPL's space
# with the batched check, a solved plan, so the optimizer runs, and the default planner) and
# list every numba dispatcher that gained a compiled (or cache-loaded) overload while planning.
_PLAN_AFTER_WARM_UP = """
import gc
from numba.core.dispatcher import Dispatcher
from rs_ompl.warmup import warm_up

warm_up(stream=None)

def overloads():
    out = {}
    for d in gc.get_objects():
        try:
            if isinstance(d, Dispatcher):
                out[id(d)] = (d, len(d.overloads))
        except ReferenceError:  # a dead weak proxy
            pass
    return out

before = overloads()
from rs_ompl.planning import plan

r1 = plan("scenes/parallel-gap-1.2.json", "rrtstar", 120.0, seed=1, max_iterations=400)
r2 = plan("scenes/three-point-turn.json", "rrtstar", 120.0, "ompl-batched",
          max_iterations=300)
r3 = plan("scenes/parallel-parking.json", "rrtstar", 120.0, seed=1, max_iterations=300)
r4 = plan("scenes/parallel-gap-1.2.json", time_limit=120.0, seed=1, max_iterations=400)
assert r4.planner == "rs-rrtstar" and "tight_end_time" in r4.stats, r4.stats  # the default
assert "tight_end_time" in r1.stats, r1.stats  # the stage ran
assert r3.stats.get("optimizer_checks", 0) > 0, r3.stats  # the optimizer checked edges
import numpy as np
from rs_ompl.planning.optimize import tree_nodes
tree = np.random.default_rng(0).uniform(-5, 5, (1500, 3))  # a big tree: threaded batches
tree_nodes(tree, (0.0, 0.0, 0.0), (3.0, 1.0, 0.5), 1.0, 40.0)
new = sorted(d.py_func.__qualname__ for k, (d, n) in overloads().items()
             if n > before.get(k, (None, 0))[1])
print("NEW:", new)
"""


def test_planning_after_warm_up_compiles_and_loads_nothing():
    out = subprocess.run([sys.executable, "-c", _PLAN_AFTER_WARM_UP], cwd=ROOT,
                         capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, out.stderr[-3000:]
    line = [s for s in out.stdout.splitlines() if s.startswith("NEW:")][-1]
    assert line == "NEW: []", f"kernels first used while planning: {line}"


def test_the_notice_comes_once_at_the_first_compilation_and_not_for_cache_loads():
    buf = io.StringIO()
    announce = CompileNotice(buf)

    def f(x):
        return x + 1

    with event.install_listener("numba:compile", announce):
        fn = njit(f)  # no cache: a real compilation
        fn(1)
        fn(1.5)  # a second signature: no second notice
    assert buf.getvalue() == MESSAGE + "\n"
    quiet = io.StringIO()
    with event.install_listener("numba:compile", CompileNotice(quiet)):
        fn(2)  # already compiled: no event
    assert quiet.getvalue() == ""


def test_warm_up_runs_once_per_process_and_a_warm_cache_prints_nothing():
    warm_up(stream=None)  # writes the cache if this run had not yet
    assert warm_up(stream=None) == 0.0
    from rs_ompl.compiled.core import warm_up as warm_compiled

    warm_compiled()
    # a second process: the solver's kernels and the compiled planner's load from the cache
    out = subprocess.run([sys.executable, "-c", "import io, sys\n"
                          "from numba.core import event\n"
                          "from rs_ompl.warmup import CompileNotice, warm_up\n"
                          "from rs_ompl.compiled.core import warm_up as warm_compiled\n"
                          "buf = io.StringIO(); warm_up(stream=buf)\n"
                          "with event.install_listener('numba:compile', CompileNotice(buf)):\n"
                          "    warm_compiled()\n"
                          "sys.stdout.write(buf.getvalue())"],
                         cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    assert MESSAGE not in out.stdout
