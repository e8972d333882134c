"""Success rate and median length of RRT* on the bundled scenes and the TPCAP cases.

    python benchmarks/planning_success.py [--time 10] [--seeds 10] [--tpcap-seeds 1]
        [--planner rrtstar] [--jobs 2] [--only NAME ...] [--json out.json]

Every run is a fresh process (OMPL seeds its random numbers once per process), ``--jobs`` at a
time. Bundled scenes run with our space; TPCAP cases (``../shared/tpcap`` when present) run with
both our space and OMPL's ``ReedsSheppStateSpace`` on the same world and seeds. Prints a table
and writes JSON.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TPCAP = ROOT.parent / "shared" / "tpcap"

RUN = """
import json, sys
from rs_ompl.planning import plan
r = plan(sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4], int(sys.argv[5]))
print(json.dumps({"solved": r.solved, "length": r.length, "cusps": r.cusps,
                  "time": r.planning_time, "reason": r.reason,
                  "vertices": r.stats.get("vertices"), "iterations": r.stats.get("iterations")}))
"""


def run_one(task):
    scene, planner, limit, space, seed = task
    proc = subprocess.run([sys.executable, "-c", RUN, str(scene), planner, str(limit), space,
                           str(seed)], capture_output=True, text=True, timeout=10 * limit + 120)
    if proc.returncode != 0:
        error = (proc.stderr.strip().splitlines() or [f"exit status {proc.returncode}"])[-1]
        print(f"\n{task[0].stem} {task[3]} seed {task[4]}: {error}", file=sys.stderr)
        return task, {"solved": False, "error": error}
    return task, json.loads(proc.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--time", type=float, default=10.0)
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--tpcap-seeds", type=int, default=1)
    ap.add_argument("--planner", default="rrtstar")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--only", nargs="*", default=None, help="scene names to run")
    ap.add_argument("--json", default="benchmarks/results/planning_success.json")
    args = ap.parse_args()
    tasks = []
    for path in sorted((ROOT / "scenes").glob("*.json")):
        if args.only is None or path.stem in args.only:
            tasks += [(path, args.planner, args.time, "geometric", s)
                      for s in range(1, args.seeds + 1)]
    cases = sorted(TPCAP.glob("Case*.csv"), key=lambda p: int(p.stem[4:])) if TPCAP.is_dir() else []
    for path in cases:
        if args.only is None or path.stem in args.only:
            for space in ("geometric", "ompl"):
                tasks += [(path, args.planner, args.time, space, s)
                          for s in range(1, args.tpcap_seeds + 1)]
    results = []
    t0 = time.time()
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for i, (task, res) in enumerate(pool.map(run_one, tasks), 1):
            results.append((task, res))
            left = (time.time() - t0) / i * (len(tasks) - i)
            print(f"\r[{i}/{len(tasks)}] {task[0].stem:<22} {task[3]:<9} seed {task[4]}: "
                  f"{'solved' if res.get('solved') else 'failed'}   ~{left:.0f} s left   ",
                  end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    table = {}
    for (scene, _, _, space, _), res in results:
        row = table.setdefault((scene.stem, space), {"runs": 0, "solved": 0, "lengths": [],
                                                     "cusps": [], "vertices": []})
        row["runs"] += 1
        if res.get("solved"):
            row["solved"] += 1
            row["lengths"].append(res["length"])
            row["cusps"].append(res["cusps"])
        if res.get("vertices") is not None:
            row["vertices"].append(res["vertices"])
    print(f"{args.planner}, {args.time:g} s per run")
    print(f"{'scene':<22} {'space':<10} {'solved':>8} {'median length':>14} {'median cusps':>13} "
          f"{'median vertices':>16}")
    out_rows = []
    for (name, space), row in table.items():
        med = statistics.median(row["lengths"]) if row["lengths"] else float("nan")
        cus = statistics.median(row["cusps"]) if row["cusps"] else float("nan")
        ver = statistics.median(row["vertices"]) if row["vertices"] else float("nan")
        print(f"{name:<22} {space:<10} {row['solved']:>3}/{row['runs']:<4} {med:>14.2f} "
              f"{cus:>13.1f} {ver:>16.0f}")
        out_rows.append({"scene": name, "space": space, "runs": row["runs"],
                         "solved": row["solved"], "median_length": med,
                         "median_cusps": cus, "median_vertices": ver,
                         "lengths": row["lengths"]})
    os.makedirs(os.path.dirname(args.json) or ".", exist_ok=True)
    with open(args.json, "w") as fh:
        json.dump({"planner": args.planner, "time": args.time, "seeds": args.seeds,
                   "tpcap_seeds": args.tpcap_seeds, "machine": platform.platform(),
                   "cpus": os.cpu_count(), "date": time.strftime("%Y-%m-%d"),
                   "rows": out_rows}, fh, indent=2)
    print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
