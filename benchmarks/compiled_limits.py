"""How soon the compiled planners return after their time limit and after Ctrl-C.

    python benchmarks/compiled_limits.py [--scenes NAME ...] [--planners rs-rrtstar ...]
        [--limits 0.5 2] [--seeds 1 2 3] [--tpcap TPCAP_FOLDER]
        [--out benchmarks/results/compiled_limits.json]

The problem is ``plan()``'s (our space, the parking cost, the world padded by half the
resolution, the planner's parameters and ends), built by the same functions, and the planner
is solved directly with ``SimpleSetup.solve``: no tight-end stage, simplification or
optimizer, so what is timed is the planner's loop alone. Two measurements per scene, planner
and seed, in one process per planner (its kernels compiled outside the timing):

* **limit**: ``solve(limit)`` for each ``--limits``; recorded ``overrun`` = wall seconds from
  the call to its return less the limit (negative when the planner stopped by itself, as
  RRT-Connect does once solved: ``stopped_early``);
* **Ctrl-C**: a timer thread sends the process SIGINT ``0.3 + 0.1 seed`` seconds into a
  ``solve`` with a 30 s limit (a signal not honoured shows as a latency near 30 s), under
  :class:`rs_ompl.planning.run.StopOnSigint` (what ``plan()`` uses; the child restores
  Python's SIGINT handler first, which a shell's background job starts without); recorded
  ``latency`` = seconds from the signal to the return. Python runs the signal's handler
  between two compiled chunks (the loop reads its condition there).

The issue's target is a return within 0.1 s of the limit and of Ctrl-C. Not a test.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from compiled_planners import scene_files  # noqa: E402 - this folder's: that benchmark's scenes

CHILD = r"""
import json, os, signal, sys, threading, time
from rs_ompl.ompl_plugin.compat import seed_rng
from rs_ompl.ompl_plugin.planners import RESOLUTION
from rs_ompl.planning.problem import (PARKING_COST, Worlds, attach_planner, build_problem,
                                      planner_ends, validated_scene)
from rs_ompl.planning.run import StopOnSigint, condition
from rs_ompl.warmup import warm_up
from rs_ompl.world.scene import load_any

planner, limits, seeds, files = json.loads(sys.argv[1])
# a terminal's process: a shell's background job starts with SIGINT ignored, and then
# StopOnSigint (as plan()) leaves it ignored
signal.signal(signal.SIGINT, signal.default_int_handler)
CAP = 30.0  # the Ctrl-C solve's own limit: a signal not honoured shows as a latency near it
warm_up()

def problem(path, seed):
    scene = validated_scene(load_any(path), planner, 600.0, "geometric", RESOLUTION,
                            "auto", seed)
    worlds = Worlds.of(scene, RESOLUTION)
    seed_rng(seed)
    root, ends = planner_ends(worlds.true, scene, "auto")
    p = build_problem("geometric", scene, worlds, RESOLUTION, root, ends, PARKING_COST)
    attach_planner(p, scene, planner, None)
    return p

for path in files:
    name = os.path.splitext(os.path.basename(path))[0]
    for seed in seeds:
        for limit in limits:
            ss = problem(path, seed).ss
            t0 = time.perf_counter()
            ss.solve(limit)
            took = time.perf_counter() - t0
            print(json.dumps({"kind": "limit", "scene": name, "planner": planner, "seed": seed,
                              "limit": limit, "overrun": took - limit,
                              "stopped_early": took < limit,
                              "solved": bool(ss.haveExactSolutionPath())}), flush=True)
        ss = problem(path, seed).ss
        delay, sent = 0.3 + 0.1 * seed, []
        def interrupt():
            sent.append(time.perf_counter())
            os.kill(os.getpid(), signal.SIGINT)
        with StopOnSigint() as stop:
            timer = threading.Timer(delay, interrupt)
            t0 = time.perf_counter()
            timer.start()
            ss.solve(condition(lambda: stop.requested or time.perf_counter() - t0 > CAP))
            back = time.perf_counter()
            timer.cancel()  # a planner that stopped first (RRT-Connect, solved): no signal
            timer.join()  # (one that fires now still meets StopOnSigint's handler)
        print(json.dumps({"kind": "ctrl-c", "scene": name, "planner": planner, "seed": seed,
                          "delay": delay, "latency": back - sent[0] if sent else None,
                          "stopped_early": not sent or back < sent[0]}), flush=True)
"""


def run_planner(planner: str, limits, seeds, files) -> list[dict]:
    """The child's rows, each printed as it comes."""
    spec = json.dumps([planner, limits, seeds, files])
    rows = []
    with subprocess.Popen([sys.executable, "-c", CHILD, spec], stdout=subprocess.PIPE,
                          text=True) as proc:
        for line in proc.stdout:
            if line.startswith("{"):
                rows.append(json.loads(line))
                print(line.rstrip(), flush=True)
    if proc.returncode != 0:
        raise SystemExit(f"{planner}: the child failed (exit {proc.returncode})")
    return rows


def summary(rows: list[dict]) -> list[dict]:
    out = []
    for planner in sorted({r["planner"] for r in rows}):
        mine = [r for r in rows if r["planner"] == planner]
        over = [r["overrun"] for r in mine if r["kind"] == "limit" and not r["stopped_early"]]
        lat = [r["latency"] for r in mine if r["kind"] == "ctrl-c" and not r["stopped_early"]]
        out.append({"planner": planner, "limit_runs": len(over),
                    "largest_overrun": max(over, default=None),
                    "overruns_above_0.1": sum(v > 0.1 for v in over),
                    "ctrl_c_runs": len(lat), "largest_latency": max(lat, default=None),
                    "latencies_above_0.1": sum(v > 0.1 for v in lat)})
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", nargs="*", default=[])
    ap.add_argument("--planners", nargs="+",
                    default=["rs-rrtstar", "rs-prmstar", "rs-rrtconnect", "rrtstar"])
    ap.add_argument("--limits", nargs="+", type=float, default=[0.5, 2.0])
    ap.add_argument("--seeds", nargs="+", type=int, default=[1, 2, 3])
    ap.add_argument("--tpcap", default=None)
    ap.add_argument("--out", default="benchmarks/results/compiled_limits.json")
    args = ap.parse_args()
    files = scene_files(args.scenes, args.tpcap)
    started, rows = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), []
    for planner in args.planners:
        rows += run_planner(planner, args.limits, args.seeds, files)
        print(json.dumps([s for s in summary(rows) if s["planner"] == planner]), flush=True)
    words = [Path(w).name if os.path.isabs(w) else w for w in sys.argv[1:]]  # no local paths
    record = {"command": " ".join(["benchmarks/compiled_limits.py", *words]), "started": started,
              "finished": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
              "load_average": os.getloadavg(), "summary": summary(rows), "rows": rows}
    Path(args.out).write_text(json.dumps(record, indent=1) + "\n")
    for line in record["summary"]:
        print(json.dumps(line))


if __name__ == "__main__":
    main()
