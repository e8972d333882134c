"""Every returned path through the tests' independent footprint check.

    python benchmarks/footprint_audit.py [--seeds 1 2 3] [--time 3] [--spaces geometric ompl]
                                         [--planners default rrtstar] [--tpcap DIR]
                                         [--jobs 2] [--out verify-results]

Plans each bundled scene and each TPCAP case found in ``--tpcap`` with each of ``--planners``
(``default``: ``plan()``'s default planner of the space, the compiled RRT* on ours and OMPL's
RRT* on OMPL's; the compiled planners are skipped on OMPL's space, where they do not plan) and
``plan()``'s default cost (one process per run, so that OMPL's seed holds; each row records
the planner, the cost's weights, the cusps and the least clearance), and checks the poses of
every returned path,
1 cm apart, with ``rs_ompl.reference.footprint``: shapely polygons built from the scene file
itself (not from ``rs_ompl.world``, not FCL) and the car rectangle from the vehicle's
dimensions. Writes ``OUT/footprint_audit.json``: per run the scene, space, seed, whether it
solved, and the first violation if any; and the totals.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import json
import multiprocessing
import os
from pathlib import Path

HERE = Path(__file__).resolve().parent


def _audit(scene: str, space: str, seed: int, time_limit: float, planner: str) -> dict:
    """One run, in its own process: plan, then the independent check of the returned path."""
    from rs_ompl.planning import plan
    from rs_ompl.reference.footprint import first_violation, json_obstacles, tpcap_obstacles

    result = plan(scene, None if planner == "default" else planner, time_limit, space,
                  seed=seed)
    q = result.quality  # the cost plan() priced the path with: its default (issue 15)
    row = {"scene": Path(scene).stem, "space": space, "seed": seed, "solved": result.solved,
           "planner": result.planner,
           "length": result.length if result.solved else None,
           "cusps": result.cusps if result.solved else None,
           "reverse_weight": q.get("reverse_weight"), "cusp_weight": q.get("cusp_weight"),
           "min_clearance": q.get("min_clearance"), "violation": None}
    if result.solved:
        load = tpcap_obstacles if scene.endswith(".csv") else json_obstacles
        obstacles, vehicle, bounds = load(scene)
        row["violation"] = first_violation(result.poses(0.01), obstacles, vehicle, bounds)
    return row


def _scenes(tpcap: str | None) -> list[str]:
    from rs_ompl.world.bundled import bundled_scenes, tpcap_cases

    return [str(p) for p in bundled_scenes() + ([] if tpcap is None else tpcap_cases(tpcap))]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--time", type=float, default=3.0, help="planning seconds per run")
    ap.add_argument("--spaces", nargs="+", default=["geometric", "ompl"])
    ap.add_argument("--planners", nargs="+", default=["default"],
                    help="plan()'s planner names; 'default': the space's default planner")
    ap.add_argument("--tpcap", metavar="DIR", default=None,
                    help="a folder of TPCAP cases (Case1.csv ...) to audit too")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="verify-results", help="output folder")
    args = ap.parse_args()
    from rs_ompl.ompl_plugin.planners import COMPILED_PLANNERS

    specs = [(scene, space, seed, args.time, planner) for scene in _scenes(args.tpcap)
             for space in args.spaces for seed in args.seeds for planner in args.planners
             if space == "geometric" or planner not in COMPILED_PLANNERS]
    rows = []
    context = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(args.jobs, mp_context=context,
                                                max_tasks_per_child=1) as pool:
        futures = [pool.submit(_audit, *spec) for spec in specs]
        try:
            for i, future in enumerate(concurrent.futures.as_completed(futures), 1):
                rows.append(future.result())
                print(f"\r{i}/{len(specs)} runs", end="", flush=True)
        except KeyboardInterrupt:
            pool.shutdown(wait=False, cancel_futures=True)
            print("\ninterrupted: writing the finished runs")
    print()
    rows.sort(key=lambda r: (r["scene"], r["space"], r["planner"], r["seed"]))
    bad = [r for r in rows if r["violation"]]
    out = {"runs": rows, "planned": len(rows), "solved": sum(r["solved"] for r in rows),
           "violations": len(bad), "time_limit": args.time, "seeds": args.seeds,
           "planners": sorted({r["planner"] for r in rows})}
    for r in bad:
        print(f"{r['scene']} {r['space']} {r['planner']} seed {r['seed']}: {r['violation']}")
    print(f"{out['solved']} of {out['planned']} runs solved, {out['violations']} returned paths "
          "fail the independent footprint check")
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "footprint_audit.json"), "w") as fh:
        json.dump(out, fh, indent=1)


if __name__ == "__main__":
    main()
