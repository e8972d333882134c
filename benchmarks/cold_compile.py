"""numba's cold compile, source trees side by side: CPU seconds, wall seconds, peak memory.

    python benchmarks/cold_compile.py --trees CHECKOUT [CHECKOUT ...] \
        [--entries weighted warm_up] [--repeats 1] [--out benchmarks/results/cold_compile.json]

Each run is one process importing ``rs_ompl`` from one checkout (``PYTHONPATH``) with numba's
cache pointed at an empty folder (``NUMBA_CACHE_DIR``), so every kernel it calls is compiled,
as on a fresh install. Entries: ``weighted`` (one ``weighted_solve`` call: the weighted kernel
and the geometric kernel it seeds from), ``distance`` (one ``distance_one`` call: the geometric
kernel alone), ``warm_up`` (:func:`rs_ompl.warmup.warm_up`: everything the planner uses, as the
README's first command compiles it). The trees alternate, run by run, so that the machine's
load falls on them alike. Recorded per run: user + system CPU seconds of the child
(``os.times``), wall seconds, peak resident memory, the checkout's commit, and the ten
dispatchers whose first compilation took longest (inclusive wall seconds, from numba's compile
events). Not a test.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CHILD = r"""
import json, resource, sys, time
from numba.core import event

class Times(event.Listener):
    def __init__(self):
        super().__init__()
        self.open, self.done = {}, []
    def on_start(self, ev):
        self.open[id(ev.data["dispatcher"])] = time.perf_counter()
    def on_end(self, ev):
        d = ev.data["dispatcher"]
        t = self.open.pop(id(d), None)
        if t is not None:
            self.done.append((f"{d.py_func.__module__}.{d.py_func.__qualname__}",
                              time.perf_counter() - t))

times = Times()
with event.install_listener("numba:compile", times):
    entry = sys.argv[1]
    if entry == "weighted":
        from rs_ompl.rs.weighted import weighted_solve
        weighted_solve(0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 3.0, 0, True)
    elif entry == "distance":
        from rs_ompl.rs.geometric import distance_one
        distance_one(0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, True)
    else:
        from rs_ompl.warmup import warm_up
        warm_up(stream=None)
slowest = sorted(times.done, key=lambda r: -r[1])[:10]
print(json.dumps({"peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss // 1024,
                  "slowest_compiles_s": [[n, round(s, 2)] for n, s in slowest]}))
"""

ENTRIES = ("weighted", "distance", "warm_up")


def commit_of(tree: Path) -> str:
    out = subprocess.run(["git", "-C", str(tree), "rev-parse", "--short", "HEAD"],
                         capture_output=True, text=True)
    dirty = subprocess.run(["git", "-C", str(tree), "status", "--porcelain", "rs_ompl"],
                           capture_output=True, text=True).stdout.strip()
    return (out.stdout.strip() or "unknown") + ("+changes" if dirty else "")


def one_run(tree: Path, entry: str) -> dict:
    with tempfile.TemporaryDirectory(prefix="numba-cold-") as cache:
        env = dict(os.environ, PYTHONPATH=str(tree), NUMBA_CACHE_DIR=cache)
        t0 = time.perf_counter()
        proc = subprocess.Popen([sys.executable, "-c", CHILD, entry], env=env, cwd=cache,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        out, err = proc.communicate()
        wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"{entry} in {tree.name}: exit {proc.returncode}: "
                         f"{err.strip().splitlines()[-1] if err.strip() else ''}")
    record = {"entry": entry, "commit": commit_of(tree), "wall_s": round(wall, 1),
              "load_average": os.getloadavg()[0]}
    record.update(json.loads(out.strip().splitlines()[-1]))
    return record


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trees", nargs="+", required=True, type=Path)
    ap.add_argument("--entries", nargs="+", default=["weighted"], choices=ENTRIES)
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--out", default="benchmarks/results/cold_compile.json")
    args = ap.parse_args()
    runs = []
    for _ in range(args.repeats):
        for entry in args.entries:
            for tree in args.trees:
                before = os.times()
                record = one_run(tree.resolve(), entry)
                after = os.times()
                record["cpu_s"] = round((after.children_user - before.children_user)
                                        + (after.children_system - before.children_system), 1)
                runs.append(record)
                print(f"{record['commit']:>16} {entry:>9}: {record['cpu_s']:7.1f} s CPU, "
                      f"{record['wall_s']:7.1f} s wall, load {record['load_average']:.1f}",
                      flush=True)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps({"runs": runs}, indent=1) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
