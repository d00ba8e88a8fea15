"""Drawing pieces shared by the figures: primitives as their real shapes, paths, closest-point markers.

Everything draws onto a matplotlib ``Axes`` it is given (3-D or the 2-D view from above) and never
creates windows; :mod:`gelato.viz.figures` lays the pieces out and writes the file.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from matplotlib.colors import is_color_like, to_rgba
from matplotlib.ticker import MaxNLocator
from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import ConvexHull, QhullError

from gelato.geometry.mesh import tessellate
from gelato.geometry.primitives import Plane, Primitive
from gelato.scene import Scene, SceneObject
from gelato.trajectory import validate_waypoints

__all__ = ["ClosestMarkers", "PlotStyle", "closest_markers", "data_bounds", "object_color"]

Array = NDArray[np.float64]

#: colours for objects without a recognisable ``color`` attribute (muted, none black or red).
_OBJECT_PALETTE = ("#a89580", "#4c72b0", "#55a868", "#8172b2", "#ccb974", "#64b5cd", "#da8bc3", "#8c8c8c")
#: colours of the agents in :func:`gelato.viz.plot_agents` (black is the original).
AGENT_PALETTE = ("#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22")


@dataclass(frozen=True)
class PlotStyle:
    """How the figures look.

    Attributes:
        figsize_in: figure width and height, inches.
        dpi: dots per inch of the written image.
        object_alpha: opacity of the primitives' faces (translucent, so paths behind them show).
        mesh_segments: segments around curved primitives.
        closest_range_m: waypoints within this distance of a constrained object's surface get a marker
            on the surface (the paper's Fig. "closest": farther waypoints get none).
        original_color: colour of the original path.
        result_color: colour of the reshaped path.
        marker_color: colour of the closest-point markers.
        elevation_deg: camera elevation of the 3-D view.
        azimuth_deg: camera azimuth of the 3-D view.
        min_height_fraction: the vertical extent of the 3-D box is at least this fraction of the largest
            horizontal one (flat table scenes stay readable; the scale is still equal on every axis).
    """

    figsize_in: tuple[float, float] = (13.0, 7.0)
    dpi: int = 110
    object_alpha: float = 0.22
    mesh_segments: int = 32
    closest_range_m: float = 0.15
    original_color: str = "black"
    result_color: str = "#d62728"
    marker_color: str = "#e8000b"
    elevation_deg: float = 24.0
    azimuth_deg: float = -62.0
    min_height_fraction: float = 0.35


class ClosestMarkers(NamedTuple):
    """Closest surface points of one object to the waypoints within range."""

    name: str
    waypoints: NDArray[np.int64]  #: ``(K,)`` indices of the waypoints within range
    points: Array  #: ``(K, 3)`` those waypoints, metres
    surface: Array  #: ``(K, 3)`` their closest points on the object's surface, metres


def closest_markers(
    trajectory: ArrayLike, scene: Scene, names: Iterable[str], range_m: float
) -> list[ClosestMarkers]:
    """For each named object, the closest surface point of every waypoint within ``range_m`` of it."""
    positions = validate_waypoints(trajectory)[:, :3]
    names = list(dict.fromkeys(names))
    if not names:
        return []
    sub = scene.subset(names)
    q = sub.query(positions)
    out = []
    for j, name in enumerate(names):
        near = np.flatnonzero(q.signed_distances[:, j] <= range_m).astype(np.int64)
        out.append(ClosestMarkers(name, near, positions[near], q.closest_points[near, j]))
    return out


def object_color(obj: SceneObject, index: int) -> str | tuple[float, float, float, float]:
    """The object's ``color`` attribute when matplotlib knows it, else a palette colour."""
    color = obj.attributes.get("color") if obj.attributes else None
    if isinstance(color, str) and is_color_like(color.replace(" ", "")):
        return to_rgba(color.replace(" ", ""))
    return _OBJECT_PALETTE[index % len(_OBJECT_PALETTE)]


def _infinite_plane_mesh(prim: Plane, bounds: Array) -> tuple[Array, NDArray[np.int64]]:
    """A rectangle of the infinite plane covering ``bounds`` ``(2, 3)`` (the data's box)."""
    centre = prim.pose.local_from_world(0.5 * (bounds[0] + bounds[1]))
    half = 0.6 * float(np.max(bounds[1] - bounds[0]))
    corners = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], dtype=np.float64) * [half, half, 0]
    corners[:, :2] += centre[:2]
    return prim.pose.world_from_local(corners), np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int64)


def object_mesh(prim: Primitive, bounds: Array, segments: int) -> tuple[Array, NDArray[np.int64]]:
    """Vertices ``(V, 3)`` and triangles ``(T, 3)`` of a primitive, infinite planes cut to ``bounds``."""
    if isinstance(prim, Plane) and prim.infinite:
        return _infinite_plane_mesh(prim, bounds)
    return tessellate(prim, segments)


def data_bounds(paths: Sequence[Array], scene: Scene, segments: int = 16) -> Array:
    """``(2, 3)`` lower and upper corner of the box holding the paths and every finite object."""
    pts = [np.asarray(p)[:, :3] for p in paths]
    for obj in scene.objects:
        prim = obj.primitive
        if not (isinstance(prim, Plane) and prim.infinite):
            pts.append(tessellate(prim, segments)[0])
    allpts = np.vstack(pts)
    return np.vstack([allpts.min(axis=0), allpts.max(axis=0)])


#: objects wider than this (m) are labelled at a corner rather than at their centre, so that a table's
#: name does not sit on the things standing on it.
_LARGE_OBJECT_M = 0.3
_LABEL_BOX = {"boxstyle": "round,pad=0.15", "facecolor": "white", "alpha": 0.6, "edgecolor": "none"}


def _label_anchor_3d(verts: Array, prim: Primitive, up: Array, toward_viewer: Array) -> Array:
    """Just above the object's top: over its centre, or over the top corner nearest the viewer if large."""
    heights = verts @ up
    top = verts[heights >= heights.max() - 1e-6]
    horizontal = verts - np.outer(heights, up)
    if np.ptp(horizontal, axis=0).max() > _LARGE_OBJECT_M:
        return top[np.argmax(top @ toward_viewer)]
    centre = prim.position
    return centre + (heights.max() - centre @ up) * up


def draw_objects_3d(ax: Any, scene: Scene, bounds: Array, style: PlotStyle, label: bool = True) -> None:
    """Each primitive as a translucent surface, its name written just above it."""
    up = scene.axes.up
    az = np.radians(style.azimuth_deg)
    toward_viewer = np.array([np.cos(az), np.sin(az), 0.0])
    for i, obj in enumerate(scene.objects):
        verts, tris = object_mesh(obj.primitive, bounds, style.mesh_segments)
        color = object_color(obj, i)
        poly = Poly3DCollection(verts[tris], alpha=style.object_alpha, facecolor=color, edgecolor="none")
        poly.set_zorder(1)
        ax.add_collection3d(poly)
        if label:
            x, y, z = _label_anchor_3d(verts, obj.primitive, up, toward_viewer) + 0.012 * up
            ax.text(
                x,
                y,
                z,
                obj.name,
                fontsize=8,
                ha="center",
                va="bottom",
                color="#222222",
                zorder=10,
                bbox=_LABEL_BOX,
            )


def plane_basis(scene: Scene) -> tuple[Array, Array]:
    """The view from above: horizontal axis ``right``, vertical axis ``front``."""
    return scene.axes.right, scene.axes.front


def draw_objects_top(ax: Any, scene: Scene, bounds: Array, style: PlotStyle) -> None:
    """Each primitive's outline seen from above (the convex hull of its projected mesh)."""
    ex, ey = plane_basis(scene)
    for i, obj in enumerate(scene.objects):
        verts, _ = object_mesh(obj.primitive, bounds, style.mesh_segments)
        flat = np.column_stack([verts @ ex, verts @ ey])
        try:
            hull = flat[ConvexHull(flat).vertices]
        except (QhullError, ValueError):  # seen edge-on: a segment
            hull = flat
        color = object_color(obj, i)
        ax.fill(hull[:, 0], hull[:, 1], facecolor=color, alpha=style.object_alpha, edgecolor=color, lw=0.8)
        lo, hi = flat.min(axis=0), flat.max(axis=0)
        if np.max(hi - lo) > _LARGE_OBJECT_M:  # a corner inside the outline
            pad = 0.02 * np.max(hi - lo)
            ax.text(lo[0] + pad, hi[1] - pad, obj.name, fontsize=7, ha="left", va="top", color="#222222")
        else:
            c = obj.primitive.position
            ax.text(
                c @ ex,
                c @ ey,
                obj.name,
                fontsize=7,
                ha="center",
                va="center",
                color="#222222",
                bbox=_LABEL_BOX,
            )


def draw_path_3d(
    ax: Any, positions: Array, color: str, label: str, lw: float = 2.0, ends: bool = True, zorder: float = 5
) -> None:
    """A path, its start (dot) and its goal (cross)."""
    ax.plot(positions[:, 0], positions[:, 1], positions[:, 2], color=color, lw=lw, label=label, zorder=zorder)
    if ends:
        ax.scatter(*positions[0], color=color, s=28, marker="o", depthshade=False, zorder=zorder + 1)
        ax.scatter(*positions[-1], color=color, s=40, marker="X", depthshade=False, zorder=zorder + 1)


def draw_markers_3d(ax: Any, markers: Sequence[ClosestMarkers], style: PlotStyle) -> None:
    """Red dots on the surfaces and thin lines from the waypoints to them (the paper's Fig. "closest")."""
    first = True
    for m in markers:
        if not len(m.waypoints):
            continue
        lines = Line3DCollection(
            np.stack([m.points, m.surface], axis=1), colors=style.marker_color, lw=0.5, alpha=0.55, zorder=4
        )
        ax.add_collection3d(lines)
        ax.scatter(
            m.surface[:, 0],
            m.surface[:, 1],
            m.surface[:, 2],
            color=style.marker_color,
            s=9,
            depthshade=False,
            zorder=7,
            label="closest points on the surface" if first else None,
        )
        first = False


def equalize_3d(ax: Any, bounds: Array, style: PlotStyle) -> None:
    """Equal scale on x, y and z: limits from ``bounds`` and a box aspect proportional to the ranges."""
    lo, hi = bounds
    centre = 0.5 * (lo + hi)
    span = np.maximum(hi - lo, 1e-3) * 1.08
    span[2] = max(span[2], style.min_height_fraction * max(span[0], span[1]))
    span[:2] = np.maximum(span[:2], 0.4 * span.max())
    ax.set_xlim(centre[0] - span[0] / 2, centre[0] + span[0] / 2)
    ax.set_ylim(centre[1] - span[1] / 2, centre[1] + span[1] / 2)
    ax.set_zlim(centre[2] - span[2] / 2, centre[2] + span[2] / 2)
    ax.set_box_aspect(tuple(span), zoom=1.05)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(nbins=6, min_n_ticks=2))
