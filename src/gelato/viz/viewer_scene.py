"""The web viewer's 3-D content: primitives as meshes with their names, paths, closest-point markers.

Each function draws into a viser ``SceneApi`` it is given, under a fixed node name, so that drawing
again replaces what was there (viser replaces a node of the same name). Meshes come from
:func:`gelato.viz.draw.object_mesh` (the figures' tessellation); colours from
:func:`gelato.viz.draw.object_color`.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from matplotlib import colormaps
from matplotlib.colors import to_rgb
from numpy.typing import NDArray

from gelato.scene import Scene
from gelato.viz.draw import data_bounds, object_color, object_mesh

__all__ = [
    "TargetMarker",
    "ViewerStyle",
    "draw_markers",
    "draw_objects",
    "draw_path",
    "rgb255",
    "speed_colors",
    "target_markers",
]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class ViewerStyle:
    """How the viewer draws.

    Attributes:
        mesh_segments: segments around curved primitives.
        object_opacity: opacity of the primitives (translucent, so that paths inside or behind show).
        large_object_opacity: opacity of objects wider than 0.3 m (tables, shelves: lighter, so that
            the paths over them keep their colours).
        path_thickness_m: width of the paths' lines, metres (world units).
        marker_radius_m: radius of the closest-point markers, metres.
        speed_cmap: matplotlib colormap of the current path's speeds (slow = its low end).
        original_color: colour of the original path.
        marker_color: colour of the closest-point markers and their links to the path.
        contact_color: colour of the collision solid of a link that touches an object (``--robot``),
            drawn over the link.
        contact_object_color: colour of the object it touches (``contact_color`` instead when the
            object's own colour is near this one, so that the change shows).
        contact_opacity: opacity of the link's solid.
    """

    mesh_segments: int = 32
    object_opacity: float = 0.6
    large_object_opacity: float = 0.3
    path_thickness_m: float = 0.006
    marker_radius_m: float = 0.008
    speed_cmap: str = "turbo"
    original_color: str = "black"
    marker_color: str = "#d6008f"
    contact_color: str = "#e8112d"
    contact_object_color: str = "#ffb000"
    contact_opacity: float = 0.55


class TargetMarker(NamedTuple):
    """The point of a target's surface nearest to the path, and the waypoint it is nearest to."""

    name: str
    waypoint: int  #: index of the waypoint nearest to the surface
    path_point: Array  #: ``(3,)`` that waypoint, metres
    surface_point: Array  #: ``(3,)`` its closest point on the target's surface, metres
    distance_m: float  #: signed distance of the waypoint to the surface (negative inside)


def rgb255(color: Any) -> tuple[int, int, int]:
    """Any matplotlib colour as 0-255 RGB."""
    r, g, b = to_rgb(color)
    return round(255 * r), round(255 * g), round(255 * b)


def speed_colors(
    speeds_mps: Array, speed_min_mps: float, speed_max_mps: float, cmap: str
) -> NDArray[np.uint8]:
    """``(N, 3)`` 0-255 colours of speeds ``(N,)`` on ``cmap`` scaled to ``[speed_min, speed_max]``."""
    span = max(speed_max_mps - speed_min_mps, 1e-9)
    t = np.clip((np.asarray(speeds_mps, dtype=np.float64) - speed_min_mps) / span, 0.0, 1.0)
    return np.asarray(np.round(255 * colormaps[cmap](t)[:, :3]), dtype=np.uint8)


def target_markers(waypoints: Array, scene: Scene, names: Iterable[str]) -> list[TargetMarker]:
    """For each named object (in order, once), its surface point nearest to the path ``(N, 4)`` or ``(N, 3)``.

    The nearest waypoint is the one of least signed distance; the marker is that waypoint's exact closest
    point on the primitive (``Primitive.closest_point``).
    """
    positions = np.asarray(waypoints, dtype=np.float64)[:, :3]
    out = []
    for name in dict.fromkeys(names):
        if name not in scene:
            continue
        prim = scene.object(name).primitive
        distances = prim.signed_distance(positions)
        i = int(np.argmin(distances))
        surface = prim.closest_point(positions[i : i + 1])[0]
        out.append(TargetMarker(name, i, positions[i].copy(), np.asarray(surface), float(distances[i])))
    return out


def scene_bounds(scene: Scene, paths: Iterable[Array]) -> Array:
    """``(2, 3)`` box holding the paths and every finite object (infinite planes are cut to it)."""
    return data_bounds([np.asarray(p) for p in paths], scene)


def draw_objects(scene_api: Any, scene: Scene, bounds: Array, style: ViewerStyle) -> dict[str, Any]:
    """Every primitive as a translucent mesh under ``/objects``, its name as a label above it.

    Returns:
        object name -> the handle of its mesh (to colour it later: a contact of the arm).
    """
    meshes = {}
    for index, obj in enumerate(scene.objects):
        verts, tris = object_mesh(obj.primitive, bounds, style.mesh_segments)
        node = f"/objects/{index}"
        meshes[obj.name] = scene_api.add_mesh_simple(
            f"{node}/mesh",
            vertices=verts.astype(np.float32),
            faces=tris.astype(np.uint32),
            color=rgb255(object_color(obj, index)),
            opacity=style.large_object_opacity if _is_large(verts) else style.object_opacity,
            # solids are closed and wound outwards: their front faces suffice (half the fill work of
            # a translucent double-sided mesh); a plane is one sheet, seen from both sides
            side="double" if obj.shape == "plane" else "front",
            flat_shading=obj.shape in ("cuboid", "plane"),
            cast_shadow=False,
            receive_shadow=False,
        )
        scene_api.add_label(
            f"{node}/label",
            obj.name,
            position=tuple(float(x) for x in _label_anchor(verts)),
            anchor="bottom-center",
            font_screen_scale=0.8,
        )
    return meshes


#: objects wider than this (m) are labelled at a corner of their top rather than above their centre, so
#: that a table's name does not sit on the things standing on it (as in the figures).
_LARGE_OBJECT_M = 0.3


def _is_large(verts: Array) -> bool:
    return float(np.max(verts[:, :2].max(axis=0) - verts[:, :2].min(axis=0))) > _LARGE_OBJECT_M


def _label_anchor(verts: Array) -> Array:
    """Where an object's name goes: just above its top, at its centre or, when large, a front corner."""
    low, high = verts.min(axis=0), verts.max(axis=0)
    anchor = 0.5 * (low + high)
    anchor[2] = high[2] + 0.02
    if _is_large(verts):
        top = verts[verts[:, 2] >= high[2] - 1e-6]
        corner = top[np.argmin(top[:, 0] + top[:, 1])]  # the corner towards -x, -y (the camera's side)
        anchor[:2] = corner[:2] + 0.1 * (anchor[:2] - corner[:2])
    return anchor


def _segments(positions: Array) -> NDArray[np.float32]:
    """``(N - 1, 2, 3)`` consecutive pairs of ``(N, 3)`` positions."""
    return np.stack([positions[:-1], positions[1:]], axis=1).astype(np.float32)


def draw_path(scene_api: Any, name: str, waypoints: Array, colors: Any, style: ViewerStyle) -> None:
    """A path ``(N, 4)`` as line segments; ``colors`` is one colour or ``(N, 3)`` 0-255 per waypoint."""
    positions = np.asarray(waypoints, dtype=np.float64)[:, :3]
    if len(positions) < 2:
        return
    if isinstance(colors, np.ndarray) and colors.ndim == 2:
        seg_colors: Any = np.stack([colors[:-1], colors[1:]], axis=1).astype(np.uint8)
    else:
        seg_colors = rgb255(colors)
    scene_api.add_line_segments(
        name, points=_segments(positions), colors=seg_colors, thickness=style.path_thickness_m
    )


def draw_markers(scene_api: Any, markers: list[TargetMarker], style: ViewerStyle) -> None:
    """Closest-point markers under ``/markers`` (replacing the previous ones): a dot and a link each."""
    scene_api.remove_by_name("/markers")
    if not markers:
        return
    color = rgb255(style.marker_color)
    surface = np.array([m.surface_point for m in markers], dtype=np.float32)
    scene_api.add_point_cloud(
        "/markers/points",
        points=surface,
        colors=color,
        point_size=2 * style.marker_radius_m,
        point_shape="circle",
    )
    links = np.stack([np.array([m.path_point for m in markers]), surface], axis=1).astype(np.float32)
    scene_api.add_line_segments(
        "/markers/links", points=links, colors=color, thickness=0.4 * style.path_thickness_m
    )
