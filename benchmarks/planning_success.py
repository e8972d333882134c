"""Success rate and median length of RRT* on the bundled scenes and the TPCAP cases.

    python benchmarks/planning_success.py [--time 10] [--seeds 10] [--tpcap-seeds 1]
        [--planner rrtstar] [--jobs 2] [--only NAME ...] [--out DIR] [--json out.json]

A sweep of the benchmark suite (``rs_ompl.bench``: one fresh process per run, ``--jobs`` at a
time, resumable under ``--out``): bundled scenes with our space; TPCAP cases
(``../shared/tpcap`` when present) with both our space and OMPL's ``ReedsSheppStateSpace`` on the
same world and seeds. Prints a table and writes JSON.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import tempfile
import time
from pathlib import Path

from rs_ompl.bench.sweep import make_specs, run_sweep
from rs_ompl.bench.tables import median, scene_name
from rs_ompl.cli import bundled_scenes

TPCAP = Path(__file__).resolve().parent.parent.parent / "shared" / "tpcap"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--time", type=float, default=10.0)
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--tpcap-seeds", type=int, default=1)
    ap.add_argument("--planner", default="rrtstar")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--only", nargs="*", default=None, help="scene names to run")
    ap.add_argument("--out", default=None, help="sweep folder (default: a temporary one)")
    ap.add_argument("--json", default="benchmarks/results/planning_success.json")
    args = ap.parse_args()

    def chosen(paths):
        return [str(p) for p in paths if args.only is None or p.stem in args.only]

    cases = sorted(TPCAP.glob("Case*.csv"), key=lambda p: int(p.stem[4:])) if TPCAP.is_dir() \
        else []
    specs = make_specs(chosen(bundled_scenes()), [args.planner], ["geometric"], args.seeds,
                       args.time)
    specs += make_specs(chosen(cases), [args.planner], ["geometric", "ompl"],
                        args.tpcap_seeds, args.time)
    with tempfile.TemporaryDirectory() as tmp:
        records = run_sweep(specs, args.out or tmp, args.jobs)
    table: dict = {}
    for r in records:
        row = table.setdefault((scene_name(r), r["space"]),
                               {"runs": 0, "solved": 0, "lengths": [], "cusps": [],
                                "vertices": []})
        row["runs"] += 1
        if r.get("error"):
            print(f"{r['key']}: {r['error']}")
        if r.get("solved"):
            row["solved"] += 1
            row["lengths"].append(r["length"])
            row["cusps"].append(r["cusps"])
        if r.get("vertices") is not None:
            row["vertices"].append(r["vertices"])
    print(f"{args.planner}, {args.time:g} s per run")
    print(f"{'scene':<22} {'space':<10} {'solved':>8} {'median length':>14} {'median cusps':>13} "
          f"{'median vertices':>16}")
    out_rows = []
    for (name, space), row in table.items():
        med, cus, ver = (median(row[k]) for k in ("lengths", "cusps", "vertices"))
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
