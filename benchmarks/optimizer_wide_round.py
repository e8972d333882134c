"""The optimizer's wide round, side by side (issue 15): one process per run.

    python benchmarks/optimizer_wide_round.py [--scenes NAME ...] [--seeds 3] [--time 10]
        [--tree 0 120] [--choice least sample] [--share 0.2 0.4] [--goal-shots 1 0]
        [--max-iterations N] [--pythonpath CHECKOUT --label NAME]
        [--out optimizer_wide_round.jsonl]

Each run: ``plan(scene, "rrtstar", time, seed=s, max_iterations=N)`` with the default cost,
for every combination of

* ``--tree``: ``rs_ompl.planning.optimize.TREE_NODES`` (0: no wide round);
* ``--choice``: how the wide round picks its tree vertices: ``least`` (today's
  :func:`rs_ompl.planning.optimize.tree_nodes`: only those a cheaper path can pass, half of
  them by the least bound) or ``sample`` (the choice before it: a fixed-seed sample of all
  vertices, kept here as the baseline);
* ``--share``: ``OPTIMIZE_SHARE``, the optimizer's share of the time limit;
* ``--goal-shots``: ``GOAL_SHOTS`` (1: every node joined to the goal at any distance; 0: only
  within the reach, as before).

One JSON line per run (cusps, length, weighted cost, planning and optimizer seconds and rounds,
the cost before the optimizer). With ``--max-iterations`` and a generous ``--time`` the planner's
path is the same in every configuration (a paired comparison of the optimizer alone); without,
the runs are wall-clock bound: run them on a quiet machine. ``--pythonpath`` runs the workers
on another checkout of rs_ompl (e.g. an older commit, for its optimizer's time and result side
by side), ``--label`` names the records.
"""

from __future__ import annotations

import argparse
import itertools
import json
import os
import subprocess
import sys

WORKER = r"""
import json, sys
import numpy as np
import rs_ompl.planning.facade as facade
import rs_ompl.planning.optimize as opt
spec = json.loads(sys.argv[1])
opt.TREE_NODES = spec["tree"]
facade.OPTIMIZE_SHARE = spec["share"]
opt.GOAL_SHOTS = bool(spec["goal_shots"])
if spec["choice"] == "sample":  # the choice before tree_nodes: a sample of all vertices
    def sample(extra, start, goal, radius, bound, count=None):
        extra = np.asarray(extra, dtype=float).reshape(-1, 3)
        if len(extra) <= opt.TREE_NODES:
            return extra
        pick = np.random.default_rng(opt.OptimizeSettings.seed).choice(
            len(extra), opt.TREE_NODES, replace=False)
        return extra[np.sort(pick)]
    opt.tree_nodes = sample
from rs_ompl.planning import plan
r = plan(spec["scene"], "rrtstar", spec["time"], seed=spec["seed"],
         max_iterations=spec["max_iterations"])
ok = r.solved
print(json.dumps({**{k: v for k, v in spec.items() if k != "scene"},
                  "scene": spec["scene"].split("/")[-1], "solved": ok,
                  "cusps": r.cusps if ok else None, "length": round(r.length, 2) if ok else None,
                  "cost": round(r.quality["weighted_cost"], 2) if ok else None,
                  "t": round(r.planning_time, 2),
                  "opt_t": round(r.stats.get("optimizer_time", 0.0), 2),
                  "rounds": r.stats.get("optimizer_rounds"),
                  "before": round(r.stats.get("optimizer_cost_before", 0.0), 2)}))
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", nargs="+", default=["garage-pillars", "three-point-turn",
                                                    "dead-end-u-turn"])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--time", type=float, default=10.0)
    ap.add_argument("--tree", type=int, nargs="+", default=[120])
    ap.add_argument("--choice", nargs="+", default=["least"], choices=["least", "sample"])
    ap.add_argument("--share", type=float, nargs="+", default=[0.2])
    ap.add_argument("--goal-shots", type=int, nargs="+", default=[1], choices=[0, 1])
    ap.add_argument("--max-iterations", type=int, default=None)
    ap.add_argument("--pythonpath", default=None, help="run the workers on this checkout")
    ap.add_argument("--label", default="", help="a name for the records")
    ap.add_argument("--out", default="optimizer_wide_round.jsonl")
    args = ap.parse_args()
    with open(args.out, "a") as out:
        for seed, scene, tree, choice, share, shots in itertools.product(
                range(1, args.seeds + 1), args.scenes, args.tree, args.choice, args.share,
                args.goal_shots):
            spec = {"scene": scene, "seed": seed, "tree": tree, "choice": choice,
                    "share": share, "goal_shots": shots, "time": args.time,
                    "max_iterations": args.max_iterations, "label": args.label}
            env = dict(os.environ)
            if args.pythonpath:
                env["PYTHONPATH"] = args.pythonpath
            proc = subprocess.run([sys.executable, "-c", WORKER, json.dumps(spec)],
                                  capture_output=True, text=True, check=False, env=env)
            line = (proc.stdout.strip().splitlines() or ["{}"])[-1]
            out.write(line + "\n")
            out.flush()
            print(line, file=sys.stderr)


if __name__ == "__main__":
    main()
