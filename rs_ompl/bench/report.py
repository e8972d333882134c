"""Reports of a sweep: PNG plots and a Markdown summary, ours against OMPL's space."""

from __future__ import annotations

import json
import math
import statistics
import warnings
from collections import defaultdict
from pathlib import Path

import numpy as np

COLOURS = {"geometric": "tab:blue", "ompl": "tab:orange"}
LABELS = {"geometric": "rs_ompl (ours)", "ompl": "OMPL ReedsSheppStateSpace"}


def load_records(results) -> list[dict]:
    """Records from a sweep folder (its ``runs/``) or a ``results.json`` file."""
    results = Path(results)
    if results.is_dir():
        from .sweep import finished

        return list(finished(results).values())
    return json.loads(results.read_text())


def _median(values):
    values = [v for v in values if v is not None and math.isfinite(v)]
    return statistics.median(values) if values else math.nan


def cost_at(record: dict, t: float) -> float:
    """Best cost of a run at time ``t`` (s) from its anytime curve; inf before a solution."""
    best = math.inf
    for time_s, cost, _ in record.get("progress") or []:
        if time_s > t:
            break
        if cost is not None and math.isfinite(cost):
            best = cost
    return best


def summary_rows(records: list[dict], at=(1.0, 5.0)) -> list[dict]:
    groups = defaultdict(list)
    for r in records:
        groups[(r.get("scene_name", "?"), r["planner"], r["space"])].append(r)
    rows = []
    for (scene, planner, space), runs in sorted(groups.items()):
        row = {"scene": scene, "planner": planner, "space": space, "runs": len(runs),
               "solved": sum(1 for r in runs if r.get("solved")),
               "median_first_solution_s": _median([r.get("first_solution_time") for r in runs]),
               "median_length": _median([r.get("length") for r in runs if r.get("solved")]),
               "median_vertices": _median([r.get("vertices") for r in runs])}
        for t in at:
            costs = [cost_at(r, t) for r in runs]
            row[f"solved_at_{t:g}s"] = sum(1 for c in costs if math.isfinite(c))
            row[f"median_cost_at_{t:g}s"] = _median([c for c in costs if math.isfinite(c)])
        rows.append(row)
    return rows


def _fmt(v) -> str:
    if isinstance(v, float):
        return "-" if math.isnan(v) else f"{v:.2f}"
    return str(v)


def markdown(rows: list[dict]) -> str:
    if not rows:
        return "No runs.\n"
    keys = list(rows[0])
    out = ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    out += ["| " + " | ".join(_fmt(r[k]) for k in keys) + " |" for r in rows]
    return "\n".join(out) + "\n"


def _plt():
    from ..viz import _pyplot

    return _pyplot()


def plot_success(rows: list[dict], path) -> None:
    plt = _plt()
    labels = sorted({(r["scene"], r["planner"]) for r in rows})
    x = np.arange(len(labels))
    fig, ax = plt.subplots(figsize=(max(6, 0.6 * len(labels)), 4))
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
    plt.close(fig)


def plot_cost_curves(records: list[dict], path) -> None:
    plt = _plt()
    groups = defaultdict(list)
    for r in records:
        if r.get("progress"):
            groups[(r.get("scene_name", "?"), r["planner"])].append(r)
    keys = sorted(groups)
    if not keys:
        return
    cols = min(3, len(keys))
    rows_n = math.ceil(len(keys) / cols)
    fig, axes = plt.subplots(rows_n, cols, figsize=(5 * cols, 3.4 * rows_n), squeeze=False)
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
    plt.close(fig)


def plot_first_solution(records: list[dict], path) -> None:
    plt = _plt()
    keys = sorted({(r.get("scene_name", "?"), r["planner"]) for r in records})
    fig, ax = plt.subplots(figsize=(max(6, 0.7 * len(keys)), 4))
    for i, space in enumerate(("geometric", "ompl")):
        data = [[r["first_solution_time"] for r in records
                 if (r.get("scene_name", "?"), r["planner"]) == k and r["space"] == space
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
    plt.close(fig)


def plot_solver_speed(speed_json, path) -> bool:
    speed_json = Path(speed_json)
    if not speed_json.is_file():
        return False
    data = json.loads(speed_json.read_text())
    plt = _plt()
    names = list(data["seconds_per_query"])
    values = [data["seconds_per_query"][n] * 1e6 for n in names]
    fig, ax = plt.subplots(figsize=(8, 0.45 * len(names) + 1.2))
    ax.barh(range(len(names)), values, color=["tab:orange" if "ompl" in n else "tab:blue"
                                              for n in names])
    ax.set_yticks(range(len(names)), names, fontsize=7)
    ax.set_xscale("log")
    ax.set_xlabel("microseconds per query (log scale)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return True


def write_report(results, out=None, speed_json="benchmarks/results/solver_speed.json") -> Path:
    """PNGs and ``summary.md`` for a sweep; returns the Markdown file."""
    records = load_records(results)
    out = Path(out or (Path(results) if Path(results).is_dir() else Path(results).parent))
    out.mkdir(parents=True, exist_ok=True)
    rows = summary_rows(records)
    plot_success(rows, out / "success.png")
    plot_cost_curves(records, out / "cost_vs_time.png")
    plot_first_solution(records, out / "first_solution.png")
    has_speed = plot_solver_speed(speed_json, out / "solver_speed.png")
    text = ["# rs_ompl benchmark report", "",
            f"{len(records)} runs. Ours: `geometric`; OMPL's `ReedsSheppStateSpace`: `ompl`.", "",
            markdown(rows), "", "![success](success.png)", "",
            "![cost vs time](cost_vs_time.png)", "", "![first solution](first_solution.png)"]
    if has_speed:
        text += ["", "![solver speed](solver_speed.png)"]
    md = out / "summary.md"
    md.write_text("\n".join(text) + "\n")
    return md
