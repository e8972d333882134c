"""Parking-grade sweep (issue 15): cusps, success, length and time to first solution of RRT*
per scene and configuration, one process per run, iteration-bounded.

    python benchmarks/parking_grade.py --config parking --seeds 5 --max-iterations 3000 \
        [--tpcap DIR] [--scenes NAME ...] [--time 300] [--jobs 1] \
        [--pythonpath CHECKOUT --label today] --out benchmarks/results/parking_grade.jsonl
    python benchmarks/parking_grade.py --config parking --seeds 10 --max-iterations 0 --time 10 ...
    python benchmarks/parking_grade.py --summary benchmarks/results/parking_grade.json
    python benchmarks/parking_grade.py --bundle A.jsonl B.jsonl --note TEXT --out OUT.json
    python benchmarks/parking_grade.py --compare OUT.json [--reference CUSP_REFERENCE.json]

Configurations (``--config``, repeatable): ``today`` (``plan()`` with no new argument: run
it with ``--pythonpath`` on a checkout of the code before issue 15), ``length`` (``cost``
length only, the optimizer on), ``parking`` (the parking default cost), ``parking-noopt``
(the parking cost, no optimizer), ``ompl-penalty`` (OMPL's space with the parking cost in
its objective only). Each run is a fresh interpreter (OMPL seeds once per process) that
prints one JSON record; records are appended to ``--out`` (JSON lines) and runs already
there are skipped, so an interrupted sweep resumes. ``--summary`` prints the medians per
scene and configuration as Markdown.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import itertools
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

# plan() keyword arguments of each configuration (besides scene, planner, time, seed)
CONFIGS = {
    "today": {},
    "length": {"cost": "length"},
    "parking": {},
    "parking-noopt": {"optimize": False},
    "ompl-penalty": {"space": "ompl"},
}

WORKER = r"""
import json, math, sys
spec = json.loads(sys.argv[1])
from rs_ompl.planning import plan
kwargs = dict(spec["kwargs"])
if kwargs.get("cost") == "length":
    from rs_ompl import Cost
    kwargs["cost"] = Cost()
r = plan(spec["scene"], spec.get("planner", "rrtstar"), spec["time"], seed=spec["seed"],
         max_iterations=spec["max_iterations"], **kwargs)
segs = [s for e in r.segments for s in e if s.length > 0]
back = math.fsum(s.length for s in segs if s.gear < 0)
pieces, run = [], 0.0
for k, s in enumerate(segs):
    run += s.length
    if k == len(segs) - 1 or segs[k + 1].gear != s.gear:
        pieces.append(run)
        run = 0.0
print(json.dumps({"solved": r.solved, "length": r.length if r.solved else None,
                  "cusps": r.cusps if r.solved else None,
                  "backward": back if r.solved else None,
                  "gear_pieces": pieces if r.solved else None,
                  "planning_time": r.planning_time,
                  "first_solution_time": r.stats.get("first_solution_time"),
                  "iterations": r.stats.get("iterations"),
                  "optimizer": r.stats.get("optimizer"),
                  "reason": r.reason}))
"""


def scene_files(names: list[str] | None, tpcap: str | None) -> list[str]:
    """Bundled scene files (or ``names``: files or bundled names) and TPCAP cases of ``tpcap``."""
    from rs_ompl.world.bundled import bundled_scenes, resolve_scene

    files = [str(resolve_scene(n)) for n in names] if names else \
        [str(p) for p in bundled_scenes()]
    if tpcap:
        if not os.path.isdir(tpcap):
            raise SystemExit(f"--tpcap {tpcap}: not a folder")
        files += sorted((str(p) for p in Path(tpcap).glob("Case*.csv")),
                        key=lambda p: int(Path(p).stem[4:]))
    return files


def run_one(spec: dict, pythonpath: str | None) -> dict:
    env = dict(os.environ)
    if pythonpath:
        env["PYTHONPATH"] = pythonpath
    proc = subprocess.run(["nice", "-n", "10", sys.executable, "-c", WORKER, json.dumps(spec)],
                          capture_output=True, text=True, env=env, check=False,
                          cwd=pythonpath or HERE.parent)
    lines = proc.stdout.strip().splitlines()
    try:
        out = json.loads(lines[-1])
    except (IndexError, json.JSONDecodeError):
        tail = (proc.stderr.strip().splitlines() or [f"exit {proc.returncode}"])[-1]
        out = {"solved": False, "error": tail[:300]}
    return {"scene": Path(spec["scene"]).stem, "config": spec["label"],
            "planner": spec.get("planner", "rrtstar"), "seed": spec["seed"],
            "max_iterations": spec["max_iterations"], "time_limit": spec["time"], **out}


def sweep(args: argparse.Namespace) -> None:
    out = Path(args.out)
    done = set()
    if out.exists():
        for line in out.read_text().splitlines():
            rec = json.loads(line)
            done.add((rec["scene"], rec["config"], rec["seed"], rec["max_iterations"]))
    specs = []  # seed by seed, so that a sweep cut short has every scene at its first seeds
    for seed, scene in itertools.product(range(1, args.seeds + 1),
                                         scene_files(args.scenes, args.tpcap)):
        for config in args.config:
            label = args.label or config
            if (Path(scene).stem, label, seed, args.max_iterations or None) not in done:
                specs.append({"scene": scene, "label": label, "kwargs": CONFIGS[config],
                              "planner": args.planner, "seed": seed, "time": args.time,
                              "max_iterations": args.max_iterations or None})
    print(f"{len(specs)} runs to do -> {out}", file=sys.stderr)
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool, out.open("a") as f:
        for rec in pool.map(lambda s: run_one(s, args.pythonpath), specs):
            f.write(json.dumps(rec) + "\n")
            f.flush()
            print(rec["scene"], rec["config"], rec["seed"], rec.get("cusps"),
                  rec.get("length"), rec.get("error", ""), file=sys.stderr)


def read_records(path: str) -> list[dict]:
    """Records of a results file: JSON lines (a sweep's ``--out``) or the committed JSON
    (``{"runs": [...]}``, see :func:`bundle`)."""
    text = Path(path).read_text()
    if path.endswith(".json"):
        return json.loads(text)["runs"]
    return [json.loads(line) for line in text.splitlines() if line.strip()]


def bundle(paths: list[str], out: str, note: str) -> None:
    """Write the records of ``paths`` (JSON lines) as one committed JSON file."""
    runs = [rec for p in paths for rec in read_records(p)]
    Path(out).write_text(json.dumps({"note": note, "runs": runs}, indent=0) + "\n")


def _median(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None


def summary(path: str) -> str:
    """Markdown table: per scene and configuration, runs, solved, median cusps, length and
    time to the first solution."""
    rows: dict = {}
    for rec in read_records(path):
        rows.setdefault((rec["scene"], rec["config"]), []).append(rec)
    lines = ["| scene | config | solved | median cusps | median length (m) | "
             "median first solution (s) |", "|---|---|---|---|---|---|"]
    for (scene, config), recs in rows.items():
        ok = [r for r in recs if r.get("solved")]

        def fmt(v, spec=".1f"):
            return "-" if v is None else format(v, spec)
        lines.append(f"| {scene} | {config} | {len(ok)}/{len(recs)} | "
                     f"{fmt(_median([r['cusps'] for r in ok]), 'g')} | "
                     f"{fmt(_median([r['length'] for r in ok]), '.2f')} | "
                     f"{fmt(_median([r.get('first_solution_time') for r in ok]), '.2f')} |")
    return "\n".join(lines)


def _medians(recs: list[dict]) -> dict:
    ok = [r for r in recs if r.get("solved")]
    return {"runs": len(recs), "solved": len(ok),
            "cusps": _median([r["cusps"] for r in ok]),
            "length": _median([r["length"] for r in ok]),
            "first": _median([r.get("first_solution_time") for r in ok])}


def compare(path: str, reference: str, base: str = "today", new: str = "parking") -> str:
    """The issue's done-when table: per scene the cusp reference and each configuration's
    solved runs and medians, and the checks of ``new`` against the reference and ``base``
    (median cusps <= reference + 1, = reference, <= base; success >= base; median length
    <= 1.2 x base's)."""
    refs = {r["scene"]: r.get("cusps") for r in json.loads(Path(reference).read_text())["scenes"]}
    rows: dict = {}
    for rec in read_records(path):
        rows.setdefault(rec["scene"], {}).setdefault(rec["config"], []).append(rec)
    configs = sorted({c for by in rows.values() for c in by})
    head = " | ".join(f"{c}: solved, cusps, length (m), first (s)" for c in configs)
    lines = [f"| scene | cusp ref. | {head} | <= ref+1 | = ref | <= {base} | success | "
             "length ratio |", "|---" * (len(configs) + 7) + "|"]
    tally = {"<= ref+1": 0, "= ref": 0, "with ref": 0, "scenes": 0}
    for scene, by in rows.items():
        m = {c: _medians(by.get(c, [])) for c in configs}
        cells = []
        for c in configs:
            v = m[c]
            cells.append(f"{v['solved']}/{v['runs']}, {_fmt(v['cusps'], 'g')}, "
                         f"{_fmt(v['length'], '.2f')}, {_fmt(v['first'], '.2f')}")
        ref, a, b = refs.get(scene), m.get(new), m.get(base)
        checks = ["-"] * 5
        if a and a["cusps"] is not None:
            tally["scenes"] += 1
            if ref is not None:
                tally["with ref"] += 1
                tally["<= ref+1"] += a["cusps"] <= ref + 1
                tally["= ref"] += a["cusps"] == ref
                checks[0] = "yes" if a["cusps"] <= ref + 1 else "**no**"
                checks[1] = "yes" if a["cusps"] == ref else "no"
            if b and b["cusps"] is not None:
                checks[2] = "yes" if a["cusps"] <= b["cusps"] else "**no**"
                checks[4] = f"{a['length'] / b['length']:.2f}"
        if a and b and a["runs"] and b["runs"]:  # success rates
            checks[3] = "yes" if a["solved"] * b["runs"] >= b["solved"] * a["runs"] else "**no**"
        lines.append(f"| {scene} | {_fmt(ref, 'g')} | " + " | ".join(cells) + " | "
                     + " | ".join(checks) + " |")
    lines.append("")
    lines.append(f"{new}: median cusps <= reference + 1 on {tally['<= ref+1']} of "
                 f"{tally['with ref']} scenes with a reference, = reference on {tally['= ref']}"
                 f" ({tally['scenes']} scenes solved at least once).")
    return "\n".join(lines)


def _fmt(v, spec=".1f"):
    return "-" if v is None else format(v, spec)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", action="append", choices=sorted(CONFIGS))
    ap.add_argument("--planner", default="rrtstar",
                    help="planner name of plan() (default rrtstar; e.g. rs-rrtstar)")
    ap.add_argument("--label", help="name the records' configuration (e.g. today)")
    ap.add_argument("--pythonpath", help="run the workers on this checkout of rs_ompl")
    ap.add_argument("--scenes", nargs="*", help="scene files or bundled names")
    ap.add_argument("--tpcap", help="folder of TPCAP Case*.csv files")
    ap.add_argument("--seeds", type=int, default=5, help="seeds 1..N")
    ap.add_argument("--max-iterations", type=int, default=3000,
                    help="iteration bound; 0: none (the time limit stops the planner)")
    ap.add_argument("--time", type=float, default=300.0, help="time limit (s): generous, "
                    "so the iteration bound stops the planner")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", default="parking_grade.jsonl")
    ap.add_argument("--summary", metavar="FILE", help="print the summary of a results file")
    ap.add_argument("--bundle", nargs="+", metavar="JSONL", help="write these sweeps' records "
                    "as one JSON file to --out, with --note")
    ap.add_argument("--note", default="", help="with --bundle: what was run, on what machine")
    ap.add_argument("--compare", metavar="FILE", help="print the done-when table of a results "
                    "file against --reference")
    ap.add_argument("--reference", default=str(HERE / "results" / "cusp_reference.json"))
    args = ap.parse_args()
    if args.compare:
        print(compare(args.compare, args.reference))
        return
    if args.summary:
        print(summary(args.summary))
        return
    if args.bundle:
        bundle(args.bundle, args.out, args.note)
        return
    if not args.config:
        ap.error("give --config")
    sweep(args)


if __name__ == "__main__":
    main()
