"""Pictures of Reeds-Shepp paths with matplotlib (the optional ``plot`` extra)."""

from __future__ import annotations

import math

import numpy as np

from .rs.path import Path

FORWARD_COLOUR = "tab:blue"
BACKWARD_COLOUR = "tab:red"


def _pyplot():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise RuntimeError(
            "plotting needs matplotlib: pip install 'rs_ompl[plot]'"
        ) from exc
    return plt


def draw_path(ax, path: Path, step: float | None = None, arrows: int = 12) -> None:
    """Draw ``path`` on a matplotlib axes: forward pieces blue, backward red, cusps marked."""
    step = step or max(path.length / 400.0, 1e-3 * path.turning_radius)
    s0 = 0.0
    pose = path.start
    from .rs.path import advance

    arrow_every = max(path.length / max(arrows, 1), 1e-9)
    for seg in path.segments:
        if seg.length <= 0.0:
            continue
        n = max(2, math.ceil(seg.length / step) + 1)
        s = np.linspace(0.0, seg.length, n)
        pts = np.array([advance(pose, seg, si, path.turning_radius) for si in s])
        colour = FORWARD_COLOUR if seg.gear > 0 else BACKWARD_COLOUR
        ax.plot(pts[:, 0], pts[:, 1], color=colour, lw=2)
        for sa in np.arange(math.ceil(s0 / arrow_every) * arrow_every, s0 + seg.length,
                            arrow_every):
            x, y, h = advance(pose, seg, sa - s0, path.turning_radius)
            d = seg.gear * 0.25 * path.turning_radius
            ax.annotate("", xy=(x + d * math.cos(h), y + d * math.sin(h)), xytext=(x, y),
                        arrowprops={"arrowstyle": "->", "color": colour})
        pose = advance(pose, seg, seg.length, path.turning_radius)
        s0 += seg.length
    # Cusps: where the gear changes between non-empty segments.
    pose = path.start
    last = None
    for seg in path.segments:
        if seg.length > 0.0:
            if last is not None and last != seg.gear:
                ax.plot(pose[0], pose[1], "kx", ms=10, mew=2)
            last = seg.gear
        pose = advance(pose, seg, seg.length, path.turning_radius)
    for (x, y, h), mark in ((path.start, "go"), (path.goal, "ms")):
        ax.plot(x, y, mark, ms=8)
        ax.annotate("", xy=(x + 0.6 * path.turning_radius * math.cos(h),
                            y + 0.6 * path.turning_radius * math.sin(h)),
                    xytext=(x, y), arrowprops={"arrowstyle": "-|>", "color": "k"})


def plot_path(path: Path, filename: str) -> None:
    """Write a PNG of ``path`` to ``filename``."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 6))
    draw_path(ax, path)
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    ax.set_title(f"{path.word}   length {path.length:.4f} m, {path.cusps} cusp(s)")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    from matplotlib.lines import Line2D

    ax.legend(handles=[Line2D([], [], color=FORWARD_COLOUR, lw=2, label="forward"),
                       Line2D([], [], color=BACKWARD_COLOUR, lw=2, label="backward"),
                       Line2D([], [], color="k", marker="x", ls="", label="cusp")],
              loc="best")
    fig.tight_layout()
    fig.savefig(filename, dpi=110)
    plt.close(fig)
