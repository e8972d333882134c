"""The rs-ompl command line: exact Reeds-Shepp paths, planning in scenes, benchmarks.

Exit status: 0 solved, 1 not solved, 2 bad input (including an output that cannot be
written), 130, 143, 129 interrupted by SIGINT (Ctrl-C), SIGTERM, SIGHUP.
"""

from __future__ import annotations

import os
import sys

from . import interrupts
from .console import NamedStdout, drop_stdout, flush_and_exit

if os.path.basename(sys.argv[0] if sys.argv else "") in ("rs-ompl", "cli.py"):
    interrupts.install()  # started as the command: handle signals before any other import

import argparse  # noqa: E402
import math  # noqa: E402

from . import __version__  # noqa: E402
from .argtypes import (
    PLOT_SUFFIXES,
    HelpFormatter,
    add_cost_arguments,
    check_output_file,
    int_range,
    plan_cost,
    positive_float,
    protect_negative_numbers,
    seed,
    time_limit,
    write_output,
)
from .jsonsafe import dumps

__all__ = ["build_parser", "bundled_scenes", "main", "resolve_scene", "run"]


def bundled_scenes():
    """:func:`rs_ompl.world.bundled.bundled_scenes` (imported when called: the command line
    loads no heavy module before ``main`` handles Ctrl-C)."""
    from .world.bundled import bundled_scenes as scenes

    return scenes()


def resolve_scene(name: str):
    """:func:`rs_ompl.world.bundled.resolve_scene`, imported when called."""
    from .world.bundled import resolve_scene as resolve

    return resolve(name)
# Most poses `rs-ompl plan --json` writes (the path sampled every --step metres), and the
# finest --step (checked before planning: 10 km of path at 1 mm is MAX_JSON_POSES poses).
MAX_JSON_POSES = 10_000_000
MIN_STEP = 1e-3


def _cmd_path(args: argparse.Namespace) -> int:
    from . import shortest_path

    check_output_file("--plot", args.plot, PLOT_SUFFIXES)
    check_output_file("--switching", args.switching, PLOT_SUFFIXES)
    if args.plot or args.switching:
        from .viz import require_matplotlib

        require_matplotlib()
    start = (args.X0, args.Y0, args.YAW0)
    goal = (args.X1, args.Y1, args.YAW1)
    path, stats = shortest_path(start, goal, args.radius, explain=True)
    if args.json:
        out = path.to_dict()
        out["solve"] = {"case": stats.case, "paper_type": stats.paper_type,
                        "transform": stats.transform, "candidates": stats.candidates}
        print(dumps(out, indent=2))
    else:
        print(f"word:       {path.word}")
        print(f"paper word: {path.paper_word}")
        print("segments:   " + ", ".join(f"{s}{s.length:.6f}" for s in path.segments))
        print(f"length:     {path.length:.6f} m")
        print(f"cusps:      {path.cusps}")
        print(f"solved by:  case {stats.case}, type {stats.paper_type}, transform "
              f"{stats.transform}, {stats.candidates} candidate types")
    if args.plot:
        from .viz import plot_path

        write_output("--plot", args.plot, lambda f: plot_path(path, f), ".png")
        print(f"plot written to {args.plot}", file=sys.stderr)
    if args.switching:
        from .viz_paper import plot_switching

        write_output("--switching", args.switching, lambda f: plot_switching(path, f),
                     ".png")
        print(f"switching plane written to {args.switching}", file=sys.stderr)
    return 0


def _cmd_map(args: argparse.Namespace) -> int:
    from .viz_paper import plot_synthesis

    if not (math.isfinite(args.extent) and args.extent > 0.0):
        raise ValueError(f"--extent must be finite and positive, got {args.extent!r}")
    if not 2 <= args.grid <= 4000:
        raise ValueError(f"--grid must be between 2 and 4000, got {args.grid}")
    from .rs.domain import MAX_ABS_YAW

    if not (math.isfinite(args.theta) and abs(args.theta) <= MAX_ABS_YAW):
        raise ValueError(f"--theta must be finite and at most {MAX_ABS_YAW:g} rad in "
                         f"magnitude, got {args.theta!r}")
    check_output_file("--plot", args.plot, PLOT_SUFFIXES)
    write_output("--plot", args.plot,
                 lambda f: plot_synthesis(args.theta, f, args.radius, args.extent, args.grid),
                 ".png")
    print(f"synthesis written to {args.plot}", file=sys.stderr)
    return 0


def _cmd_scenes(args: argparse.Namespace) -> int:
    from .world.scene import load_scene

    for path in bundled_scenes():
        scene = load_scene(path)
        print(f"{path.stem:<22} {scene.description}")
    return 0


def _load_plan_scene(args: argparse.Namespace):
    from .world.scene import load_any

    path = resolve_scene(args.scene)
    is_tpcap = str(path).lower().endswith(".csv")
    if args.max_steer is not None and not is_tpcap:
        raise ValueError("--max-steer: applies to TPCAP cases only; a JSON scene sets "
                         "vehicle.turning_radius or vehicle.max_steer")
    return load_any(path, max_steer=0.75 if args.max_steer is None else args.max_steer)


def _write_plan_outputs(args: argparse.Namespace, scene, result) -> None:
    if args.json:
        if result.solved and result.length / args.step > MAX_JSON_POSES:
            raise ValueError(f"--step {args.step:g}: a {result.length:.3g} m path would need "
                             f"{result.length / args.step:.3g} poses (at most "
                             f"{MAX_JSON_POSES:.0e})")
        text = result.to_json(args.step)
        write_output("--json", args.json, lambda f: _write_text(f, text), ".json")
        print(f"wrote {args.json}", file=sys.stderr)
    if args.plot:
        from .viz import plot_plan

        write_output("--plot", args.plot,
                     lambda f: plot_plan(scene, result, f, show_tree=args.show_tree), ".png")
        print(f"wrote {args.plot}", file=sys.stderr)
    if args.gif:
        if result.solved:
            from .viz import animate_plan

            write_output("--gif", args.gif, lambda f: animate_plan(scene, result, f), ".gif")
            print(f"wrote {args.gif}", file=sys.stderr)
        else:
            print("no GIF: the problem was not solved", file=sys.stderr)


def _prepare(args: argparse.Namespace):
    """Load the scene and build its collision geometry (cached for plan()), and say how long
    that took on its own line: it is not part of the --time budget."""
    import time

    from .world.collision import scene_geometry

    t0 = time.perf_counter()
    scene = _load_plan_scene(args)
    loaded = time.perf_counter()
    geometry = scene_geometry(scene)
    print(f"prepared: {len(scene.obstacles)} obstacles ({geometry.triangles} triangles) in "
          f"{time.perf_counter() - t0:.2f} s (scene {loaded - t0:.2f} s, collision geometry "
          f"{geometry.seconds:.2f} s), before the --time budget", file=sys.stderr, flush=True)
    return scene


def _write_text(filename: str, text: str) -> None:
    with open(filename, "w") as fh:
        fh.write(text)


def _cmd_plan(args: argparse.Namespace) -> int:
    check_output_file("--json", args.json)
    check_output_file("--plot", args.plot, PLOT_SUFFIXES)
    check_output_file("--gif", args.gif, (".gif",))
    if args.step < MIN_STEP:
        raise ValueError(f"--step {args.step:g}: at least {MIN_STEP:g} m")
    if args.plot or args.gif:
        from .viz import require_matplotlib

        require_matplotlib()
    scene = _prepare(args)
    interrupts.check()
    from .warmup import warm_up

    warm_up()  # before the clock: compiling on a fresh install is not planning time
    interrupts.check()
    from .planning import plan
    from .planning.quality import quality_lines

    if args.planner is None:
        from .ompl_plugin.planners import default_planner

        args.planner = default_planner(args.space)
    print(f"planning {scene.name} with {args.planner} on the {args.space} space for "
          f"{args.time} s ...", file=sys.stderr, flush=True)
    result = plan(scene, args.planner, args.time, args.space, args.seed, not args.no_simplify,
                  args.resolution, grow_from=args.grow_from, tight_end=not args.no_tight_end,
                  max_iterations=args.max_iterations,
                  cost=plan_cost(args.reverse_penalty, args.cusp_penalty),
                  optimize=not args.no_optimize)
    print(f"scene:    {scene.name}")
    print(f"solved:   {result.solved} ({result.reason})")
    if result.solved:
        print(f"length:   {result.length:.3f} m")
        print(f"cusps:    {result.cusps}")
        for line in quality_lines(result.quality):
            print(line)
        print(f"states:   {len(result.states)}")
    print(f"time:     {result.planning_time:.2f} s")
    first = result.stats.get("first_solution_time")
    print("first:    " + ("no solution" if first is None else
                          f"{first:.2f} s to the first solution"))
    if "tight_end_poses" in result.stats:
        st = result.stats
        shot = st.get("tight_end_shot")
        print(f"stage:    {st['tight_end_poses']} tight-end poses, {st['tight_end_nodes']} "
              f"manoeuvre poses in {st['tight_end_time']:.2f} s; exact shot: "
              + (f"{shot:.2f} m" if shot is not None else "none"))
    else:
        print("stage:    not needed (the planner found a solution in its first "
              "share of the time)" if not args.no_tight_end else "stage:    off")
    print("stats:    " + ", ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"
                                   for k, v in result.stats.items()))
    _write_plan_outputs(args, scene, result)
    return 0 if result.solved else 1


def _add_path_parser(sub) -> None:
    p = sub.add_parser("path", help="shortest Reeds-Shepp path between two poses",
                       description="The shortest Reeds-Shepp path from (X0, Y0, YAW0) to "
                       "(X1, Y1, YAW1); negative numbers such as -1e-3 are values.",
                       formatter_class=HelpFormatter)
    for name in ("X0", "Y0", "YAW0", "X1", "Y1", "YAW1"):
        p.add_argument(name, type=float, help="radians" if "YAW" in name else "metres")
    p.add_argument("--radius", type=float, default=1.0, help="turning radius in metres")
    p.add_argument("--json", action="store_true", help="print the path as JSON")
    p.add_argument("--plot", metavar="FILE.png", help="draw the path (needs matplotlib)")
    p.add_argument("--switching", metavar="FILE.png",
                   help="draw the path and its switching vector (the paper's Fig. 6)")
    p.set_defaults(func=_cmd_path)


def _add_map_parser(sub) -> None:
    m = sub.add_parser("map", help="draw the optimal word over a grid of goals (one heading)",
                       description="The optimal synthesis: the optimal word for every goal of "
                       "a grid, one goal heading.", formatter_class=HelpFormatter)
    m.add_argument("--theta", type=float, required=True, help="goal heading, radians")
    m.add_argument("--radius", type=float, default=1.0, help="turning radius in metres")
    m.add_argument("--extent", type=float, default=6.0, help="half-width of the square, m")
    m.add_argument("--grid", type=int, default=1000, help="goals per side (grid x grid)")
    m.add_argument("--plot", metavar="FILE.png", required=True, help="the picture to write")
    m.set_defaults(func=_cmd_map)


def _add_plan_parser(sub) -> None:
    from .ompl_plugin.planners import PLANNERS, RESOLUTION

    q = sub.add_parser("plan", help="plan a manoeuvre in a scene (JSON scene or TPCAP CSV)",
                       description="Plan with an OMPL planner on our Reeds-Shepp space (or "
                       "OMPL's) among FCL-checked obstacles. Exit status 0 solved, 1 not "
                       "solved, 2 bad input, 130 interrupted.",
                       formatter_class=HelpFormatter)
    q.add_argument("scene", metavar="SCENE", help="scene file, TPCAP .csv, or bundled name")
    q.add_argument("--planner", default=None, choices=sorted(PLANNERS),
                   help="planner (default: rs-rrtstar, the compiled RRT*, on our space; "
                   "rrtstar on OMPL's)")
    q.add_argument("--time", type=time_limit, default=5.0,
                   help="planning time limit in seconds (at most one day)")
    q.add_argument("--max-iterations", type=int_range(1, 10**9), default=None,
                   help="also stop after this many iterations (RRT*, PRM* and kin): with a "
                   "seed, the result then does not depend on the machine's speed")
    q.add_argument("--space", default="geometric", choices=("geometric", "ompl"),
                   help="our Reeds-Shepp space (geometric) or OMPL's ReedsSheppStateSpace")
    q.add_argument("--seed", type=seed, default=None,
                   help="OMPL random seed, 1 to 2**64-1 (default: OMPL's own seed)")
    q.add_argument("--resolution", type=positive_float, default=RESOLUTION,
                   help="largest body motion between checked footprints, metres")
    q.add_argument("--max-steer", type=positive_float, default=None,
                   help="TPCAP cases only: maximum steering angle in radians (default 0.75)")
    q.add_argument("--no-simplify", action="store_true",
                   help="keep the planner's path as it is (no shortcutting)")
    q.add_argument("--grow-from", default="auto", choices=("auto", "start", "goal"),
                   help="the end the tree grows from (auto: the one with less clearance)")
    q.add_argument("--no-tight-end", action="store_true",
                   help="skip the tight-end stage (manoeuvres out of tight ends)")
    add_cost_arguments(q)
    q.add_argument("--no-optimize", action="store_true",
                   help="skip the gear-aware optimizer after planning")
    q.add_argument("--show-tree", action="store_true",
                   help="with --plot: draw the tight-end stage's manoeuvre trees")
    q.add_argument("--plot", metavar="OUT.png", help="draw the scene and the path")
    q.add_argument("--gif", metavar="OUT.gif", help="animate the car along the path")
    q.add_argument("--json", metavar="OUT.json", help="write the result as JSON")
    q.add_argument("--step", type=positive_float, default=0.1,
                   help="pose spacing in --json, metres")
    q.set_defaults(func=_cmd_plan)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="rs-ompl", description="Exact time-optimal Reeds-Shepp paths (Wang, Chen, "
        "Soueres) as an OMPL state space: paths, planning in scenes, benchmarks. Exit status: "
        "0 solved, 1 not solved, 2 bad input, 130 interrupted.")
    parser.add_argument("--version", action="version",
                        version=f"rs-ompl {__version__} (for ompl 1.7.0)")
    sub = parser.add_subparsers(dest="command", required=True)
    _add_path_parser(sub)
    _add_map_parser(sub)
    _add_plan_parser(sub)
    s = sub.add_parser("scenes", help="list the bundled scenes",
                       description="The bundled scenes: name and description.")
    s.set_defaults(func=_cmd_scenes)

    from .bench.cli import add_parser as add_bench

    add_bench(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line on ``argv`` (default ``sys.argv[1:]``); return the exit status
    (argparse's usage errors included: 2, after its message)."""
    parser = build_parser()
    try:
        args = parser.parse_args(protect_negative_numbers(sys.argv[1:] if argv is None
                                                          else argv))
    except SystemExit as exc:  # --help, --version (0) or a usage error (2)
        return exc.code if isinstance(exc.code, int) else 2
    try:
        return args.func(args)
    except (ValueError, TypeError, RuntimeError) as exc:
        print(f"rs-ompl: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # Ctrl-C, or Interrupted: SIGINT, SIGTERM, SIGHUP
        sys.stderr.flush()
        interrupts.announce()
        if interrupts.requested():  # a signal: end here, before the traceback is let go
            flush_and_exit(interrupts.exit_code())  # (freeing a planner's tree took 0.3-5 s)
        return interrupts.exit_code()


def run() -> None:
    """Console-script entry point: exit with the status of :func:`main`. Output closed early
    (``rs-ompl scenes | head``) ends quietly with status 141, as a shell tool's SIGPIPE; a
    standard output that is closed (``>&-``) or cannot take the output (``> /dev/full``) is a
    one-line error with status 2."""
    interrupts.install()  # (again: a script may call run() without the module check)
    if sys.stdout is None:  # fd 1 closed: files opened now would take it
        print("rs-ompl: error: standard output is closed", file=sys.stderr)
        sys.exit(2)
    sys.stdout = NamedStdout(sys.stdout)
    try:
        code = main()
        sys.stdout.flush()
    except BrokenPipeError:
        code = 141
        drop_stdout()  # what is still buffered would fail again at exit
    except OSError as exc:  # printing: stdout on a full disk or /dev/full
        print(f"rs-ompl: error: {exc.strerror or exc}", file=sys.stderr)
        code = 2
        drop_stdout()
    if interrupts.requested():  # workers ended, temporary files gone: skip the slow teardown
        flush_and_exit(code)   # of numba, FCL and OMPL (it took 0.3-0.9 s under load)
    sys.exit(code)


if __name__ == "__main__":  # pragma: no cover
    run()
