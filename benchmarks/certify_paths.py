"""Certify many random optimal paths (maximum principle, ``rs_ompl.certify``).

    python benchmarks/certify_paths.py [--paths 100000] [--seed 0] [--out verify-results]

Random pairs (positions within 0.5 to 30 turning radii, any headings, radius 0.5-3); prints
and writes ``OUT/certify.json``: how many certificates hold, the largest violation of each
condition, and how many took each case.
"""

from __future__ import annotations

import argparse
import collections
import json
import math
import os
import time

import numpy as np

import rs_ompl


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--paths", type=int, default=100_000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default="verify-results", help="output folder (certify.json)")
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    worst = collections.defaultdict(float)
    cases = collections.Counter()
    held = 0
    t0 = time.time()
    for i in range(args.paths):
        radius = float(rng.uniform(0.5, 3.0))
        scale = radius * float(rng.choice([0.5, 2.0, 6.0, 30.0]))
        a = (*rng.uniform(-scale, scale, 2), rng.uniform(-math.pi, math.pi))
        b = (*rng.uniform(-scale, scale, 2), rng.uniform(-math.pi, math.pi))
        cert = rs_ompl.certify(rs_ompl.shortest_path(a, b, radius))
        held += cert.holds
        cases[cert.case] += 1
        for name in ("u_violation", "v_violation", "h_violation"):
            worst[name] = max(worst[name], getattr(cert, name))
        if (i + 1) % 5000 == 0:
            print(f"\r{i + 1}/{args.paths} paths, {held} hold, {time.time() - t0:.0f} s",
                  end="", flush=True)
    print()
    out = {"paths": args.paths, "seed": args.seed, "hold": held, "cases": dict(cases),
           **{f"max_{k}": v for k, v in worst.items()}}
    print(json.dumps(out, indent=2))
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "certify.json"), "w") as fh:
        json.dump(out, fh, indent=2)


if __name__ == "__main__":
    main()
