"""Weighted batch kernel against the unweighted one, side by side on the same pairs, one run.

    python benchmarks/weighted_speed.py [--pairs 100000] [--repeats 5] [--seed 0]
                                        [--out weighted-results] [--baseline PACKAGE]

Pairs: positions uniform in [-10, 10]^2 m, any heading, turning radius 1 m (the pairs of
``benchmarks/solver_speed.py``), and a planner-like set (goals within 3 m of their starts).
For each cost: the batch kernel on one thread (``solver.weighted_rows_serial``, compiled
without threads, as ``distances`` runs batches under 1000 pairs) and ``distances(...,
cost=...)`` on all threads, against the unweighted kernel on the same pairs, timed alternately
(best of ``--repeats``), and the ratio per pair; the one-thread kernels also by the thread's
CPU time (``time.thread_time``: on a shared machine it leaves out the waits for a core).
``--baseline PACKAGE``: another copy of ``rs_ompl/rs`` importable as ``PACKAGE`` (e.g. main's,
``git archive main rs_ompl/rs | tar -x`` and the ``rs`` directory renamed, on ``PYTHONPATH``),
whose one-thread weighted kernel is timed in the same loop, by CPU time, beside this one.
Writes ``OUT/weighted_speed.json``. Not a test.
"""

from __future__ import annotations

import argparse
import importlib
import json
import math
import os
import platform
import time

import numpy as np

from rs_ompl import Cost, distances
from rs_ompl.planning.problem import PARKING_COST
from rs_ompl.rs import solver

WEIGHTED_ONE = solver.weighted_rows_serial
PLAIN_ONE = solver.distance_rows_serial
# the planner's default (rs_ompl.planning.problem.PARKING_COST) first, then the issue's
COSTS = (PARKING_COST, Cost(1.0, 1.0), Cost(1.0, 5.0), Cost(2.0, 0.0), Cost(2.0, 5.0),
         Cost(5.0, 20.0))


def timed(fn, *args, **kwargs):
    t = time.perf_counter()
    fn(*args, **kwargs)
    return time.perf_counter() - t


def cpu_timed(fn, *args):
    """CPU time of the calling thread (for the one-thread kernels: unlike the wall clock, it
    does not count the time the thread waits for a core another process holds)."""
    t = time.thread_time()
    fn(*args)
    return time.thread_time() - t


def pair_sets(rng, n):
    a = np.column_stack([rng.uniform(-10, 10, (n, 2)), rng.uniform(-math.pi, math.pi, n)])
    b = np.column_stack([rng.uniform(-10, 10, (n, 2)), rng.uniform(-math.pi, math.pi, n)])
    near = a.copy()
    ang = rng.uniform(-math.pi, math.pi, n)
    d = rng.uniform(0.0, 3.0, n)
    near[:, 0] += d * np.cos(ang)
    near[:, 1] += d * np.sin(ang)
    near[:, 2] = rng.uniform(-math.pi, math.pi, n)
    return {"random within 10 m": (a, b), "goals within 3 m": (a, near)}


def compare(a, b, repeats, baseline=None):
    n = len(a)
    rows = {}
    for cost in COSTS:
        w = (cost.reverse, cost.cusp, 0)
        WEIGHTED_ONE(a[:10], b[:10], 1.0, 10, *w)  # compile outside the timing
        t_plain = t_weighted = t_plain_all = t_weighted_all = c_plain = c_weighted = math.inf
        c_base = math.inf
        if baseline is not None:
            baseline(a[:10], b[:10], 1.0, 10, *w)
        for _ in range(repeats):  # alternate, so that load changes hit both alike
            t_plain = min(t_plain, timed(PLAIN_ONE, a, b, 1.0, n, True))
            t_weighted = min(t_weighted, timed(WEIGHTED_ONE, a, b, 1.0, n, *w))
            c_plain = min(c_plain, cpu_timed(PLAIN_ONE, a, b, 1.0, n, True))
            c_weighted = min(c_weighted, cpu_timed(WEIGHTED_ONE, a, b, 1.0, n, *w))
            if baseline is not None:
                c_base = min(c_base, cpu_timed(baseline, a, b, 1.0, n, *w))
            t_plain_all = min(t_plain_all, timed(distances, a, b, 1.0))
            t_weighted_all = min(t_weighted_all, timed(distances, a, b, 1.0, cost=cost))
        rows[str(cost)] = {
            "one_thread_us_per_pair": {"unweighted": 1e6 * t_plain / n,
                                       "weighted": 1e6 * t_weighted / n},
            "one_thread_ratio": t_weighted / t_plain,
            "one_thread_cpu_us_per_pair": {"unweighted": 1e6 * c_plain / n,
                                           "weighted": 1e6 * c_weighted / n},
            "one_thread_cpu_ratio": c_weighted / c_plain,
            "distances_all_threads_us_per_pair": {"unweighted": 1e6 * t_plain_all / n,
                                                  "weighted": 1e6 * t_weighted_all / n},
            "all_threads_ratio": t_weighted_all / t_plain_all,
        }
        if baseline is not None:
            rows[str(cost)]["baseline_one_thread_cpu_us_per_pair"] = 1e6 * c_base / n
            rows[str(cost)]["baseline_one_thread_cpu_ratio"] = c_base / c_plain
        print(f"  {cost}: one thread x{t_weighted / t_plain:.2f} (CPU time "
              f"x{c_weighted / c_plain:.2f}) "
              f"({1e6 * t_weighted / n:.3f} vs {1e6 * t_plain / n:.3f} us), all threads "
              f"x{t_weighted_all / t_plain_all:.2f}"
              + (f"; baseline CPU time x{c_base / c_plain:.2f}" if baseline is not None else ""),
              flush=True)
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=100_000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default="weighted-results")
    ap.add_argument("--note", default="", help="a note stored in the results file")
    ap.add_argument("--baseline", default=None,
                    help="a package holding another copy of rs_ompl/rs, timed beside this one")
    args = ap.parse_args()
    baseline = None
    if args.baseline:
        baseline = solver.on_one_thread(
            importlib.import_module(args.baseline + ".weighted").weighted_many)
    rng = np.random.default_rng(args.seed)
    result = {"note": args.note, "pairs": args.pairs, "repeats": args.repeats, "seed": args.seed,
              "machine": f"{platform.processor() or platform.machine()}, "
                         f"{os.cpu_count()} cores", "load_average_before": os.getloadavg()[0],
              "baseline": args.baseline, "sets": {}}
    for name, (a, b) in pair_sets(rng, args.pairs).items():
        print(name)
        result["sets"][name] = compare(a, b, args.repeats, baseline)
    result["load_average_after"] = os.getloadavg()[0]
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "weighted_speed.json"), "w") as fh:
        json.dump(result, fh, indent=2)


if __name__ == "__main__":
    main()
