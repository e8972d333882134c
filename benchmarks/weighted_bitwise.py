"""This checkout's ``weighted_solve`` against another copy's, bit for bit (cost, word, gears,
five lengths), on random pairs, near-duplicates, far frames (1e4-1e6 m) and rounded ties, five
costs, start gears 0, +1, -1.

    python benchmarks/weighted_bitwise.py BASELINE_PACKAGE [PAIRS]

``BASELINE_PACKAGE``: another copy of ``rs_ompl/rs`` importable under that name (see
``benchmarks/weighted_speed.py``). Prints the rows compared and the differences. Not a test.
"""

import importlib
import math
import struct
import sys

import numpy as np

from rs_ompl.rs.weighted import weighted_solve as new

COSTS = [(1.0, 3.0), (1.0, 0.0), (2.0, 5.0), (5.0, 20.0), (1.0, 1.0)]


def bits(value):
    return struct.pack("d", value)


def main() -> None:
    old = importlib.import_module(sys.argv[1] + ".weighted").weighted_solve
    rng = np.random.default_rng(7)
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 30000
    sets = {}
    a = np.column_stack([rng.uniform(-10, 10, (n, 2)), rng.uniform(-math.pi, math.pi, n)])
    b = np.column_stack([rng.uniform(-10, 10, (n, 2)), rng.uniform(-math.pi, math.pi, n)])
    sets["random"] = (a, b)
    near = a + rng.normal(0, 1e-6, a.shape) * rng.choice([1, 1e-4, 1e2], (n, 1))
    sets["near-duplicates"] = (a, near)
    far = a + rng.uniform(1e4, 1e6, (n, 1)) * rng.choice([-1, 1], (n, 1)) * np.array([1, 1, 0])
    step = np.column_stack([rng.uniform(-3, 3, (n, 2)), rng.uniform(-math.pi, math.pi, n)])
    sets["far frames"] = (far, far + step)
    rnd = np.round(a, 2)
    sets["rounded ties"] = (rnd, np.round(b, 1))
    bad = total = 0
    for name, (s, g) in sets.items():
        for rev, cusp in COSTS:
            for gear in (0, 1, -1):
                for i in range(0, n, 3):
                    x = tuple(float(v) for v in s[i]) + tuple(float(v) for v in g[i])
                    p = new(*x, 1.0, rev, cusp, gear, True)
                    q = old(*x, 1.0, rev, cusp, gear, True)
                    total += 1
                    same = (bits(p[0]) == bits(q[0]) or (math.isnan(p[0]) and math.isnan(q[0]))) \
                        and p[1:4] == q[1:4] \
                        and all(bits(u) == bits(v) for u, v in zip(p[4], q[4], strict=True))
                    if not same:
                        bad += 1
                        if bad < 5:
                            print("differs:", name, rev, cusp, gear, x, p, q)
    print("rows", total, "differences", bad)


if __name__ == "__main__":
    main()
