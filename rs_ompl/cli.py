"""The ``rs-ompl`` command line."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from . import shortest_path

SCENES_DIR = Path(__file__).resolve().parent.parent / "scenes"


def bundled_scenes() -> list[Path]:
    """The scene files shipped in the repository's ``scenes/`` folder."""
    return sorted(SCENES_DIR.glob("*.json"))


def resolve_scene(name: str) -> Path:
    """A scene file path from a path or the name of a bundled scene."""
    path = Path(name)
    if path.is_file():
        return path
    for candidate in bundled_scenes():
        if candidate.stem == name:
            return candidate
    raise ValueError(f"SCENE: no such file or bundled scene: {name!r} (see 'rs-ompl scenes')")


def _cmd_path(args: argparse.Namespace) -> int:
    start = (args.X0, args.Y0, args.YAW0)
    goal = (args.X1, args.Y1, args.YAW1)
    path, stats = shortest_path(start, goal, args.radius, explain=True)
    if args.json:
        out = path.to_dict()
        out["solve"] = {"case": stats.case, "paper_type": stats.paper_type,
                        "transform": stats.transform, "candidates": stats.candidates}
        print(json.dumps(out, indent=2))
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

        plot_path(path, args.plot)
        print(f"plot written to {args.plot}", file=sys.stderr)
    if args.switching:
        from .viz_paper import plot_switching

        plot_switching(path, args.switching)
        print(f"switching plane written to {args.switching}", file=sys.stderr)
    return 0


def _cmd_map(args: argparse.Namespace) -> int:
    from .viz_paper import plot_synthesis

    if not (math.isfinite(args.extent) and args.extent > 0.0):
        raise ValueError(f"--extent must be finite and positive, got {args.extent!r}")
    if not 2 <= args.grid <= 4000:
        raise ValueError(f"--grid must be between 2 and 4000, got {args.grid}")
    if not math.isfinite(args.theta):
        raise ValueError(f"--theta must be finite, got {args.theta!r}")
    plot_synthesis(args.theta, args.plot, args.radius, args.extent, args.grid)
    print(f"synthesis written to {args.plot}", file=sys.stderr)
    return 0


def _cmd_scenes(args: argparse.Namespace) -> int:
    from .world.scene import load_scene

    for path in bundled_scenes():
        scene = load_scene(path)
        print(f"{path.stem:<22} {scene.description}")
    return 0


def _cmd_plan(args: argparse.Namespace) -> int:
    from .planning import plan
    from .world.scene import load_any

    scene = load_any(resolve_scene(args.scene), max_steer=args.max_steer)
    print(f"planning {scene.name} with {args.planner} on the {args.space} space for "
          f"{args.time} s ...", file=sys.stderr, flush=True)
    result = plan(scene, args.planner, args.time, args.space, args.seed, not args.no_simplify,
                  args.resolution, grow_from=args.grow_from, tight_end=not args.no_tight_end)
    print(f"scene:    {scene.name}")
    print(f"solved:   {result.solved} ({result.reason})")
    if result.solved:
        print(f"length:   {result.length:.3f} m")
        print(f"cusps:    {result.cusps}")
        print(f"states:   {len(result.states)}")
    print(f"time:     {result.planning_time:.2f} s")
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
    if args.json:
        Path(args.json).write_text(result.to_json(args.step))
        print(f"wrote {args.json}", file=sys.stderr)
    if args.plot:
        from .viz import plot_plan

        plot_plan(scene, result, args.plot, show_tree=args.show_tree)
        print(f"wrote {args.plot}", file=sys.stderr)
    if args.gif:
        if result.solved:
            from .viz import animate_plan

            animate_plan(scene, result, args.gif)
            print(f"wrote {args.gif}", file=sys.stderr)
        else:
            print("no GIF: the problem was not solved", file=sys.stderr)
    return 0 if result.solved else 1


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="rs-ompl", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("path", help="shortest Reeds-Shepp path between two poses")
    for name in ("X0", "Y0", "YAW0", "X1", "Y1", "YAW1"):
        p.add_argument(name, type=float, help="metres" if "YAW" not in name else "radians")
    p.add_argument("--radius", type=float, default=1.0, help="turning radius in metres")
    p.add_argument("--json", action="store_true", help="print the path as JSON")
    p.add_argument("--plot", metavar="FILE.png", help="draw the path (needs matplotlib)")
    p.add_argument("--switching", metavar="FILE.png",
                   help="draw the path and its switching vector (the paper's Fig. 6)")
    p.set_defaults(func=_cmd_path)

    m = sub.add_parser("map", help="draw the optimal word over a grid of goals (one heading)")
    m.add_argument("--theta", type=float, required=True, help="goal heading, radians")
    m.add_argument("--radius", type=float, default=1.0, help="turning radius in metres")
    m.add_argument("--extent", type=float, default=6.0, help="half-width of the square, m")
    m.add_argument("--grid", type=int, default=1000, help="goals per side (grid x grid)")
    m.add_argument("--plot", metavar="FILE.png", required=True)
    m.set_defaults(func=_cmd_map)

    from .ompl_plugin.planners import PLANNERS, RESOLUTION

    q = sub.add_parser("plan", help="plan a manoeuvre in a scene (JSON scene or TPCAP CSV)")
    q.add_argument("scene", metavar="SCENE", help="scene file, TPCAP .csv, or bundled name")
    q.add_argument("--planner", default="rrtstar", choices=sorted(PLANNERS))
    q.add_argument("--time", type=float, default=5.0, help="planning time limit in seconds")
    q.add_argument("--space", default="geometric", choices=("geometric", "ompl"))
    q.add_argument("--seed", type=int, default=None)
    q.add_argument("--resolution", type=float, default=RESOLUTION,
                   help="largest body motion between checked footprints, metres")
    q.add_argument("--max-steer", type=float, default=0.75,
                   help="TPCAP only: maximum steering angle in radians")
    q.add_argument("--no-simplify", action="store_true")
    q.add_argument("--grow-from", default="auto", choices=("auto", "start", "goal"),
                   help="the end the tree grows from (auto: the one with less clearance)")
    q.add_argument("--no-tight-end", action="store_true",
                   help="skip the tight-end stage (manoeuvres out of tight ends)")
    q.add_argument("--show-tree", action="store_true",
                   help="with --plot: draw the tight-end stage's manoeuvre trees")
    q.add_argument("--plot", metavar="OUT.png")
    q.add_argument("--gif", metavar="OUT.gif")
    q.add_argument("--json", metavar="OUT.json")
    q.add_argument("--step", type=float, default=0.1, help="pose spacing in --json, metres")
    q.set_defaults(func=_cmd_plan)

    s = sub.add_parser("scenes", help="list the bundled scenes")
    s.set_defaults(func=_cmd_scenes)

    from .bench.cli import add_parser as add_bench

    add_bench(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, TypeError, RuntimeError) as exc:
        print(f"rs-ompl: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("rs-ompl: interrupted", file=sys.stderr)
        return 130


def run() -> None:
    """Console-script entry point: exit with the status of :func:`main`."""
    sys.exit(main())


if __name__ == "__main__":  # pragma: no cover
    run()
