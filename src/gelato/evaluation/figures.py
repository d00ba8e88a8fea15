"""The report's figures as PNG files (matplotlib's Agg canvas: no display needed).

* ``agent1`` — success of each agent with a single iteration and after refinement (paper Fig. "agent1");
* ``agent2`` — the best single agent and the multi-agent system over rounds 1..3 (Fig. "agent2");
* ``geo`` — geometry-aware vs point-based: success, penetration on ``closer``, speed-zone share (Fig. "geo");
* ``latte`` — LaTTe's MSE by change type for each method, with LaTTe's published number.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["bar_groups", "curves"]


def _figure(width: float = 6.4, height: float = 3.6) -> Any:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=120)
    FigureCanvasAgg(fig)
    return fig


def bar_groups(
    path: Path,
    groups: Sequence[str],
    series: Mapping[str, Sequence[float | None]],
    *,
    title: str,
    ylabel: str,
    ylim: tuple[float, float] | None = (0.0, 1.0),
    hline: tuple[float, str] | None = None,
    log: bool = False,
) -> Path:
    """Grouped bars: one group per entry of ``groups``, one bar per series (None draws nothing)."""
    fig = _figure(max(6.4, 1.1 * len(groups) + 2.5))
    ax = fig.add_subplot(1, 1, 1)
    n = max(1, len(series))
    width = 0.8 / n
    x = np.arange(len(groups))
    for k, (name, values) in enumerate(series.items()):
        heights = [np.nan if v is None else float(v) for v in values]
        bars = ax.bar(x + (k - (n - 1) / 2) * width, heights, width, label=name)
        for rect, h in zip(bars, heights, strict=True):
            if np.isfinite(h):
                percent = ylim == (0.0, 1.0)
                ax.annotate(
                    f"{h:.0%}" if percent else f"{h:.2g}",
                    (rect.get_x() + rect.get_width() / 2, h),
                    ha="center", va="bottom", fontsize=6, rotation=0 if percent and n < 4 else 90,
                )  # fmt: skip
    if hline is not None:
        ax.axhline(hline[0], color="black", linestyle="--", linewidth=1, label=hline[1])
    ax.set_xticks(x, groups, rotation=15 if len(groups) > 4 else 0, fontsize=8)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    if log:
        ax.set_yscale("log")
    elif ylim is not None:
        ax.set_ylim(ylim[0], ylim[1] * 1.08)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    return path


def curves(
    path: Path,
    x: Sequence[int],
    series: Mapping[str, Sequence[float | None]],
    *,
    title: str,
    xlabel: str = "refinement rounds allowed",
    ylabel: str = "success rate",
) -> Path:
    """Success against the number of rounds, one line per series."""
    fig = _figure()
    ax = fig.add_subplot(1, 1, 1)
    for name, values in series.items():
        ys = [np.nan if v is None else float(v) for v in values]
        ax.plot(x, ys, marker="o", label=name)
        for xi, yi in zip(x, ys, strict=True):
            if np.isfinite(yi):
                ax.annotate(
                    f"{yi:.1%}", (xi, yi), textcoords="offset points", xytext=(0, 5), ha="center", fontsize=7
                )
    ax.set_xticks(list(x))
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_ylim(0.0, 1.05)
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    return path
