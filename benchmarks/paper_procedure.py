"""Section IV's procedure for beta = pi/2 (rs_ompl.rs.paper) against the fast kernel.

    python benchmarks/paper_procedure.py [--goals 1000000] [--seed 0] [--out verify-results]

Random Q1- goals (positions in [-8, 8]^2 before Table II, any heading); for those whose
optimum the kernel finds in the case beta = pi/2: how often the procedure (equation (12),
the controls of (5), Step 3's arcs, Step 4's sigma, feasibility) returns exactly one feasible
trajectory, and the largest length difference to the kernel. Writes OUT/paper_procedure.json.
"""

from __future__ import annotations

import argparse
import json
import math
import os

import numpy as np

import rs_ompl
from rs_ompl.rs.paper import beta_half_pi_paths
from rs_ompl.rs.symmetry import reduce_to_q1


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--goals", type=int, default=1_000_000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default="verify-results", help="output folder")
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    goals = np.column_stack([rng.uniform(-8, 8, (args.goals, 2)),
                             rng.uniform(-math.pi, math.pi, args.goals)])
    row = {"goals": args.goals, "beta_half_pi": 0, "one_feasible": 0, "none": 0, "several": 0,
           "max_length_difference": 0.0}
    for i, (x, y, th) in enumerate(goals):
        qx, qy, qth = reduce_to_q1(x, y, th)[:3]
        path, stats = rs_ompl.shortest_path((0, 0, 0), (qx, qy, qth), explain=True)
        if stats.case != "beta = pi/2":
            continue
        row["beta_half_pi"] += 1
        found = beta_half_pi_paths(qx, qy, qth)
        key = "none" if not found else ("one_feasible" if len(found) == 1 else "several")
        row[key] += 1
        for pieces in found:
            diff = abs(sum(p[2] for p in pieces) - path.length)
            row["max_length_difference"] = max(row["max_length_difference"], diff)
        if (i + 1) % 50000 == 0:
            print(f"\r{i + 1}/{args.goals}", end="", flush=True)
    print()
    print(json.dumps(row, indent=2))
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "paper_procedure.json"), "w") as fh:
        json.dump(row, fh, indent=2)


if __name__ == "__main__":
    main()
