"""Synthetic multi-view RGB-D: ray-cast a scene's primitives into colour, depth and mask images.

Each object is tessellated (:func:`gelato.geometry.mesh.tessellate`) and added to one Open3D
``RaycastingScene``. The ray of pixel ``(u, v)`` leaves the optical centre through the pixel centre at
integer coordinates, with direction ``R_base_camera ((u - cx) / fx, (v - cy) / fy, 1)``; since that
direction has unit length along the optical axis, the hit parameter ``t`` *is* the depth ``z``.
Depth then goes through the sensor model of :mod:`gelato.perception.noise`; colour is Lambertian
shading of the object's colour (its ``color`` attribute, else a colour word in its name, else a palette).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.geometry.mesh import tessellate
from gelato.perception._deps import require_open3d
from gelato.perception.cameras import Camera
from gelato.perception.naming import COLOR_RGB, parse_label
from gelato.perception.noise import DepthNoise
from gelato.perception.views import View
from gelato.scene import Scene, SceneObject

__all__ = ["RenderConfig", "mask_label", "object_rgb", "perturb_calibration", "render_views"]

logger = logging.getLogger(__name__)

#: Colours given to objects that name none, in turn.
_PALETTE = ("red", "blue", "green", "yellow", "orange", "purple", "cyan", "pink")


@dataclass(frozen=True)
class RenderConfig:
    """Options of :func:`render_views`.

    Attributes:
        noise: the depth sensor model (``NOISELESS`` for ideal depth).
        masks: also write one visible-pixel mask per object (file stem = :func:`mask_label`).
        segments: polygon segments of curved surfaces (sagitta ``r (1 - cos(pi / segments))``).
        color_sigma: standard deviation of colour noise, 8-bit levels.
        light_base: ``(3,)`` direction towards the light, base frame (normalised internally).
        ambient: share of light that reaches surfaces facing away from the light.
        background_rgb: colour of pixels that hit nothing.
    """

    noise: DepthNoise = field(default_factory=DepthNoise)
    masks: bool = False
    segments: int = 128
    color_sigma: float = 2.0
    light_base: tuple[float, float, float] = (0.3, 0.2, 1.0)
    ambient: float = 0.4
    background_rgb: tuple[int, int, int] = (60, 60, 60)


def mask_label(name: str) -> str:
    """File stem of an object's mask: its name with spaces as underscores (``red bowl`` -> ``red_bowl``)."""
    return "_".join(name.split())


def object_rgb(obj: SceneObject, index: int) -> tuple[int, int, int]:
    """The colour an object is painted with (see the module docstring)."""
    words = [w for w in obj.name.lower().replace("_", " ").split() if w in COLOR_RGB]  # "orange" too
    for candidate in (obj.attributes.get("color"), parse_label(obj.name).color, *words):
        if isinstance(candidate, str) and candidate.lower() in COLOR_RGB:
            return COLOR_RGB[candidate.lower()]
    if parse_label(obj.name).support:
        return COLOR_RGB["brown"]
    return COLOR_RGB[_PALETTE[index % len(_PALETTE)]]


def perturb_calibration(
    cameras: list[Camera], translation_m: float, rotation_deg: float, rng: np.random.Generator
) -> list[Camera]:
    """Cameras whose ``T_base_camera`` is off by a random rigid error (the first camera is kept exact).

    Each error has a translation of length ``translation_m`` and a rotation of ``rotation_deg`` about a
    random axis through the optical centre: what an imperfect extrinsic calibration gives.
    """
    from scipy.spatial.transform import Rotation

    out = [cameras[0]]
    for camera in cameras[1:]:
        axis = rng.normal(size=3)
        shift = rng.normal(size=3)
        E = np.eye(4)
        E[:3, :3] = Rotation.from_rotvec(np.radians(rotation_deg) * axis / np.linalg.norm(axis)).as_matrix()
        E[:3, 3] = translation_m * shift / np.linalg.norm(shift)
        out.append(camera.with_T_base_camera(camera.T_base_camera @ E))
    return out


def _raycasting_scene(scene: Scene, segments: int) -> Any:
    o3d = require_open3d("rendering synthetic views")
    raycaster = o3d.t.geometry.RaycastingScene()
    for obj in scene.objects:
        vertices, triangles = tessellate(obj.primitive, segments)
        raycaster.add_triangles(
            o3d.core.Tensor(vertices.astype(np.float32)), o3d.core.Tensor(triangles.astype(np.uint32))
        )
    return raycaster


def _render_one(
    raycaster: Any, scene: Scene, camera: Camera, config: RenderConfig, rng: np.random.Generator
) -> View:
    o3d = require_open3d("rendering synthetic views")
    h, w = camera.shape
    R = camera.T_base_camera[:3, :3]
    directions_base = np.einsum("ij,nj->ni", R, camera.ray_directions_camera().reshape(-1, 3))
    origins = np.broadcast_to(camera.T_base_camera[:3, 3], directions_base.shape)
    rays = np.concatenate([origins, directions_base], axis=1).astype(np.float32)
    hit = raycaster.cast_rays(o3d.core.Tensor(rays))
    t_hit = hit["t_hit"].numpy().astype(np.float64).reshape(h, w)
    ids = hit["geometry_ids"].numpy().astype(np.int64).reshape(h, w)
    normals = hit["primitive_normals"].numpy().astype(np.float64).reshape(h, w, 3)
    surface = np.isfinite(t_hit)
    ideal_depth = np.where(surface, t_hit, 0.0)
    ids = np.where(surface, ids, -1)

    # |cos| of incidence between the ray and the surface normal, for grazing dropouts
    unit_dirs = directions_base.reshape(h, w, 3) / np.linalg.norm(directions_base, axis=1).reshape(h, w, 1)
    incidence = np.abs(np.einsum("hwk,hwk->hw", normals, unit_dirs))
    depth = config.noise.apply(ideal_depth, np.where(surface, incidence, 1.0), rng)

    albedo = np.empty((h, w, 3))
    albedo[:] = config.background_rgb
    for i, obj in enumerate(scene.objects):
        albedo[ids == i] = object_rgb(obj, i)
    light = np.asarray(config.light_base, dtype=np.float64)
    light /= np.linalg.norm(light)
    # normals face the camera for shading: triangles seen from inside (never for closed solids) flip
    facing = np.where((np.einsum("hwk,hwk->hw", normals, unit_dirs) > 0)[..., None], -normals, normals)
    lambert = np.clip(facing @ light, 0.0, 1.0)
    shade = np.where(surface, config.ambient + (1.0 - config.ambient) * lambert, 1.0)
    color = albedo * shade[..., None] + config.color_sigma * rng.standard_normal((h, w, 3))
    color_u8 = np.clip(np.rint(color), 0, 255).astype(np.uint8)

    masks: dict[str, NDArray[np.bool_]] = {}
    if config.masks:
        for i, obj in enumerate(scene.objects):
            visible = ids == i
            if visible.any():
                masks[mask_label(obj.name)] = visible
    return View(camera, color_u8, depth.astype(np.float32), masks)


def render_views(
    scene: Scene,
    cameras: list[Camera],
    config: RenderConfig | None = None,
    rng: np.random.Generator | None = None,
    *,
    true_cameras: list[Camera] | None = None,
) -> list[View]:
    """Render one :class:`View` per camera.

    Args:
        scene: objects in the base frame.
        cameras: the calibrations written with the views.
        config: rendering options.
        rng: source of all noise (seeded by the caller for repeatable images).
        true_cameras: where the cameras really are, when the written calibration is deliberately off
            (see :func:`perturb_calibration`); defaults to ``cameras``.
    """
    config = config or RenderConfig()
    rng = rng or np.random.default_rng(0)
    true_cameras = true_cameras or cameras
    raycaster = _raycasting_scene(scene, config.segments)
    views = []
    for written, true in zip(cameras, true_cameras, strict=True):
        view = _render_one(raycaster, scene, true, config, rng)
        views.append(View(written, view.color, view.depth_m, view.masks))
        logger.info("rendered %s: %d depth readings", written.name, int((view.depth_m > 0).sum()))
    return views
