"""CPU time per iteration of the compiled RRT* core alone, two source trees side by side.

    python benchmarks/core_cpu_pairs.py --trees OLD_CHECKOUT NEW_CHECKOUT \
        [--scenes garage-entrance parallel-gap-1.2] [--seed 1] [--iterations 20000]
        [--repeats 3] [--out benchmarks/results/core_cpu_pairs.json]

Each run is one process importing ``rs_ompl`` from one checkout (``PYTHONPATH``), the two
alternating so that the machine's load falls on both alike: the core of ``plan(planner=
"rs-rrtstar")`` on the scene's ends (as ``benchmarks/compiled_planners.py`` chooses them), the
world padded by 0.05 m, range 1.5 turning radii, warmed outside the timing, then
``--iterations`` iterations timed by the process's CPU time. Recorded per run: CPU
microseconds per iteration, the tree's hash (poses, parents; equal hashes: the same tree),
vertices, FCL poses and the core's counters. Not a test.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

CHILD = r"""
import hashlib, json, sys, time
import numpy as np
from rs_ompl.compiled.core import RRTstarCore, RRTstarSettings
from rs_ompl.compiled.footprint import obstacles
from rs_ompl.planning import path_step, tree_root
from rs_ompl.world.bundled import resolve_scene
from rs_ompl.world.collision import World
from rs_ompl.world.scene import load_any

name, seed, n = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
scene = load_any(resolve_scene(name))
world = World(scene, padding=0.05)
r = scene.vehicle.turning_radius
ends = (scene.start, scene.goal) if tree_root(World(scene), scene) == "start" else \
    (scene.goal, scene.start)

def make():
    core = RRTstarCore(obstacles(*world.prefilter_arrays), scene.bounds, r,
                       path_step(scene.vehicle), RRTstarSettings(range=1.5 * r), seed,
                       world.collides)
    core.add_start(ends[0])
    core.set_goals([ends[1]])
    return core

make().run(lambda: False, max_iterations=50)
core = make()
fcl = world.checks
t0 = time.process_time()
core.run(lambda: False, max_iterations=n)
cpu = time.process_time() - t0
h = hashlib.sha1()
for a in core.edges():
    h.update(np.ascontiguousarray(a).tobytes())
print(json.dumps({"us_per_iteration": 1e6 * cpu / core.iterations, "tree": h.hexdigest()[:16],
                  "iterations": core.iterations, "vertices": core.vertices,
                  "fcl_poses": world.checks - fcl, **core.counters()}))
"""


def run(tree: str, scene: str, seed: int, iterations: int) -> dict:
    env = dict(os.environ, PYTHONPATH=str(Path(tree).resolve()))
    out = subprocess.run([sys.executable, "-c", CHILD, scene, str(seed), str(iterations)],
                         env=env, capture_output=True, text=True, check=True, cwd=tree)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trees", nargs=2, required=True, metavar=("OLD", "NEW"))
    ap.add_argument("--scenes", nargs="+", default=["garage-entrance", "parallel-gap-1.2"])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--iterations", type=int, default=20000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", default="benchmarks/results/core_cpu_pairs.json")
    args = ap.parse_args()
    commits = [subprocess.run(["git", "describe", "--always", "--dirty"], cwd=t, text=True,
                              capture_output=True).stdout.strip() for t in args.trees]
    rows = []
    for scene in args.scenes:
        for repeat in range(args.repeats):
            for label, tree in zip(("old", "new"), args.trees, strict=True):
                row = {"scene": scene, "tree": label, "repeat": repeat,
                       **run(tree, scene, args.seed, args.iterations)}
                rows.append(row)
                print(f"{scene} {label} {row['us_per_iteration']:.1f} us/it, tree "
                      f"{row['tree']}, FCL poses {row['fcl_poses']}", flush=True)
    meta = {"commits": dict(zip(("old", "new"), commits, strict=True)), "seed": args.seed,
            "iterations": args.iterations, "load_average_at_end": os.getloadavg()}
    Path(args.out).write_text(json.dumps({**meta, "runs": rows}, indent=1) + "\n")


if __name__ == "__main__":
    main()
