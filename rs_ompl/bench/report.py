"""Reports of a sweep: PNG plots and a Markdown summary, ours against OMPL's space."""

from __future__ import annotations

import json
import math
import warnings
from collections import defaultdict
from pathlib import Path

import numpy as np

from ..jsonsafe import json_safe
from ..viz import subplots
from .tables import (
    LENGTH_TOLERANCE,
    cost_at,
    family_rows,
    load_records,
    markdown,
    missed_targets,
    scene_name,
    summary_rows,
    target_rows,
)

COLOURS = {"geometric": "tab:blue", "ompl": "tab:orange"}
LABELS = {"geometric": "rs_ompl (ours)", "ompl": "OMPL ReedsSheppStateSpace"}


def plot_success(rows: list[dict], path) -> None:
    labels = sorted({(r["scene"], r["planner"]) for r in rows})
    x = np.arange(len(labels))
    fig, ax = subplots(figsize=(max(6, 0.6 * len(labels)), 4))
    for i, space in enumerate(("geometric", "ompl")):
        rate = [next((100.0 * r["solved"] / r["runs"] for r in rows
                      if (r["scene"], r["planner"], r["space"]) == (*lab, space)), 0.0)
                for lab in labels]
        ax.bar(x + (i - 0.5) * 0.4, rate, 0.4, color=COLOURS[space], label=LABELS[space])
    ax.set_xticks(x, [f"{s}\n{p}" for s, p in labels], rotation=60, ha="right", fontsize=7)
    ax.set_ylabel("solved [%]")
    ax.set_ylim(0, 105)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def plot_cost_curves(records: list[dict], path) -> None:
    groups = defaultdict(list)
    for r in records:
        if r.get("progress"):
            groups[(scene_name(r), r["planner"])].append(r)
    keys = sorted(groups)
    if not keys:
        return
    cols = min(3, len(keys))
    rows_n = math.ceil(len(keys) / cols)
    fig, axes = subplots(rows_n, cols, figsize=(5 * cols, 3.4 * rows_n), squeeze=False)
    for ax, key in zip(axes.flat, keys, strict=False):
        limit = max(r["time_limit"] for r in groups[key])
        ts = np.linspace(0, limit, 60)
        for space in ("geometric", "ompl"):
            runs = [r for r in groups[key] if r["space"] == space]
            if not runs:
                continue
            costs = np.array([[cost_at(r, t) for t in ts] for r in runs])
            if not np.isfinite(costs).any():
                continue
            with warnings.catch_warnings():  # columns before any solution are all NaN
                warnings.simplefilter("ignore", RuntimeWarning)
                q = np.nanpercentile(np.where(np.isfinite(costs), costs, np.nan), [25, 50, 75],
                                     axis=0)
            ax.plot(ts, q[1], color=COLOURS[space], label=LABELS[space])
            ax.fill_between(ts, q[0], q[2], color=COLOURS[space], alpha=0.2)
        ax.set_title(f"{key[0]} / {key[1]}", fontsize=9)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("best length [m]")
        if ax.lines:
            ax.legend(fontsize=7)
    for ax in list(axes.flat)[len(keys):]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def plot_first_solution(records: list[dict], path) -> None:
    keys = sorted({(scene_name(r), r["planner"]) for r in records})
    fig, ax = subplots(figsize=(max(6, 0.7 * len(keys)), 4))
    for i, space in enumerate(("geometric", "ompl")):
        data = [[r["first_solution_time"] for r in records
                 if (scene_name(r), r["planner"]) == k and r["space"] == space
                 and r.get("first_solution_time") is not None] for k in keys]
        pos = np.arange(len(keys)) + (i - 0.5) * 0.35
        parts = ax.boxplot([d if d else [math.nan] for d in data], positions=pos, widths=0.3,
                           patch_artist=True, manage_ticks=False)
        for box in parts["boxes"]:
            box.set_facecolor(COLOURS[space])
        ax.plot([], [], color=COLOURS[space], lw=6, label=LABELS[space])
    ax.set_xticks(np.arange(len(keys)), [f"{s}\n{p}" for s, p in keys], rotation=60,
                  ha="right", fontsize=7)
    ax.set_ylabel("time to first solution [s]")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def plot_solver_speed(data: dict, path) -> None:
    """Bars of ``benchmarks/solver_speed.py`` output (its JSON, loaded): time per query."""
    names = list(data["seconds_per_query"])
    values = [data["seconds_per_query"][n] * 1e6 for n in names]
    fig, ax = subplots(figsize=(8, 0.45 * len(names) + 1.2))
    ax.barh(range(len(names)), values, color=["tab:orange" if "ompl" in n else "tab:blue"
                                              for n in names])
    ax.set_yticks(range(len(names)), names, fontsize=7)
    ax.set_xscale("log")
    ax.set_xlabel("microseconds per query (log scale)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def solver_speed_markdown(data: dict) -> str:
    """A table of ``benchmarks/solver_speed.py`` output: time per query and ratio to OMPL's."""
    rows = [{"query": name, "us_per_query": sec * 1e6, "ratio_to_ompl": data["ratio_to_ompl"][name]}
            for name, sec in data["seconds_per_query"].items()]
    return (markdown(rows) + f"\nCandidate types solved per query: mean "
            f"{data['candidates_mean']:.2f}, max {data['candidates_max']} (of 48 words).\n")


def write_report(results, out=None, speed_json="benchmarks/results/solver_speed.json") -> Path:
    """PNGs, ``summary.md`` and ``summary.json`` for a sweep; returns the Markdown file."""
    records = load_records(results)
    out = Path(out or (Path(results) if Path(results).is_dir() else Path(results).parent))
    out.mkdir(parents=True, exist_ok=True)
    rows, families, targets = summary_rows(records), family_rows(records), target_rows(records)
    missed = missed_targets(targets)
    plot_success(rows, out / "success.png")
    plot_cost_curves(records, out / "cost_vs_time.png")
    plot_first_solution(records, out / "first_solution.png")
    speed_json = Path(speed_json)
    speed = json.loads(speed_json.read_text()) if speed_json.is_file() else None
    if speed is not None:
        plot_solver_speed(speed, out / "solver_speed.png")
    text = ["# rs_ompl benchmark report", "",
            f"{len(records)} runs. Ours: `geometric`; OMPL's `ReedsSheppStateSpace`: `ompl`.", "",
            "## Per scene family", "",
            "Success rates at 1 s and 5 s; `length_ratio` is the geometric mean over the "
            "family's scenes of our median best length over OMPL's at that time "
            "(below 1: ours shorter).", "", markdown(families),
            "## Targets", "",
            "Throughput: RRT* vertices per second ours / OMPL's (>= 1, bundled scenes); "
            f"quality: median final length ours / OMPL's (<= {1 + LENGTH_TOLERANCE:g}); "
            "success: solved runs ours >= OMPL's.", "", markdown(targets),
            ("Missed:\n\n" + "\n".join(f"* {m}" for m in missed) + "\n") if missed
            else "All targets met.\n",
            "## Per scene", "", markdown(rows), "![success](success.png)", "",
            "![cost vs time](cost_vs_time.png)", "", "![first solution](first_solution.png)"]
    if speed is not None:
        text += ["", "## Solver", "", solver_speed_markdown(speed),
                 "![solver speed](solver_speed.png)"]
    md = out / "summary.md"
    md.write_text("\n".join(text) + "\n")
    (out / "summary.json").write_text(json.dumps(json_safe(
        {"families": families, "targets": targets, "missed": missed, "scenes": rows}), indent=1))
    return md
