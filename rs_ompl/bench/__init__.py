"""Benchmark suite: planner sweeps ours vs OMPL's ReedsSheppStateSpace, logs, database, reports."""
