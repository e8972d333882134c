"""One benchmark run: a spec, its execution in a fresh process, and the record it produces."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from dataclasses import asdict, dataclass

PROGRESS_INTERVAL = 0.1  # seconds between anytime-curve samples


@dataclass(frozen=True)
class RunSpec:
    """What to run: a scene file, planner, space, seed (>= 1) and time budget (seconds)."""

    scene: str
    planner: str
    space: str
    seed: int
    time_limit: float
    resolution: float = 0.1
    tight_end: bool = True  # plan(..., tight_end=): the tight-end stage on or off

    @property
    def scene_stem(self) -> str:
        """The scene file's name without folder and suffix."""
        return self.scene.replace("\\", "/").rsplit("/", 1)[-1].rsplit(".", 1)[0]

    @property
    def key(self) -> str:
        """A file-name-safe identity of the run (used to resume sweeps)."""
        return (f"{self.scene_stem}__{self.planner}__{self.space}"
                f"__t{self.time_limit:g}__s{self.seed}" + ("" if self.tight_end else "__nostage"))


def execute(spec: RunSpec) -> dict:
    """Run ``spec`` in this process and return its record (JSON-ready)."""
    import resource

    from ..planning import plan
    from ..world.scene import load_any

    scene = load_any(spec.scene)
    result = plan(scene, spec.planner, spec.time_limit, spec.space, spec.seed,
                  resolution=spec.resolution, progress_interval=PROGRESS_INTERVAL,
                  tight_end=spec.tight_end)
    stats = dict(result.stats)
    peak_kib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return {
        **asdict(spec), "key": spec.key, "scene_name": scene.name,
        "solved": result.solved, "exact": result.exact, "reason": result.reason,
        "length": result.length if result.solved else None, "cusps": result.cusps,
        "states": len(result.states), "time": result.planning_time,
        "first_solution_time": stats.pop("first_solution_time", None),
        "progress": stats.pop("progress", []),
        "peak_memory_mb": peak_kib / 1024.0,
        **{k: v for k, v in stats.items() if isinstance(v, (int, float))},
    }


def execute_in_subprocess(spec: RunSpec) -> dict:
    """Run ``spec`` in a fresh interpreter (OMPL seeds once per process) and return its record.

    A crash or error of the run becomes a record with ``error`` set, not an exception.
    """
    payload = json.dumps(asdict(spec))
    limit = max(60.0, 5 * spec.time_limit + 60.0)
    try:
        proc = subprocess.run([sys.executable, "-m", "rs_ompl.bench.worker", payload],
                              capture_output=True, text=True, timeout=limit)
    except subprocess.TimeoutExpired:  # a hung run is a result too, not the end of the sweep
        return {**asdict(spec), "key": spec.key, "scene_name": spec.scene_stem,
                "solved": False, "exact": False, "error": f"timed out after {limit:g} s",
                "length": None, "time": math.nan, "progress": []}
    lines = proc.stdout.strip().splitlines()
    if proc.returncode != 0 or not lines:
        tail = (proc.stderr.strip().splitlines() or [f"exit status {proc.returncode}"])[-1]
        return {**asdict(spec), "key": spec.key, "scene_name": spec.scene_stem,
                "solved": False, "exact": False, "error": tail, "length": None,
                "time": math.nan, "progress": []}
    return json.loads(lines[-1])
