"""The ``rs-ompl`` command line."""

from __future__ import annotations

import argparse
import json
import sys

from . import shortest_path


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
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="rs-ompl", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("path", help="shortest Reeds-Shepp path between two poses")
    for name in ("X0", "Y0", "YAW0", "X1", "Y1", "YAW1"):
        p.add_argument(name, type=float, help="metres" if "YAW" not in name else "radians")
    p.add_argument("--radius", type=float, default=1.0, help="turning radius in metres")
    p.add_argument("--json", action="store_true", help="print the path as JSON")
    p.add_argument("--plot", metavar="FILE.png", help="draw the path (needs matplotlib)")
    p.set_defaults(func=_cmd_path)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, TypeError, RuntimeError) as exc:
        print(f"rs-ompl: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
