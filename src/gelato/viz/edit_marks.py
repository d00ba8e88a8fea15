"""What the position edits of issue #21 add to a figure: a bound's plane, the footprint a path may not
pass over, the point where a stop cuts the path (:func:`draw_edit_marks`, called by
:func:`gelato.viz.plot_reshape`).

* **bound** — seen from above, a plane across the view (its normal along ``right`` / ``front``) is a
  dashed line at the limit; a plane across ``up`` is a translucent rectangle at the limit in 3-D over
  the data's box.
* **not_over** — the footprint (as the observer reads it, :class:`~gelato.engine.position_edits.
  Footprint`, widened by the margin) as a dashed outline seen from above.
* **stop** — the cut on the original, a marker in both views.

Extensions, patterns and rounded corners show in the result's path itself.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.engine import position_edits as pe
from gelato.scene import Scene
from gelato.viz.draw import PlotStyle, plane_basis

__all__ = ["draw_edit_marks"]

Array = NDArray[np.float64]

_BOUND_COLOR = "#7b3294"
_FOOTPRINT_COLOR = "#d7301f"
_STOP_COLOR = "#1a9850"


def _footprint_outline(fp: pe.Footprint, widen: float) -> Array:
    """``(K + 1, 3)`` the widened footprint's polygon (its support lines' intersections), closed, at the
    height of the solid's centre."""
    d, h = fp.dirs, fp.support + widen
    nxt = np.roll(np.arange(len(d)), -1)
    # the corner between support lines k and k + 1 (both horizontal): solve the 2 x 2 system in-plane
    e1 = d[0]
    e2 = np.cross(fp.up, e1)
    a = np.stack([np.column_stack([d @ e1, d @ e2]), np.column_stack([d[nxt] @ e1, d[nxt] @ e2])], axis=1)
    rhs = np.column_stack([h, h[nxt]]) - np.column_stack([d @ fp.centre, d[nxt] @ fp.centre])
    xy = np.linalg.solve(a, rhs[..., None])[..., 0]
    pts = fp.centre + xy[:, :1] * e1 + xy[:, 1:] * e2
    return np.vstack([pts, pts[:1]])


def draw_edit_marks(
    ax3d: Any, ax_top: Any, scene: Scene, records: list[Any], original: Array, bounds: Array, style: PlotStyle
) -> None:
    """Draw the bounds, footprints and stops of ``records`` (see the module) on a figure's 3-D view and
    its view from above; ``original`` ``(N, >= 3)``, ``bounds`` the data's box ``(2, 3)``."""
    ex, ey = plane_basis(scene)
    up = np.asarray(scene.axes.up, dtype=np.float64)
    lo, hi = bounds
    for rec in records:
        kind = getattr(rec, "type", None)
        if kind == "bound":
            for h in pe.bound_halfspaces(rec, scene.axes):
                _draw_plane(ax3d, ax_top, h, ex, ey, up, lo, hi)
        elif kind == "not_over" and rec.target in scene.names:
            fp = pe.footprint(scene.object(rec.target).primitive, up)
            if fp.everywhere or len(fp.dirs) < 3:
                continue
            ring = _footprint_outline(fp, 0.01)
            ax_top.plot(ring @ ex, ring @ ey, "--", color=_FOOTPRINT_COLOR, lw=1.0,
                        label=f"not over {rec.target!r}")  # fmt: skip
        elif kind == "stop" and rec.target in scene.names:
            within = pe.stop_within(rec, pe.EditDefaults(), original[:, :3], scene)
            cut = pe.stop_cut(original[:, :3], scene, rec.target, within)
            if cut is None:
                continue
            q = cut[2]
            ax3d.scatter([q[0]], [q[1]], [q[2]], color=_STOP_COLOR, marker="s", s=28, depthshade=False,
                         label=f"stop ({within:g} m from {rec.target!r})")  # fmt: skip
            ax_top.plot([q @ ex], [q @ ey], "s", color=_STOP_COLOR, ms=5)


def _draw_plane(
    ax3d: Any, ax_top: Any, h: pe.HalfSpace, ex: Array, ey: Array, up: Array, lo: Array, hi: Array
) -> None:
    n = h.normal
    if abs(float(n @ up)) > 0.99:  # a height limit: a rectangle at it over the box
        z = h.offset * float(n @ up)
        xs = np.array([lo[0], hi[0], hi[0], lo[0], lo[0]])
        ys = np.array([lo[1], lo[1], hi[1], hi[1], lo[1]])
        corners = np.column_stack([xs, ys, np.zeros(5)])
        corners = corners - np.outer(corners @ up, up) + z * up
        ax3d.plot(
            corners[:, 0], corners[:, 1], corners[:, 2], "--", color=_BOUND_COLOR, lw=1.0, label=h.words
        )
        return
    a, b = float(n @ ex), float(n @ ey)
    if abs(a) < 1e-9 and abs(b) < 1e-9:
        return
    ux, uy = float(lo @ ex), float(hi @ ex)
    vx, vy = float(lo @ ey), float(hi @ ey)
    if abs(b) >= abs(a):  # a line y = (c - a x) / b across the view
        xs = np.array(sorted((ux, uy)))
        ys = (h.offset - a * xs) / b
    else:
        ys = np.array(sorted((vx, vy)))
        xs = (h.offset - b * ys) / a
    ax_top.plot(xs, ys, "--", color=_BOUND_COLOR, lw=1.0, label=h.words)
