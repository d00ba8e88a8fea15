"""The figures: a reshaped trajectory in its scene, several agents' results, and the closest points.

Each function draws with matplotlib's Agg canvas (no display, no pyplot state), writes one image file
(PNG, or any format matplotlib knows from the suffix) and returns its path. Layout: a 3-D view of the
primitives as their real shapes with the original path in black and the result in red; on the right,
speed against arc length (original vs result) and the view from above.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from numpy.typing import ArrayLike, NDArray

from gelato.agents.verdict import Verdict
from gelato.constraints import parse_constraints
from gelato.engine.speed_edits import named_parts, part_label
from gelato.errors import InputError
from gelato.scene import Scene
from gelato.trajectory import validate_waypoints
from gelato.viz.draw import (
    AGENT_PALETTE,
    PlotStyle,
    closest_markers,
    data_bounds,
    draw_markers_3d,
    draw_objects_3d,
    draw_objects_top,
    draw_path_3d,
    equalize_3d,
    plane_basis,
)
from gelato.viz.edit_marks import draw_edit_marks

__all__ = ["plot_agents", "plot_closest", "plot_reshape"]

logger = logging.getLogger(__name__)

Array = NDArray[np.float64]

_SUPPORTS = ("above", "below")


def _target_path(path: str | os.PathLike[str]) -> Path:
    out = Path(path)
    if out.is_dir():
        raise InputError(
            f"cannot write the figure to {str(out)!r}: it is a folder; give a file name such as plot.png"
        )
    if not out.parent.exists():
        raise InputError(
            f"cannot write the figure to {str(out)!r}: the folder {str(out.parent)!r} does not exist"
        )
    return out


def _arc_length(positions: Array) -> Array:
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(positions, axis=0), axis=1))])


def _layout(style: PlotStyle) -> tuple[Figure, Any, Any, Any]:
    # fixed margins: matplotlib's constrained layout measures 3-D axes slowly (a third of the time)
    fig = Figure(figsize=style.figsize_in, dpi=style.dpi)
    FigureCanvasAgg(fig)
    grid = fig.add_gridspec(
        2,
        2,
        width_ratios=(1.55, 1.0),
        height_ratios=(1.0, 1.15),
        left=0.01,
        right=0.985,
        bottom=0.08,
        top=0.91,
        wspace=0.12,
        hspace=0.32,
    )
    # paths and markers are drawn over the translucent objects (matplotlib's depth sort of whole
    # collections would hide them behind a table they are above)
    ax3d = fig.add_subplot(grid[:, 0], projection="3d", computed_zorder=False)
    ax_speed = fig.add_subplot(grid[0, 1])
    ax_top = fig.add_subplot(grid[1, 1])
    return fig, ax3d, ax_speed, ax_top


def _finish_3d(ax: Any, bounds: Array, style: PlotStyle) -> None:
    equalize_3d(ax, bounds, style)
    ax.view_init(elev=style.elevation_deg, azim=style.azimuth_deg)
    ax.set_xlabel("x (m)", labelpad=6)
    ax.set_ylabel("y (m)", labelpad=6)
    ax.set_zlabel("z (m)", labelpad=4)
    ax.tick_params(labelsize=7)
    ax.legend(loc="upper right", fontsize=8, framealpha=0.85)


def _finish_top(ax: Any, scene: Scene) -> None:
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title("seen from above", fontsize=9)
    if scene.axes.is_default():
        ax.set_xlabel("x (m), right \u2192", fontsize=8)
        ax.set_ylabel("y (m), front \u2192", fontsize=8)
    else:  # the scene's own direction words span the view
        ax.set_xlabel("along 'right' (m) \u2192", fontsize=8)
        ax.set_ylabel("along 'front' (m) \u2192", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(True, lw=0.3, alpha=0.5)


def _draw_top_path(ax: Any, scene: Scene, positions: Array, color: str, lw: float, label: str | None) -> None:
    ex, ey = plane_basis(scene)
    ax.plot(positions @ ex, positions @ ey, color=color, lw=lw, label=label)
    ax.plot(positions[0] @ ex, positions[0] @ ey, "o", color=color, ms=4)
    ax.plot(positions[-1] @ ex, positions[-1] @ ey, "X", color=color, ms=5)


def _constraint_lines(constraints: list[Any], verdict: Verdict | None) -> list[str]:
    lines = []
    for i, c in enumerate(constraints):
        mark = ""
        if verdict is not None:
            mark = "[ok] " if verdict.constraint_passed(i) else "[FAILED] "
        lines.append(f"{i}: {mark}{c.describe()}")
    if verdict is not None and verdict.failed_sanity:
        lines.append("[FAILED] " + ", ".join(k.replace("_", " ") for k in verdict.failed_sanity))
    return lines


def _speed_zones(
    ax: Any, scene: Scene, constraints: list[Any], positions: Array, arc: Array, style: PlotStyle
) -> None:
    """Shade where the result is near the target of each targeted speed constraint."""
    for c in constraints:
        if getattr(c, "type", None) != "speed" or not c.target:
            continue
        reach = c.within if c.within is not None else style.closest_range_m
        d = scene.signed_distances(positions)[:, scene.index(c.target)]
        near = d <= reach
        if near.any():
            ax.fill_between(
                arc,
                0,
                1,
                where=near,
                transform=ax.get_xaxis_transform(),
                color="#ffbf00",
                alpha=0.18,
                lw=0,
                label=f"within {reach:g} m of {c.target!r}",
            )


def _edit_parts(ax: Any, scene: Scene, constraints: list[Any], positions: Array, arc: Array) -> None:
    """Shade the parts of the path the speed edits name (issue #21), read on the original."""
    colours = ("#3fa7d6", "#59cd90", "#ee6352", "#a06cd5")
    for k, (rec, part) in enumerate(named_parts(constraints, scene, positions)):
        if part.any():
            ax.fill_between(
                arc, 0, 1, where=part, transform=ax.get_xaxis_transform(), color=colours[k % len(colours)],
                alpha=0.15, lw=0, label=part_label(rec),
            )  # fmt: skip


def plot_reshape(
    original: ArrayLike,
    modified: ArrayLike,
    scene: Scene,
    constraints: Iterable[Any] | None = None,
    path: str | os.PathLike[str] = "reshape.png",
    title: str | None = None,
    closest_for: Iterable[str] | None = None,
    *,
    verdict: Verdict | None = None,
    style: PlotStyle | None = None,
) -> Path:
    """Draw a reshaping: scene, original (black) and result (red), speeds, and closest-point markers.

    Args:
        original: ``(N, 4)`` waypoints before (Trajectory or array), scene frame.
        modified: ``(N', 4)`` waypoints after.
        scene: the objects, drawn as their primitives.
        constraints: constraint records or dicts; their targets get closest-point markers and they are
            listed under the title.
        path: the image file to write (its folder must exist).
        title: the figure's title (default "gelato reshape").
        closest_for: object names whose closest points to the result are marked; by default the
            targets of the constraints other than above/below (an empty list marks none).
        verdict: when given, each listed constraint says whether it passed.
        style: sizes, colours and the marker range.

    Returns:
        The path written.
    """
    st = style or PlotStyle()
    out = _target_path(path)
    w0 = validate_waypoints(original, "original trajectory")
    w1 = validate_waypoints(modified, "modified trajectory")
    records: list[Any] = list(parse_constraints(constraints, scene.names)) if constraints is not None else []
    if closest_for is None:  # supports of above/below (a table) would only add a carpet of dots
        closest_for = [c.target for c in records if getattr(c, "target", None) and c.type not in _SUPPORTS]
    names = list(dict.fromkeys(closest_for))

    fig, ax3d, ax_speed, ax_top = _layout(st)
    bounds = data_bounds([w0, w1], scene)
    draw_objects_3d(ax3d, scene, bounds, st)
    draw_path_3d(ax3d, w0[:, :3], st.original_color, "original", lw=1.8)
    draw_path_3d(ax3d, w1[:, :3], st.result_color, "result", lw=2.2)
    markers = closest_markers(w1, scene, names, st.closest_range_m)
    draw_markers_3d(ax3d, markers, st)
    draw_edit_marks(ax3d, ax_top, scene, records, w0, bounds, st)  # bounds, footprints, stops (issue #21)
    _finish_3d(ax3d, bounds, st)

    s0, s1 = _arc_length(w0[:, :3]), _arc_length(w1[:, :3])
    _speed_zones(ax_speed, scene, records, w1[:, :3], s1, st)
    _edit_parts(ax_speed, scene, records, w0[:, :3], s0)
    ax_speed.plot(s0, w0[:, 3], color=st.original_color, lw=1.5, label="original")
    ax_speed.plot(s1, w1[:, 3], color=st.result_color, lw=1.8, label="result")
    ax_speed.set_xlabel("arc length (m)", fontsize=8)
    ax_speed.set_ylabel("speed (m/s)", fontsize=8)
    ax_speed.set_title("speed along the path", fontsize=9)
    top = max(float(w0[:, 3].max()), float(w1[:, 3].max()))
    ax_speed.set_ylim(0.0, 1.15 * top if top > 0 else 1.0)
    ax_speed.tick_params(labelsize=7)
    ax_speed.grid(True, lw=0.3, alpha=0.5)
    ax_speed.legend(fontsize=7, loc="lower right")

    draw_objects_top(ax_top, scene, bounds, st)
    _draw_top_path(ax_top, scene, w0[:, :3], st.original_color, 1.4, "original")
    _draw_top_path(ax_top, scene, w1[:, :3], st.result_color, 1.8, "result")
    ex, ey = plane_basis(scene)
    for m in markers:
        flat = np.stack(
            [
                np.column_stack([m.points @ ex, m.points @ ey]),
                np.column_stack([m.surface @ ex, m.surface @ ey]),
            ],
            axis=1,
        )
        ax_top.add_collection(LineCollection(list(flat), colors=st.marker_color, lw=0.4, alpha=0.5))
        ax_top.plot(m.surface @ ex, m.surface @ ey, ".", color=st.marker_color, ms=3)
    _finish_top(ax_top, scene)

    heading = title or "gelato reshape"
    if verdict is not None:
        heading += "  \u2014  " + ("all constraints satisfied" if verdict.success else "NOT all satisfied")
    fig.suptitle(heading, fontsize=12, fontweight="bold")
    lines = _constraint_lines(records, verdict)
    if lines:
        ax3d.text2D(
            0.01,
            0.99,
            "\n".join(lines),
            transform=ax3d.transAxes,
            fontsize=8,
            va="top",
            ha="left",
            bbox={"boxstyle": "round,pad=0.3", "facecolor": "white", "alpha": 0.8, "edgecolor": "#cccccc"},
        )
    fig.savefig(out)
    logger.info("wrote %s", out)
    return out


def plot_agents(
    original: ArrayLike,
    results: Mapping[str, Any],
    scene: Scene,
    path: str | os.PathLike[str] = "agents.png",
    *,
    title: str | None = None,
    chosen: str | None = None,
    style: PlotStyle | None = None,
) -> Path:
    """Overlay several agents' results on the original (black), one colour per agent.

    Args:
        original: ``(N, 4)`` waypoints before.
        results: agent name -> its trajectory (an array, a Trajectory, or anything with a
            ``.trajectory``); drawn in this order.
        scene: the objects.
        path: the image file to write.
        title: the figure's title.
        chosen: the name of the selected agent, drawn thicker and marked in the legend.
        style: sizes and colours.

    Returns:
        The path written.
    """
    st = style or PlotStyle()
    out = _target_path(path)
    w0 = validate_waypoints(original, "original trajectory")
    trajs = {
        name: validate_waypoints(getattr(value, "trajectory", value), f"result of agent {name!r}")
        for name, value in results.items()
    }
    fig, ax3d, ax_speed, ax_top = _layout(st)
    bounds = data_bounds([w0, *trajs.values()], scene)
    draw_objects_3d(ax3d, scene, bounds, st)
    draw_path_3d(ax3d, w0[:, :3], st.original_color, "original", lw=1.8)
    ax_speed.plot(_arc_length(w0[:, :3]), w0[:, 3], color=st.original_color, lw=1.5, label="original")
    _draw_top_path(ax_top, scene, w0[:, :3], st.original_color, 1.4, None)
    draw_objects_top(ax_top, scene, bounds, st)
    colors = {name: AGENT_PALETTE[k % len(AGENT_PALETTE)] for k, name in enumerate(trajs)}
    order = [n for n in trajs if n != chosen] + [n for n in trajs if n == chosen]  # the chosen one on top
    for name in order:
        w, color = trajs[name], colors[name]
        lw = 2.8 if name == chosen else 1.6
        label = f"{name} (chosen)" if name == chosen else name
        draw_path_3d(ax3d, w[:, :3], color, label, lw=lw)
        ax_speed.plot(_arc_length(w[:, :3]), w[:, 3], color=color, lw=lw, label=label)
        _draw_top_path(ax_top, scene, w[:, :3], color, lw, None)
    _finish_3d(ax3d, bounds, st)
    ax_speed.set_xlabel("arc length (m)", fontsize=8)
    ax_speed.set_ylabel("speed (m/s)", fontsize=8)
    ax_speed.set_title("speed along the path", fontsize=9)
    ax_speed.set_ylim(bottom=0.0)
    ax_speed.tick_params(labelsize=7)
    ax_speed.grid(True, lw=0.3, alpha=0.5)
    ax_speed.legend(fontsize=7, loc="lower right")
    _finish_top(ax_top, scene)
    fig.suptitle(title or f"{len(trajs)} agents", fontsize=12, fontweight="bold")
    fig.savefig(out)
    logger.info("wrote %s", out)
    return out


def plot_closest(
    trajectory: ArrayLike,
    scene: Scene,
    names: Iterable[str] | None = None,
    path: str | os.PathLike[str] = "closest.png",
    *,
    title: str | None = None,
    style: PlotStyle | None = None,
) -> Path:
    """The paper's Fig. "closest": a path (black) and the closest surface points (red) of its waypoints.

    Waypoints farther than ``style.closest_range_m`` from an object get no marker. ``names`` defaults to
    every object of the scene.
    """
    st = style or PlotStyle()
    out = _target_path(path)
    w = validate_waypoints(trajectory)
    fig = Figure(figsize=(8.0, 6.5), dpi=st.dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d", computed_zorder=False)
    bounds = data_bounds([w], scene)
    draw_objects_3d(ax, scene, bounds, st)
    draw_path_3d(ax, w[:, :3], st.original_color, "trajectory", lw=1.8)
    markers = closest_markers(w, scene, scene.names if names is None else names, st.closest_range_m)
    draw_markers_3d(ax, markers, st)
    _finish_3d(ax, bounds, st)
    fig.suptitle(title or f"closest points within {st.closest_range_m:g} m", fontsize=11, fontweight="bold")
    fig.savefig(out)
    return out
