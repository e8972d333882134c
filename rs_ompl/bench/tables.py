"""Summary tables of a sweep: per scene, per scene family, and the targets ours vs OMPL's.

A record is what :func:`rs_ompl.bench.runs.execute` returns (one run). Spaces are
``geometric`` (ours) and ``ompl`` (OMPL's ``ReedsSheppStateSpace``).
"""

from __future__ import annotations

import json
import math
import statistics
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

OURS, THEIRS = "geometric", "ompl"
LENGTH_TOLERANCE = 0.01  # quality target: our median length at most 1 % above OMPL's
BOOTSTRAP = 2000  # resamples for the interval of a ratio of medians (seeded: reproducible)


def load_records(results, warn=None) -> list[dict]:
    """Valid records from a sweep folder (its ``runs/``) or a ``results.json`` file; invalid
    ones are named through ``warn`` and skipped. ``ValueError`` naming RESULTS when there is
    nothing to read."""
    from .runs import record_problem
    from .sweep import finished

    warn = warn or _stderr
    results = Path(results)
    if results.is_dir():
        records = list(finished(results, set_aside=False, warn=warn).values())
    else:
        try:
            data = json.loads(results.read_text())
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise ValueError(f"RESULTS {results}: cannot read run records: {exc}") from None
        if not isinstance(data, list):
            raise ValueError(f"RESULTS {results}: not a list of run records but a "
                             f"{type(data).__name__}")
        records = []
        for i, rec in enumerate(data):
            problem = record_problem(rec)
            if problem:
                warn(f"{results}: record {i}: {problem}; skipped")
            else:
                records.append(rec)
    if not records:
        raise ValueError(f"RESULTS {results}: no valid run records")
    return label_scenes(records)


def _stderr(text: str) -> None:
    print(text, file=sys.stderr)


def label_scenes(records: list[dict]) -> list[dict]:
    """Records whose ``scene_name`` is unique per scene: when different scene files share a
    name, each name gets its scene id (file name and content hash) appended."""
    ids = defaultdict(set)
    for r in records:
        ids[scene_name(r)].add(r.get("scene_id") or r["scene"])
    return [{**r, "scene_name": f"{scene_name(r)} ({r.get('scene_id') or r['scene']})"}
            if len(ids[scene_name(r)]) > 1 else r for r in records]


def median(values) -> float:
    """Median of the finite values; NaN when there are none."""
    values = [v for v in values if v is not None and math.isfinite(v)]
    return statistics.median(values) if values else math.nan


def scene_name(record: dict) -> str:
    """The scene's name; records made before names were kept: the scene part of the key."""
    return record.get("scene_name") or record["key"].split("__")[0]


def scene_family(record: dict) -> str:
    """``tpcap`` for the competition's CSV cases, ``bundled`` for JSON scenes."""
    return "tpcap" if str(record["scene"]).lower().endswith(".csv") else "bundled"


def cost_at(record: dict, t: float) -> float:
    """Best cost of a run at time ``t`` (s) from its anytime curve; inf before a solution.

    At or after the run's time limit this is the cost the planner handed over at the end.
    NaN when unknown: a solved run with no first-solution time (PRM* in ompl 1.7.0 keeps its
    cost to itself until it returns) before its time limit.
    """
    if t >= record.get("time_limit", math.inf):
        t = math.inf
    elif record.get("solved") and record.get("first_solution_time") is None:
        return math.nan
    best = math.inf
    for time_s, cost, _ in record.get("progress") or []:
        if time_s > t:
            break
        if cost is not None and math.isfinite(cost):
            best = cost
    return best


def solved_count(costs) -> float:
    """How many of ``costs`` (from :func:`cost_at`) are solutions; NaN when any is unknown."""
    costs = list(costs)
    if any(math.isnan(c) for c in costs):
        return math.nan
    return sum(1 for c in costs if math.isfinite(c))


def vertices_per_second(record: dict) -> float:
    time_s, vertices = record.get("time"), record.get("vertices")
    if not vertices or not time_s or not math.isfinite(time_s) or time_s <= 0:
        return math.nan
    return vertices / time_s


def _group(records, key) -> dict:
    groups = defaultdict(list)
    for r in records:
        groups[key(r)].append(r)
    return dict(sorted(groups.items()))


def summary_rows(records: list[dict], at=(1.0, 5.0)) -> list[dict]:
    """One row per scene, planner and space."""
    rows = []
    for (scene, planner, space), runs in _group(
            records, lambda r: (scene_name(r), r["planner"], r["space"])).items():
        row = {"scene": scene, "planner": planner, "space": space, "runs": len(runs),
               "solved": sum(1 for r in runs if r.get("solved")),
               "median_first_solution_s": median([r.get("first_solution_time") for r in runs]),
               "median_length": median([r.get("length") for r in runs if r.get("solved")]),
               "median_vertices": median([r.get("vertices") for r in runs])}
        for t in at:
            costs = [cost_at(r, t) for r in runs]
            row[f"solved_at_{t:g}s"] = solved_count(costs)
            row[f"median_cost_at_{t:g}s"] = median(costs)
        rows.append(row)
    return rows


def _length_ratio(runs: list[dict], t: float) -> float:
    """Our median best cost at ``t`` over OMPL's, for runs of one scene and planner."""
    ours = median([cost_at(r, t) for r in runs if r["space"] == OURS])
    theirs = median([cost_at(r, t) for r in runs if r["space"] == THEIRS])
    return ours / theirs if math.isfinite(ours) and math.isfinite(theirs) else math.nan


def _geometric_mean(values) -> float:
    values = [v for v in values if math.isfinite(v) and v > 0]
    return math.exp(sum(map(math.log, values)) / len(values)) if values else math.nan


def family_rows(records: list[dict], at=(1.0, 5.0)) -> list[dict]:
    """One row per scene family and planner: success rates and medians, ours vs OMPL's.

    Lengths of different scenes do not pool, so the length column is the geometric mean over
    the family's scenes of (our median best length at t) / (OMPL's), over scenes both solved.
    """
    rows = []
    for (family, planner), runs in _group(
            records, lambda r: (scene_family(r), r["planner"])).items():
        by_scene = _group(runs, scene_name)
        row = {"family": family, "planner": planner, "scenes": len(by_scene)}
        for space, label in ((OURS, "ours"), (THEIRS, "ompl")):
            mine = [r for r in runs if r["space"] == space]
            for t in at:
                solved = solved_count(cost_at(r, t) for r in mine)
                row[f"{label}_solved_{t:g}s_%"] = 100.0 * solved / len(mine) if mine \
                    else math.nan
            row[f"{label}_median_first_s"] = median([r.get("first_solution_time")
                                                      for r in mine])
        for t in at:
            ratios = [_length_ratio(scene_runs, t) for scene_runs in by_scene.values()]
            row[f"length_ratio_{t:g}s"] = _geometric_mean(ratios)
            row[f"compared_{t:g}s"] = sum(1 for v in ratios if math.isfinite(v))
        rows.append(row)
    return rows


def median_ratio_interval(ours, theirs, level: float = 0.95, seed: int = 0):
    """Bootstrap interval of median(ours) / median(theirs): resample each side with
    replacement ``BOOTSTRAP`` times; NaNs when a side is empty."""
    ours, theirs = np.asarray(ours, float), np.asarray(theirs, float)
    if not len(ours) or not len(theirs):
        return math.nan, math.nan
    rng = np.random.default_rng(seed)
    a = np.median(rng.choice(ours, (BOOTSTRAP, len(ours))), axis=1)
    b = np.median(rng.choice(theirs, (BOOTSTRAP, len(theirs))), axis=1)
    low, high = np.quantile(a / b, [(1 - level) / 2, (1 + level) / 2])
    return float(low), float(high)


def target_rows(records: list[dict]) -> list[dict]:
    """The targets, per scene and planner, each with its ratio and whether it is met.

    * throughput (RRT*, bundled scenes): our vertices per second / OMPL's >= 1;
    * quality: our median final length / OMPL's <= 1.01 (both medians over solved runs), with
      a 95 % bootstrap interval of that ratio;
    * success: our solved runs >= OMPL's.
    """
    rows = []
    for (scene, planner), runs in _group(records, lambda r: (scene_name(r), r["planner"])).items():
        ours = [r for r in runs if r["space"] == OURS]
        theirs = [r for r in runs if r["space"] == THEIRS]
        if not ours or not theirs:
            continue
        vps = (median(map(vertices_per_second, ours)) / median(map(vertices_per_second, theirs))
               if planner == "rrtstar" and scene_family(runs[0]) == "bundled" else math.nan)
        our_lengths = [r["length"] for r in ours if r.get("solved")]
        their_lengths = [r["length"] for r in theirs if r.get("solved")]
        length = median(our_lengths) / median(their_lengths)
        low, high = median_ratio_interval(our_lengths, their_lengths)
        rows.append({
            "scene": scene, "planner": planner,
            "vertices_per_s_ratio": vps,
            "throughput_met": "-" if math.isnan(vps) else ("yes" if vps >= 1.0 else "no"),
            "length_ratio": length, "ratio_low_95": low, "ratio_high_95": high,
            "quality_met": "-" if math.isnan(length)
            else ("yes" if length <= 1.0 + LENGTH_TOLERANCE else "no"),
            "solved_ours": len(our_lengths), "solved_ompl": len(their_lengths),
            "success_met": "yes" if len(our_lengths) >= len(their_lengths) else "no",
        })
    return rows


def missed_targets(rows: list[dict]) -> list[str]:
    """One sentence per missed target, saying by how much."""
    out = []
    for r in rows:
        where = f"{r['scene']} / {r['planner']}"
        if r["throughput_met"] == "no":
            out.append(f"{where}: vertices per second {r['vertices_per_s_ratio']:.2f}x OMPL's "
                       f"({100 * (1 - r['vertices_per_s_ratio']):.0f} % short)")
        if r["quality_met"] == "no":
            ci = (f"95 % interval of the ratio {r['ratio_low_95']:.3f}-{r['ratio_high_95']:.3f}"
                  + (", includes 1" if r["ratio_low_95"] <= 1.0 else ""))
            out.append(f"{where}: median length {100 * (r['length_ratio'] - 1):.1f} % above "
                       f"OMPL's ({ci})")
        if r["success_met"] == "no":
            out.append(f"{where}: solved {r['solved_ours']} against OMPL's {r['solved_ompl']}")
    return out


def _fmt(v) -> str:
    if isinstance(v, float):
        return "-" if math.isnan(v) else f"{v:.2f}"
    return str(v)


def markdown(rows: list[dict]) -> str:
    """A GitHub Markdown table of ``rows`` (dicts with the same keys)."""
    if not rows:
        return "No runs.\n"
    keys = list(rows[0])
    out = ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    out += ["| " + " | ".join(_fmt(r[k]) for k in keys) + " |" for r in rows]
    return "\n".join(out) + "\n"
