"""Check the geometric solver against the exhaustive 48-word reference on many random pairs.

    python benchmarks/verify_optimality.py [--pairs 1000000] [--seed 0] [--json out.json]

Prints the maximum absolute and relative length error, how many pairs disagree beyond
1e-9 * max(1, length), the maximum end-pose error of the solver's paths on a subsample, and
how often each optimal word (our steering notation) occurred.
"""

from __future__ import annotations

import argparse
import collections
import json
import math
import time

import numpy as np

import rs_ompl
from rs_ompl.rs import exhaustive


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=1_000_000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--chunk", type=int, default=100_000)
    ap.add_argument("--json", default="benchmarks/results/verify_optimality.json")
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    words = collections.Counter()
    max_abs = max_rel = 0.0
    bad = 0
    done = 0
    t0 = time.time()
    scales = (0.1, 1.0, 4.0, 20.0, 1000.0)
    while done < args.pairs:
        n = min(args.chunk, args.pairs - done)
        scale = scales[(done // args.chunk) % len(scales)]
        radius = float(rng.uniform(0.5, 3.0))
        goals = np.column_stack([rng.uniform(-scale, scale, (n, 2)) * radius,
                                 rng.uniform(-math.pi, math.pi, n)])
        starts = np.column_stack([rng.uniform(-scale, scale, (n, 2)) * radius,
                                  rng.uniform(-math.pi, math.pi, n)])
        ours = rs_ompl.distances(starts, goals, radius)
        c, s = np.cos(starts[:, 2]), np.sin(starts[:, 2])
        dx, dy = goals[:, 0] - starts[:, 0], goals[:, 1] - starts[:, 1]
        local = np.column_stack([(c * dx + s * dy) / radius, (-s * dx + c * dy) / radius,
                                 rs_ompl.rs.path.normalize_angles(goals[:, 2] - starts[:, 2])])
        ref, word, _ = exhaustive.solve_unit(local)
        ref = ref * radius
        err = np.abs(ours - ref)
        max_abs = max(max_abs, float(err.max()))
        max_rel = max(max_rel, float((err / np.maximum(1.0, ref)).max()))
        bad += int((err > 1e-9 * np.maximum(1.0, ref)).sum())
        words.update(exhaustive.WORD_NAMES[w] for w in word)
        done += n
        print(f"\r{done}/{args.pairs} pairs, {time.time() - t0:.0f} s, disagreements {bad}",
              end="", flush=True)
    print()
    # End-pose exactness of full paths on a subsample.
    sub = 20_000
    end_err = 0.0
    for s, g in zip(starts[:sub], goals[:sub], strict=True):
        p = rs_ompl.shortest_path(s, g, radius)
        x, y, h = p.end
        end_err = max(end_err, math.hypot(x - g[0], y - g[1]) / max(1.0, math.hypot(*g[:2])),
                      abs(math.remainder(h - g[2], 2 * math.pi)))
    print(f"pairs                 {done}")
    print(f"max |ours - ref|      {max_abs:.3e} m")
    print(f"max relative error    {max_rel:.3e}")
    print(f"disagreements >1e-9   {bad}")
    print(f"max end error ({sub}) {end_err:.3e}")
    print("optimal words (steering notation):")
    for w, k in words.most_common():
        print(f"  {w:<22} {k:>8}  {100.0 * k / done:6.2f} %")
    out = {"pairs": done, "seed": args.seed, "max_abs_error": max_abs,
           "max_rel_error": max_rel, "disagreements": bad, "max_end_error": end_err,
           "words": dict(words.most_common())}
    import os

    os.makedirs(os.path.dirname(args.json) or ".", exist_ok=True)
    with open(args.json, "w") as fh:
        json.dump(out, fh, indent=2)
    print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
