"""``rs-ompl bench planners`` and ``rs-ompl bench report``."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

DEFAULT_PLANNERS = ("rrtstar", "prmstar", "bitstar", "informedrrtstar")
TPCAP_DIR = Path(__file__).resolve().parents[2].parent / "shared" / "tpcap"


def default_scenes() -> list[Path]:
    """The bundled scenes and, when present, the TPCAP cases."""
    from ..cli import bundled_scenes

    cases = sorted(TPCAP_DIR.glob("Case*.csv"), key=lambda p: int(p.stem[4:])) \
        if TPCAP_DIR.is_dir() else []
    return bundled_scenes() + cases


def add_parser(sub) -> None:
    from ..ompl_plugin.planners import PLANNERS

    bench = sub.add_parser("bench", help="benchmark planners: ours vs OMPL's Reeds-Shepp space")
    bsub = bench.add_subparsers(dest="bench_command", required=True)
    p = bsub.add_parser("planners", help="run a sweep (resumable; one process per run)")
    p.add_argument("--scenes", nargs="*", help="scene files or bundled names (default: all "
                   "bundled scenes and ../shared/tpcap cases)")
    p.add_argument("--planners", nargs="*", default=list(DEFAULT_PLANNERS),
                   choices=sorted(PLANNERS))
    p.add_argument("--spaces", nargs="*", default=["geometric", "ompl"],
                   choices=["geometric", "ompl"])
    p.add_argument("--seeds", type=int, default=10)
    p.add_argument("--time", type=float, default=5.0, help="seconds per run")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="local processes")
    p.add_argument("--scheduler", help="Dask scheduler address, e.g. tcp://HOST:8786")
    p.add_argument("--out", default="bench-results", help="results folder")
    p.add_argument("--no-report", action="store_true")
    p.set_defaults(func=cmd_planners)
    r = bsub.add_parser("report", help="plots and a Markdown summary of a results folder")
    r.add_argument("results", metavar="RESULTS", help="results folder or results.json")
    r.add_argument("--speed", default="benchmarks/results/solver_speed.json",
                   help="solver_speed.py output to include")
    r.set_defaults(func=cmd_report)


def cmd_planners(args: argparse.Namespace) -> int:
    from ..cli import resolve_scene
    from .formats import write_all
    from .report import write_report
    from .sweep import make_specs, run_sweep

    if args.seeds < 1 or args.time <= 0:
        raise ValueError("--seeds must be >= 1 and --time positive")
    scenes = [resolve_scene(s) for s in args.scenes] if args.scenes else default_scenes()
    specs = make_specs([str(Path(s).resolve()) for s in scenes], args.planners, args.spaces,
                       args.seeds, args.time)
    print(f"{len(specs)} runs ({len(scenes)} scenes x {len(args.planners)} planners x "
          f"{len(args.spaces)} spaces x {args.seeds} seeds, {args.time:g} s each) -> {args.out}",
          file=sys.stderr)
    try:
        records = run_sweep(specs, args.out, args.jobs, args.scheduler)
    except KeyboardInterrupt:
        print("\ninterrupted: finished runs are kept; run the same command to resume",
              file=sys.stderr)
        return 130
    files = write_all(records, args.out)
    print("wrote " + ", ".join(str(p) for p in files.values()), file=sys.stderr)
    if not args.no_report:
        print(f"wrote {write_report(args.out)}", file=sys.stderr)
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    from .report import write_report

    if not Path(args.results).exists():
        raise ValueError(f"RESULTS: no such folder or file: {args.results}")
    print(f"wrote {write_report(args.results, speed_json=args.speed)}")
    return 0
