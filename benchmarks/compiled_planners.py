"""The compiled RRT* beside OMPL's RRT* on our space and a C++ anchor, side by side; with
``--configs rs-prmstar prmstar``, the compiled PRM* beside OMPL's PRM* on our space; with
``--configs rs-rrtconnect rrtconnect``, the compiled RRT-Connect beside OMPL's.

    nice -n 10 python benchmarks/compiled_planners.py [--seeds 1 2 3 4 5] [--time 2]
        [--scenes NAME ...] [--tpcap DIR] [--iterations N] [--rs-source FILE]
        [--configs rs-rrtstar rrtstar cpp rs-prmstar prmstar rs-rrtconnect rrtconnect]
        [--parking-cost] [--out benchmarks/results/compiled_planners.json]

Per scene (the bundled ones, and TPCAP cases 1-12 from ``--tpcap``) and seed, one process per
run, configurations interleaved so that they share the machine's load:

* ``rs-rrtstar``: :func:`rs_ompl.planning.plan` with the compiled planner;
* ``rrtstar``: the same call with OMPL's RRT* on our space (``space="geometric"``);
* ``rs-prmstar`` and ``prmstar``: the compiled PRM* and OMPL's PRM* on our space; their iterations
  are roadmap iterations (OMPL's count its expansion steps too), their vertices the
  roadmap's milestones;
* ``rs-rrtconnect`` and ``rrtconnect``: the compiled RRT-Connect and OMPL's RRTConnect on our
  space; both stop at their first solution (its time is the run's), and OMPL's counts no
  iterations, so they are compared by time to the first solution, vertices per second and
  success;
* ``cpp``: ``benchmarks/cpp/rrtstar_anchor.cpp``, OMPL's RRT* with OMPL's
  ``ReedsSheppStateSpace`` (motions cut at the path step along their Reeds-Shepp length, as
  ours: see the source) and a separating-axis footprint test in C++, built here when
  ``g++`` and OMPL's headers (``libompl-dev``) are present, skipped with a message otherwise.
  OMPL's Reeds-Shepp code is compiled from ``--rs-source`` (``ReedsSheppStateSpace.cpp`` of the
  installed OMPL version) with ``-O2 -DNDEBUG`` when given; else the library's own build is
  used (Debian's is built with asserts) and the result says which.

All plan on the same problem: the planner's ends chosen as plan(grow_from="auto") does, the
world padded by half the default resolution, motions checked at the default path step, range
1.5 turning radii, goal bias 0.2, r-disc rewiring, the path-length objective (with
``--parking-cost``: plan()'s parking cost for all but the anchor, the shortest words priced
by it, recorded with the path's cost and cusps); no tight-end stage, no simplification, no
optimizer.
Each run first warms the compiled code (numba's cache) outside the timed part. Recorded:
iterations, vertices, time to the first solution, length at the end, success, and for
``--iterations N`` (equal iterations: ``max_iterations`` with a generous time limit) the same.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import json
import math
import multiprocessing
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
CONFIGS = ("rs-rrtstar", "rrtstar", "cpp", "rs-prmstar", "prmstar", "rs-rrtconnect",
           "rrtconnect")
DEFAULT_CONFIGS = ("rs-rrtstar", "rrtstar", "cpp")
# each compiled planner and the configurations its speed is compared with
PAIRS = {"rs-rrtstar": ("rrtstar", "cpp"), "rs-prmstar": ("prmstar",),
         "rs-rrtconnect": ("rrtconnect",)}
OMPL_HEADERS = Path("/usr/include/ompl-1.5")
EQUAL_ITERATIONS_TIME = 600.0


def scene_files(names, tpcap: str | None) -> list[str]:
    """The files of the bundled scenes ``names`` (all of them by default) and of TPCAP cases
    1-12 in the folder ``tpcap``, in case order (also used by benchmarks/compiled_limits.py)."""
    from rs_ompl.world.bundled import bundled_scenes, resolve_scene

    files = [str(resolve_scene(n)) for n in names] if names else \
        [str(p) for p in bundled_scenes()]
    if tpcap:
        cases = sorted(Path(tpcap).glob("Case*.csv"), key=lambda p: int(p.stem[4:]))
        files += [str(p) for p in cases if 1 <= int(p.stem[4:]) <= 12]
    return files


def _warm(scene) -> None:
    """Load the compiled code from numba's cache (outside the timed part, no OMPL RNG)."""
    from rs_ompl.compiled.core import RRTstarCore, RRTstarSettings
    from rs_ompl.compiled.footprint import obstacles
    from rs_ompl.planning import path_step
    from rs_ompl.rs.sampling import curve_samples
    from rs_ompl.world.collision import World

    world = World(scene, padding=0.05)
    r = scene.vehicle.turning_radius
    core = RRTstarCore(obstacles(*world.prefilter_arrays), scene.bounds, r,
                       path_step(scene.vehicle), RRTstarSettings(range=1.5 * r), 1,
                       world.collides)
    core.add_start(scene.start)
    core.set_goals([scene.goal])
    core.run(lambda: False, max_iterations=20)
    world.any_invalid(curve_samples(scene.start, scene.goal, r, 0.1))
    from rs_ompl.compiled.connect_core import warm_up as warm_connect
    from rs_ompl.compiled.prm_core import warm_up

    warm_up()
    warm_connect()


def _run_plan(scene_file: str, planner: str, seed: int, time_limit: float,
              iterations: int | None, parking_cost: bool = False) -> dict:
    from rs_ompl.planning import plan
    from rs_ompl.planning.problem import PARKING_COST
    from rs_ompl.world.scene import load_any

    scene = load_any(scene_file)
    _warm(scene)
    limit = EQUAL_ITERATIONS_TIME if iterations else time_limit
    t0 = time.perf_counter()
    # the path length by default (the parking cost makes OMPL's planners call a Python
    # objective per edge) and no optimizer: the planners alone
    result = plan(scene, planner, limit, "geometric", seed=seed, simplify=False,
                  tight_end=False, max_iterations=iterations, optimize=False,
                  cost=PARKING_COST if parking_cost else None)
    wall = time.perf_counter() - t0
    stats = result.stats
    return {"iterations": stats.get("iterations"), "vertices": stats.get("vertices"),
            "solved": result.solved, "length": result.length if result.solved else None,
            "first_solution_time": stats.get("first_solution_time"),
            "elapsed": result.planning_time, "wall": wall,
            "cost": result.quality.get("weighted_cost") if result.solved else None,
            "cusps": result.cusps if result.solved else None}


def _problem_file(scene_file: str, seed: int, time_limit: float, iterations: int | None,
                  path: Path) -> None:
    """The anchor's problem: the same ends, padded body, pieces, step and settings."""
    import numpy as np

    from rs_ompl.ompl_plugin.compat import to_ompl_yaw
    from rs_ompl.planning import path_step, tree_root
    from rs_ompl.world.collision import World
    from rs_ompl.world.scene import load_any

    scene = load_any(scene_file)
    world = World(scene, padding=0.05)
    ends = (scene.start, scene.goal) if tree_root(World(scene), scene) == "start" else \
        (scene.goal, scene.start)
    ends = [(x, y, to_ompl_yaw(yaw)) for x, y, yaw in ends]  # OMPL's SO(2) is [-pi, pi)
    body, bounds, verts, _, counts, _, _ = world.prefilter_arrays
    pieces = [verts[j, :counts[j]] for j in range(len(counts))]  # the meshes' faces too
    r = scene.vehicle.turning_radius
    lines = [f"bounds {' '.join(map(repr, map(float, bounds)))}", f"radius {r!r}",
             f"body {' '.join(map(repr, map(float, body)))}",
             f"step {path_step(scene.vehicle)!r}", f"range {1.5 * r!r}", "goal_bias 0.2",
             f"start {' '.join(map(repr, map(float, ends[0])))}",
             f"goal {' '.join(map(repr, map(float, ends[1])))}", f"seed {seed}",
             f"time {EQUAL_ITERATIONS_TIME if iterations else time_limit!r}",
             f"max_iterations {iterations or 0}", f"pieces {len(pieces)}"]
    lines += [f"{len(p)} " + " ".join(repr(float(v)) for v in np.asarray(p).ravel())
              for p in pieces]
    path.write_text("\n".join(lines) + "\n")


def build_anchor(rs_source: str | None, out_dir: Path) -> tuple[Path | None, str]:
    """The anchor's binary and how OMPL's Reeds-Shepp code was built, or None and why not."""
    compiler = shutil.which("g++")
    if compiler is None or not OMPL_HEADERS.is_dir():
        return None, "skipped: g++ or OMPL's headers (apt-get install g++ libompl-dev) missing"
    binary = out_dir / "rrtstar_anchor"
    sources = [str(HERE / "cpp" / "rrtstar_anchor.cpp")]
    build = "Reeds-Shepp code of the installed libompl (Debian: asserts on)"
    if rs_source:
        sources.append(rs_source)
        build = "OMPL's ReedsSheppStateSpace.cpp compiled here with -O2 -DNDEBUG"
    cmd = [compiler, "-O2", "-std=c++17", "-DNDEBUG", f"-I{OMPL_HEADERS}",
           "-I/usr/include/eigen3", *sources, "-lompl", "-o", str(binary)]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        return None, f"skipped: the anchor did not build: {done.stderr.strip()[:300]}"
    return binary, build


def _run_cpp(binary: str, scene_file: str, seed: int, time_limit: float,
             iterations: int | None) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        problem = Path(tmp) / "problem.txt"
        _problem_file(scene_file, seed, time_limit, iterations, problem)
        done = subprocess.run([binary, str(problem)], capture_output=True, text=True,
                              timeout=EQUAL_ITERATIONS_TIME + 60)
    if done.returncode != 0:
        return {"error": done.stderr.strip()[:300]}
    return json.loads(done.stdout.strip().splitlines()[-1])


def _one(spec: dict) -> dict:
    """One run in its own process."""
    if spec["config"] == "cpp":
        row = _run_cpp(spec["binary"], spec["scene_file"], spec["seed"], spec["time"],
                       spec["iterations"])
    else:
        row = _run_plan(spec["scene_file"], spec["config"], spec["seed"], spec["time"],
                        spec["iterations"], spec.get("parking_cost", False))
    elapsed = row.get("elapsed") or math.nan
    for key in ("iterations", "vertices"):
        if row.get(key) is not None and elapsed > 0:
            row[f"{key}_per_s"] = row[key] / elapsed
    return {k: v for k, v in spec.items() if k not in ("binary", "scene_file")} | row


def _median(values):
    values = sorted(v for v in values if v is not None and math.isfinite(v))
    if not values:
        return None
    n = len(values)
    return values[n // 2] if n % 2 else 0.5 * (values[n // 2 - 1] + values[n // 2])


def longer_p(ours: list, theirs: list) -> float | None:
    """One-sided Mann-Whitney U test (normal approximation, ties corrected, no continuity
    correction: within 0.02 of the exact test on 6 against 6 values): the p-value of
    "our lengths are stochastically longer than theirs" (small: ours longer); ``None`` with
    fewer than 5 values on a side."""
    ours = [v for v in ours if v is not None and math.isfinite(v)]
    theirs = [v for v in theirs if v is not None and math.isfinite(v)]
    n1, n2 = len(ours), len(theirs)
    if n1 < 5 or n2 < 5:
        return None
    pooled = sorted(ours + theirs)
    rank, ties, i = {}, 0.0, 0
    while i < len(pooled):
        j = i
        while j + 1 < len(pooled) and pooled[j + 1] == pooled[i]:
            j += 1
        rank[pooled[i]] = (i + j) / 2.0 + 1.0
        ties += (j - i + 1) ** 3 - (j - i + 1)
        i = j + 1
    u = sum(rank[v] for v in ours) - n1 * (n1 + 1) / 2.0
    n = n1 + n2
    sigma = math.sqrt(n1 * n2 / 12.0 * ((n + 1) - ties / (n * (n - 1))))
    if sigma == 0:
        return 0.5
    z = (u - n1 * n2 / 2.0) / sigma
    return 0.5 * math.erfc(z / math.sqrt(2.0))


def summary(rows: list[dict]) -> list[dict]:
    """Per scene and configuration: medians over seeds and the success count; the ratios of
    the compiled planner's iterations per second to the others'."""
    out = []
    for scene in dict.fromkeys(r["scene"] for r in rows):
        entry = {"scene": scene}
        for config in CONFIGS:
            mine = [r for r in rows if r["scene"] == scene and r["config"] == config
                    and "error" not in r]
            if not mine:
                continue
            entry[config] = {
                "runs": len(mine), "solved": sum(bool(r.get("solved")) for r in mine),
                **{f"median_{k}": _median([r.get(k) for r in mine])
                   for k in ("iterations_per_s", "vertices_per_s", "first_solution_time",
                             "length", "cost", "cusps", "iterations", "vertices")}}
        for mine, others in PAIRS.items():
            for key in ("iterations", "vertices"):
                base = entry.get(mine, {}).get(f"median_{key}_per_s")
                for other in others:
                    theirs = entry.get(other, {}).get(f"median_{key}_per_s")
                    if base and theirs:
                        tag = "" if mine == "rs-rrtstar" else f"{mine}_"
                        entry[f"{tag}{key}_ratio_vs_{other}"] = base / theirs
            for other in others:
                lengths = [[r.get("length") for r in rows if r["scene"] == scene
                            and r["config"] == c and "error" not in r] for c in (mine, other)]
                p = longer_p(*lengths)
                if p is not None:
                    entry[f"{mine}_longer_p_vs_{other}"] = p
            for other in others:  # how many times sooner the first solution came
                base = entry.get(mine, {}).get("median_first_solution_time")
                theirs = entry.get(other, {}).get("median_first_solution_time")
                if base and theirs:
                    entry[f"{mine}_first_solution_speedup_vs_{other}"] = theirs / base
        out.append(entry)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    ap.add_argument("--time", type=float, default=2.0, help="planning seconds per run")
    ap.add_argument("--scenes", nargs="*", default=[], help="bundled scene names (default all)")
    ap.add_argument("--tpcap", default=None, help="folder of TPCAP Case*.csv files")
    ap.add_argument("--iterations", type=int, default=None,
                    help="equal iterations: stop every run after this many")
    ap.add_argument("--configs", nargs="+", default=list(DEFAULT_CONFIGS), choices=CONFIGS)
    ap.add_argument("--rs-source", default=None,
                    help="OMPL's ReedsSheppStateSpace.cpp for the anchor (built -DNDEBUG)")
    ap.add_argument("--anchor", default=None, help="a built anchor binary (skips the build)")
    ap.add_argument("--parking-cost", action="store_true",
                    help="plan()'s parking cost instead of the length (not the anchor)")
    ap.add_argument("--out", default=str(HERE / "results" / "compiled_planners.json"))
    args = ap.parse_args()
    start_load = [round(v, 2) for v in os.getloadavg()]
    tmp = Path(tempfile.mkdtemp())
    binary, build = (None, "") if args.anchor or "cpp" not in args.configs else \
        build_anchor(args.rs_source, tmp)
    if args.anchor:
        binary, build = Path(args.anchor), "prebuilt: " + ("OMPL's ReedsSheppStateSpace.cpp "
                                                          "-O2 -DNDEBUG" if args.rs_source
                                                          else "as given")
    if "cpp" in args.configs and binary is None:
        print(f"C++ anchor {build}", file=sys.stderr)
    specs = [{"scene": Path(f).stem, "scene_file": f, "seed": seed, "config": c,
              "time": args.time, "iterations": args.iterations, "binary": str(binary),
              "parking_cost": args.parking_cost}
             for f in scene_files(args.scenes, args.tpcap) for seed in args.seeds
             for c in args.configs if c != "cpp" or binary is not None]
    rows = []
    context = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(1, mp_context=context,
                                                max_tasks_per_child=1) as pool:
        try:
            for i, row in enumerate(pool.map(_one, specs), 1):
                rows.append(row)
                print(f"\r{i}/{len(specs)} runs", end="", flush=True, file=sys.stderr)
        except KeyboardInterrupt:
            pool.shutdown(wait=False, cancel_futures=True)
            print("\ninterrupted: writing the finished runs", file=sys.stderr)
    print(file=sys.stderr)
    load = os.getloadavg()
    words = [Path(w).name if os.path.isabs(w) else w for w in sys.argv[1:]]  # no local paths
    out = {"command": " ".join(["benchmarks/compiled_planners.py", *words]),
           "load_average_at_start": start_load,
           "time_limit": args.time, "iterations": args.iterations,
           "parking_cost": args.parking_cost,
           "load_average": [round(v, 2) for v in load], "cpp_anchor": build,
           "summary": summary(rows), "runs": rows}
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(out, indent=1) + "\n")
    print(json.dumps(out["summary"], indent=1))


if __name__ == "__main__":
    main()
