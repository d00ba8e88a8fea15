"""Random tabletop scenes and camera rigs, for tests, the benchmark and users without a camera.

A scene is a table (a cuboid) with 3-5 primitives resting on it, upright (axial shapes along the
table normal, boxes turned about it), their footprints at least ``min_gap_m`` apart. Cameras stand
on a circle around the objects, looking down at them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gelato.errors import InputError
from gelato.geometry import Cone, Cuboid, Cylinder, Pose, Primitive, Sphere
from gelato.perception.cameras import Camera
from gelato.perception.naming import parse_label
from gelato.scene import Scene, SceneObject

__all__ = ["TabletopConfig", "camera_rig", "random_tabletop_scene"]

_COLORS = ("red", "blue", "green", "yellow", "orange", "purple", "cyan", "pink", "white", "black")


@dataclass(frozen=True)
class TabletopConfig:
    """Distribution of :func:`random_tabletop_scene` (metres).

    Attributes:
        table_center_m: centre of the table top, base frame.
        table_size_m: table edge lengths ``(lx, ly, thickness)``.
        area_m: ``(lx, ly)`` of the centred rectangle in which object centres are placed.
        n_objects: inclusive range of the number of objects.
        shapes: shapes to draw from, uniformly.
        radius_m, height_m, edge_m: ranges of radii, heights and box edge lengths.
        min_gap_m: least distance between the footprints (bounding circles) of two objects.
    """

    table_center_m: tuple[float, float, float] = (0.0, 0.5, 0.74)
    table_size_m: tuple[float, float, float] = (1.0, 0.7, 0.04)
    area_m: tuple[float, float] = (0.46, 0.34)
    n_objects: tuple[int, int] = (3, 5)
    shapes: tuple[str, ...] = ("cylinder", "cuboid", "sphere", "cone")
    radius_m: tuple[float, float] = (0.025, 0.06)
    height_m: tuple[float, float] = (0.05, 0.18)
    edge_m: tuple[float, float] = (0.04, 0.14)
    min_gap_m: float = 0.03


def _draw(shape: str, rng: np.random.Generator, cfg: TabletopConfig) -> tuple[Primitive, float]:
    """A primitive at the origin, resting on z = 0, and the radius of its footprint."""
    r = float(rng.uniform(*cfg.radius_m))
    h = float(rng.uniform(*cfg.height_m))
    if shape == "sphere":
        return Sphere(radius=r, pose=Pose(position=np.array([0.0, 0.0, r]))), r
    if shape == "cylinder":
        return Cylinder(radius=r, height=h, pose=Pose(position=np.array([0.0, 0.0, h / 2]))), r
    if shape == "cone":
        r = float(rng.uniform(max(cfg.radius_m[0], 0.035), cfg.radius_m[1] + 0.01))
        h = max(h, 1.2 * r)
        return Cone(radius=r, height=h, pose=Pose(position=np.array([0.0, 0.0, h / 2]))), r
    if shape == "cuboid":
        size = rng.uniform(*cfg.edge_m, size=3)
        yaw = float(rng.uniform(0.0, np.pi / 2))
        q = np.array([0.0, 0.0, np.sin(yaw / 2), np.cos(yaw / 2)])
        pose = Pose(position=np.array([0.0, 0.0, size[2] / 2]), quaternion_xyzw=q)
        lx, ly, lz = size.tolist()
        return Cuboid(size=(lx, ly, lz), pose=pose), 0.5 * float(np.hypot(lx, ly))
    raise InputError(f"unknown shape {shape!r} for a tabletop scene; shapes: sphere, cylinder, cone, cuboid")


def random_tabletop_scene(rng: np.random.Generator, config: TabletopConfig | None = None) -> Scene:
    """A table and ``n_objects`` resting primitives named ``"<colour> <shape>"`` (colours distinct)."""
    cfg = config or TabletopConfig()
    cx, cy, top = cfg.table_center_m
    lx, ly, thickness = cfg.table_size_m
    table = Cuboid(size=(lx, ly, thickness), pose=Pose(position=np.array([cx, cy, top - thickness / 2])))
    n = int(rng.integers(cfg.n_objects[0], cfg.n_objects[1] + 1))
    colors = rng.permutation(len(_COLORS))[:n]
    objects = [SceneObject("table", table, {"color": "brown"})]
    placed: list[tuple[float, float, float]] = []
    for k in range(n):
        shape = cfg.shapes[int(rng.integers(len(cfg.shapes)))]
        for _ in range(200):
            local, footprint = _draw(shape, rng, cfg)
            x = cx + float(rng.uniform(-cfg.area_m[0] / 2, cfg.area_m[0] / 2))
            y = cy + float(rng.uniform(-cfg.area_m[1] / 2, cfg.area_m[1] / 2))
            if all(np.hypot(x - px, y - py) >= footprint + pr + cfg.min_gap_m for px, py, pr in placed):
                break
        else:
            continue  # the table is full: fewer objects
        placed.append((x, y, footprint))
        pose = Pose(
            position=local.pose.position + np.array([x, y, top]), quaternion_xyzw=local.pose.quaternion_xyzw
        )
        color = _COLORS[int(colors[k])]
        name = f"{color} {shape}"
        objects.append(SceneObject(name, local.with_pose(pose), {"color": color}))
    return Scene(tuple(objects))


def camera_rig(
    scene: Scene,
    n_cameras: int,
    *,
    distance_m: float = 0.85,
    elevation_deg: float = 45.0,
    azimuth_deg: float = 0.0,
    jitter_deg: float = 0.0,
    rng: np.random.Generator | None = None,
    width: int = 640,
    height: int = 480,
    fx: float = 615.0,
) -> list[Camera]:
    """``n_cameras`` cameras evenly spaced on a circle around the scene's objects, looking at them.

    The circle is centred above the centroid of the objects that are not supports (tables), in the
    plane normal to ``scene.axes.up``; camera ``k`` stands at azimuth ``azimuth_deg + 360 k / n``
    measured from ``scene.axes.right`` towards ``scene.axes.front``, ``elevation_deg`` above the
    horizontal, ``distance_m`` from the centroid (more when the objects would not fit in view).
    ``jitter_deg`` perturbs each azimuth and elevation uniformly (needs ``rng``).
    """
    if n_cameras < 1:
        raise InputError(f"the number of cameras must be at least 1, got {n_cameras}")
    items = [o for o in scene.objects if not parse_label(o.name).support] or list(scene.objects)
    if not items:
        raise InputError("the scene has no objects to point cameras at")
    target = np.mean([o.position for o in items], axis=0)
    reach = max(
        float(np.linalg.norm(o.position - target)) + min(o.primitive.bounding_radius(), 1.0) for o in items
    )
    half_fov = np.arctan2(min(width, height) / 2.0, fx)
    distance = max(distance_m, 1.15 * reach / np.tan(half_fov))
    right, front, up = scene.axes.right, scene.axes.front, scene.axes.up
    cameras = []
    for k in range(n_cameras):
        az = np.radians(azimuth_deg + 360.0 * k / n_cameras)
        el = np.radians(elevation_deg)
        if jitter_deg and rng is not None:
            az += np.radians(rng.uniform(-jitter_deg, jitter_deg))
            el += np.radians(rng.uniform(-jitter_deg, jitter_deg) / 2)
        offset = np.cos(el) * (np.cos(az) * right + np.sin(az) * front) + np.sin(el) * up
        cameras.append(
            Camera.looking_at(
                f"cam{k}", target + distance * offset, target, up_base=up, width=width, height=height, fx=fx
            )
        )
    return cameras
