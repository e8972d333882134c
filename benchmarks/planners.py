"""Planner sweep, ours vs OMPL's ReedsSheppStateSpace: the same code as ``rs-ompl bench``.

    python benchmarks/planners.py planners [--scenes ...] [--planners ...] [--seeds 10]
        [--time 5] [--jobs 2] [--scheduler tcp://HOST:PORT] [--out bench-results]
    python benchmarks/planners.py report bench-results
"""

import sys

from rs_ompl.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", *sys.argv[1:]]))
