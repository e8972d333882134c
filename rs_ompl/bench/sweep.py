"""Sweeps: scenes x planners x spaces x seeds, one process per run, resumable, parallel.

Each finished run is written at once to ``OUT/runs/KEY.json``; a sweep started again over the
same ``OUT`` skips the runs already there, so an interrupted sweep loses nothing that finished.
Runs go to ``jobs`` local processes, or to a Dask distributed cluster given its scheduler
address (``tcp://HOST:PORT``), where every worker needs rs_ompl and the scene files at the
same paths.
"""

from __future__ import annotations

import itertools
import json
import sys
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path

from .runs import RunSpec, execute_in_subprocess


def make_specs(scenes, planners, spaces, seeds: int, time_limit: float,
               resolution: float = 0.1, tight_end: bool = True) -> list[RunSpec]:
    """The full product, seeds numbered 1..``seeds`` (the same seeds for every space)."""
    return [RunSpec(str(scene), planner, space, seed, float(time_limit), resolution, tight_end)
            for scene, planner, space, seed in itertools.product(
                scenes, planners, spaces, range(1, seeds + 1))]


def finished(out: Path) -> dict[str, dict]:
    """Records already written under ``out/runs``, by run key."""
    records = {}
    for f in sorted((Path(out) / "runs").glob("*.json")):
        try:
            rec = json.loads(f.read_text())
        except json.JSONDecodeError:
            continue  # a half-written file from a killed sweep: run it again
        records[rec["key"]] = rec
    return records


def _save(out: Path, record: dict) -> None:
    folder = Path(out) / "runs"
    folder.mkdir(parents=True, exist_ok=True)
    tmp = folder / f".{record['key']}.tmp"
    tmp.write_text(json.dumps(record))
    tmp.replace(folder / f"{record['key']}.json")  # atomic: never a half-written record


class Progress:
    """A one-line progress bar with the estimated time left, on stderr."""

    def __init__(self, total: int, stream=sys.stderr):
        self.total, self.done, self.t0, self.stream = total, 0, time.time(), stream

    def step(self, label: str) -> None:
        self.done += 1
        elapsed = time.time() - self.t0
        left = elapsed / self.done * (self.total - self.done)
        width = 30
        filled = int(width * self.done / max(self.total, 1))
        self.stream.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total}"
                          f"  {elapsed:5.0f} s, ~{left:4.0f} s left  {label[:40]:<40}")
        self.stream.flush()

    def close(self) -> None:
        self.stream.write("\n")


def run_sweep(specs: list[RunSpec], out, jobs: int = 1, scheduler: str | None = None,
              progress: bool = True) -> list[dict]:
    """Run every spec not yet finished under ``out``; return all records of ``specs``."""
    out = Path(out)
    done = finished(out)
    todo = [s for s in specs if s.key not in done]
    bar = Progress(len(todo)) if progress and todo else None

    def collect(completed) -> None:
        for fut in completed:
            record = fut.result()
            _save(out, record)
            done[record["key"]] = record
            if bar:
                bar.step(record["key"])

    try:
        if scheduler:
            from dask.distributed import Client
            from dask.distributed import as_completed as dask_completed

            with Client(scheduler) as client:
                collect(dask_completed(client.map(execute_in_subprocess, todo, pure=False)))
        else:
            with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
                collect(as_completed([pool.submit(execute_in_subprocess, s) for s in todo]))
    finally:
        if bar:
            bar.close()
    return [done[s.key] for s in specs if s.key in done]
