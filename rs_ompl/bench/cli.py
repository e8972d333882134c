"""``rs-ompl bench planners`` and ``rs-ompl bench report``."""

from __future__ import annotations

import argparse
import fcntl
import os
import sqlite3
import sys
import tempfile
from pathlib import Path

from ..argtypes import HelpFormatter, add_cost_arguments, int_range, time_limit
from ..interrupts import announce, exit_code, set_message

DEFAULT_PLANNERS = ("rrtstar", "prmstar", "bitstar", "informedrrtstar")
DEFAULT_CUSP_REFERENCE = "benchmarks/results/cusp_reference.json"


DEFAULT_SPEED = "benchmarks/results/solver_speed.json"
# Most runs one sweep may hold (a typo such as --seeds 1000000 would otherwise build them all).
MAX_RUNS = 1_000_000


def add_parser(sub) -> None:
    from ..ompl_plugin.planners import PLANNERS, SPACES

    bench = sub.add_parser("bench", help="benchmark planners: ours vs OMPL's Reeds-Shepp space",
                           description="Benchmark planners with our Reeds-Shepp space against "
                           "OMPL's ReedsSheppStateSpace.")
    bsub = bench.add_subparsers(dest="bench_command", required=True)
    p = bsub.add_parser("planners", help="run a sweep (resumable; one process per run)",
                        description="Run every scene x planner x space x seed, one fresh "
                        "process per run; finished runs are kept in OUT/runs and an "
                        "interrupted sweep (Ctrl-C) resumes when run again.",
                        formatter_class=HelpFormatter)
    p.add_argument("--scenes", nargs="*", help="scene files or bundled names (default: all "
                   "bundled scenes, and the TPCAP cases of --tpcap)")
    p.add_argument("--tpcap", metavar="DIR", default=None,
                   help="a folder of TPCAP cases (Case1.csv ...) to run too")
    p.add_argument("--planners", nargs="*", default=list(DEFAULT_PLANNERS),
                   choices=sorted(PLANNERS), help="OMPL planners")
    p.add_argument("--spaces", nargs="*", default=list(SPACES), choices=list(SPACES),
                   help="configurations: ours; OMPL's space and curve with our batched check; "
                   "OMPL's space with OMPL's motion validator")
    p.add_argument("--seeds", type=int_range(1, 100_000), default=10,
                   help="runs per scene, planner and space (seeds 1..N)")
    p.add_argument("--time", type=time_limit, default=5.0,
                   help="seconds per run (at most one day)")
    add_cost_arguments(p)
    p.add_argument("--max-iterations", type=int_range(1, 10**9), default=None,
                   help="stop each run after this many planner iterations too (RRT* and kin; "
                   "with a generous --time the runs no longer depend on the machine's speed)")
    p.add_argument("--jobs", type=int_range(1, 1024), default=os.cpu_count() or 1,
                   help="local worker processes")
    p.add_argument("--scheduler", help="Dask scheduler address, e.g. tcp://HOST:8786 "
                   "(default: local processes)")
    p.add_argument("--out", default="bench-results", help="results folder")
    p.add_argument("--no-report", action="store_true", help="skip the plots and summary")
    p.set_defaults(func=cmd_planners)
    r = bsub.add_parser("report", help="plots and a Markdown summary of a results folder",
                        description="Plots, summary.md and summary.json of a sweep.",
                        formatter_class=HelpFormatter)
    r.add_argument("results", metavar="RESULTS", help="results folder or results.json")
    r.add_argument("--speed", help="solver_speed.py output to include (default: "
                   f"{DEFAULT_SPEED} when it exists)")
    r.add_argument("--cusp-reference", default=DEFAULT_CUSP_REFERENCE,
                   metavar="FILE", help="benchmarks/cusp_reference.py output for the "
                   "path-quality section")
    r.add_argument("--plot", action="store_true", help="also draw the best path of each "
                   "configuration, side by side, one PNG per scene (best_paths/)")
    r.add_argument("--tpcap", metavar="DIR", help="with --plot: the folder of the TPCAP "
                   "cases the sweep ran")
    r.set_defaults(func=cmd_report)


def check_out_folder(out: str) -> Path:
    """``--out`` as a folder that exists (created) and can be written, locked for this
    process (see :func:`lock_out_folder`); ValueError otherwise."""
    path = Path(out)
    if path.exists() and not path.is_dir():
        raise ValueError(f"--out {out}: exists and is not a folder")
    try:
        (path / "runs").mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=".write-test-", dir=path / "runs")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise ValueError(f"--out {out}: cannot write there: {exc.strerror or exc}") from None
    lock_out_folder(path)
    return path


_LOCKS: dict[str, int] = {}  # folder -> descriptor of its held lock file, until exit


def lock_out_folder(path: Path) -> None:
    """Hold an exclusive ``fcntl`` lock on ``path/.lock`` until this process ends (the
    system drops it on any exit, a kill included): a second sweep on the same folder is
    refused with a ValueError instead of running every run twice."""
    key = os.path.realpath(path)
    if key in _LOCKS:
        return
    lock = path / ".lock"
    try:
        fd = os.open(lock, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o644)
    except OSError as exc:
        raise ValueError(f"--out {path}: cannot make its lock file {lock}: "
                         f"{exc.strerror or exc}") from None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        holder = os.pread(fd, 32, 0).decode(errors="replace").strip()
        os.close(fd)
        raise ValueError(f"--out {path}: another sweep is writing there"
                         + (f" (process {holder})" if holder else "")
                         + "; wait for it or give another --out") from None
    os.ftruncate(fd, 0)
    os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
    _LOCKS[key] = fd


def check_scenes(scenes) -> None:
    """Load every scene once here, so that one that cannot load is a ValueError before any
    worker starts (not a sweep of errored runs)."""
    from ..world.scene import load_any

    for scene in scenes:
        load_any(scene)


def cmd_planners(args: argparse.Namespace) -> int:
    from ..world.bundled import bundled_scenes, resolve_scene, tpcap_cases
    from .sweep import make_specs, run_sweep

    if args.scenes is not None and not args.scenes:
        raise ValueError("--scenes: no scene given (leave the option out for all scenes)")
    scenes = [resolve_scene(s) for s in args.scenes] if args.scenes else bundled_scenes()
    if args.tpcap is not None:
        scenes += tpcap_cases(args.tpcap)
    runs = len(scenes) * len(args.planners) * len(args.spaces) * args.seeds
    if runs > MAX_RUNS:
        raise ValueError(f"--seeds {args.seeds}: {runs} runs in one sweep (at most {MAX_RUNS})")
    if not runs:
        raise ValueError("nothing to run: give at least one scene, planner and space")
    if not args.no_report:
        from ..viz import require_matplotlib

        try:
            require_matplotlib()
        except RuntimeError as exc:
            raise RuntimeError(f"{exc}, or run with --no-report") from None
    check_scenes(scenes)
    out = check_out_folder(args.out)
    specs = make_specs([str(Path(s).resolve()) for s in scenes], args.planners, args.spaces,
                       args.seeds, args.time, reverse_penalty=args.reverse_penalty,
                       cusp_penalty=args.cusp_penalty, max_iterations=args.max_iterations)
    dropped = runs - len(specs)
    print(f"{len(specs)} runs ({len(scenes)} scenes x {len(args.planners)} planners x "
          f"{len(args.spaces)} spaces x {args.seeds} seeds, {args.time:g} s each) -> {out}"
          + (f"; {dropped} duplicate runs (a scene given twice) dropped" if dropped else ""),
          file=sys.stderr)
    set_message("rs-ompl: interrupted: finished runs are kept; run the same command to "
                "resume")
    try:
        records = run_sweep(specs, out, args.jobs, args.scheduler)
    except KeyboardInterrupt:  # Ctrl-C, SIGTERM, SIGHUP: the workers are ended
        sys.stderr.write("\n")
        sys.stderr.flush()
        announce()
        return exit_code()
    except OSError as exc:
        raise ValueError(f"--out {out}: cannot write a run record: "
                         f"{exc.strerror or exc}") from None
    return _write_outputs(records, out, not args.no_report)


def _write_outputs(records: list[dict], out: Path, report: bool) -> int:
    from .formats import write_all
    from .report import write_report

    try:
        files = write_all(records, out)
        print("wrote " + ", ".join(str(p) for p in files.values()), file=sys.stderr)
        if report:
            print(f"wrote {write_report(out)}", file=sys.stderr)
    except (OSError, sqlite3.Error) as exc:
        raise ValueError(f"--out {out}: cannot write the results (the run records are "
                         f"kept): {getattr(exc, 'strerror', None) or exc}") from None
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    from .report import write_report

    if not Path(args.results).exists():
        raise ValueError(f"RESULTS: no such folder or file: {args.results}")
    if args.speed is not None and not Path(args.speed).is_file():
        raise ValueError(f"--speed {args.speed}: no such file")
    if args.cusp_reference != DEFAULT_CUSP_REFERENCE and not Path(args.cusp_reference).is_file():
        raise ValueError(f"--cusp-reference {args.cusp_reference}: no such file")
    try:
        md = write_report(args.results, speed_json=args.speed or DEFAULT_SPEED,
                          cusp_reference=args.cusp_reference, tpcap=args.tpcap,
                          plot_paths=args.plot)
        print(f"wrote {md}")
    except OSError as exc:
        raise ValueError(f"RESULTS {args.results}: cannot write the report: "
                         f"{exc.strerror or exc}") from None
    return 0
