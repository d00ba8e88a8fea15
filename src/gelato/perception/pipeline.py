"""Registration: multi-view RGB-D -> a scene of primitives in the base frame (the paper's g_vlm).

Stages, each a module of this package::

    views (views.py) -> back-projection (cameras.py) -> ICP between cameras (alignment.py)
      -> support plane + objects: masks, or automatic tabletop clusters (segmentation.py)
      -> per-object fusion across views, outlier removal + DBSCAN (clouds.py)
      -> oriented bounding box (obb.py) -> primitive fit, by label or best score (fitting.py)
      -> names from labels, else colour + shape (naming.py) -> Scene

Masks with the same label in several cameras are one object (fused). Without masks, clusters of the
fused cloud above the support plane are the objects. The support plane becomes an object "table"
(a cuboid) unless disabled.
"""

from __future__ import annotations

import logging
import os
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from gelato.errors import InputError
from gelato.perception.alignment import AlignmentConfig, AlignmentReport, align_views
from gelato.perception.cameras import transform_points
from gelato.perception.clouds import CleaningConfig, Cloud, clean_object_cloud
from gelato.perception.fitting import Fit, FittingConfig, fit_best, fit_shape
from gelato.perception.naming import color_name, parse_label, unique_names
from gelato.perception.plugins import MaskProvider, Namer
from gelato.perception.segmentation import (
    SegmentationConfig,
    SupportPlane,
    find_support_plane,
    segment_tabletop,
)
from gelato.perception.views import View, load_views
from gelato.scene import Scene, SceneObject

__all__ = ["ObjectReport", "RegistrationConfig", "RegistrationResult", "register_folder", "register_views"]

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class RegistrationConfig:
    """All options of :func:`register_views` (metres; every stage's own config is nested).

    Attributes:
        voxel_m: grid the objects' fused clouds are reduced to (one point per cube of this edge).
        coarse_step: every this-many-th depth reading forms the coarse cloud that ICP and the support
            plane use (they need no full resolution; the objects keep it).
        min_depth_m, max_depth_m: depth readings outside this range are ignored.
        use_masks: use the views' masks when there are any (False: always segment automatically).
        add_table: add the support plane as an object named ``table``.
        shape_by_label: take the shape from the label's category word when it names one.
        seed: seed of every random choice (RANSAC, point subsets).
    """

    voxel_m: float = 0.004
    coarse_step: int = 7
    min_depth_m: float = 0.1
    max_depth_m: float = 3.0
    use_masks: bool = True
    add_table: bool = True
    shape_by_label: bool = True
    seed: int = 0
    alignment: AlignmentConfig = field(default_factory=AlignmentConfig)
    segmentation: SegmentationConfig = field(default_factory=SegmentationConfig)
    cleaning: CleaningConfig = field(default_factory=CleaningConfig)
    fitting: FittingConfig = field(default_factory=FittingConfig)


@dataclass(frozen=True)
class ObjectReport:
    """How one object was found and fitted.

    Attributes:
        name: its scene name.
        label: the mask label it came from ("" when segmented automatically).
        shape_source: ``"label"`` (category lexicon), ``"plugin"``, ``"fit"`` (best score) or ``"support"``.
        points: points after cleaning.
        cameras: names of the cameras that saw it.
        fit: the chosen fit (None for the table).
        scores: score of every candidate shape tried.
    """

    name: str
    label: str
    shape_source: str
    points: int
    cameras: tuple[str, ...]
    fit: Fit | None
    scores: dict[str, float]

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "label": self.label,
            "shape_source": self.shape_source,
            "points": self.points,
            "cameras": list(self.cameras),
            "rms_m": None if self.fit is None else self.fit.rms_m,
            "resting": None if self.fit is None else self.fit.resting,
            "scores": self.scores,
        }


@dataclass(frozen=True)
class RegistrationResult:
    """The registered scene and the diagnostics of every stage."""

    scene: Scene
    objects: tuple[ObjectReport, ...]
    alignment: tuple[AlignmentReport, ...]
    support: SupportPlane | None
    segmentation: str  #: "masks" or "automatic"
    seconds: float
    timings: dict[str, float] = field(default_factory=dict)  #: seconds per stage

    def to_dict(self) -> dict[str, Any]:
        support = None
        if self.support is not None:
            support = {"normal": self.support.normal.tolist(), "offset_m": self.support.offset_m}
        return {
            "segmentation": self.segmentation,
            "seconds": self.seconds,
            "timings": self.timings,
            "support_plane": support,
            "alignment": [a.to_dict() for a in self.alignment],
            "objects": [o.to_dict() for o in self.objects],
        }


@dataclass
class _Candidate:
    label: str
    cloud: Cloud
    cameras: tuple[str, ...]
    cleaned: bool = False  #: already cleaned (automatic segmentation cleans before clustering)


def _view_cloud(view: View, config: RegistrationConfig) -> tuple[Cloud, np.ndarray]:
    depth = np.where(
        (view.depth_m >= config.min_depth_m) & (view.depth_m <= config.max_depth_m), view.depth_m, 0
    )
    points, pixels = view.camera.points_base_from_depth(depth)
    return Cloud(points, view.color.reshape(-1, 3)[pixels]), pixels


def _transform(cloud: Cloud, T: np.ndarray) -> Cloud:
    return Cloud(transform_points(T, cloud.points), cloud.colors)


def _mask_candidates(
    views: list[View], clouds: list[Cloud], pixels: list[np.ndarray], voxel_m: float, step: int
) -> tuple[list[_Candidate], Cloud]:
    """Objects from masks (fused by label across cameras, on the ``voxel_m`` grid), and every
    ``step``-th point where the support plane is to be found: of the masks whose label names a support
    (a table), else of the points outside every mask."""
    parts: dict[str, list[tuple[str, Cloud]]] = {}
    supports, rest = [], []
    for view, cloud, pix in zip(views, clouds, pixels, strict=True):
        outside = np.ones(len(cloud), dtype=bool)
        for label, mask in view.masks.items():
            inside = mask.reshape(-1)[pix]
            outside &= ~inside
            if not inside.any():
                continue
            if parse_label(label).support:
                supports.append(cloud.select(np.flatnonzero(inside)[::step]))
            else:
                parts.setdefault(label, []).append((view.camera.name, cloud.select(inside)))
        rest.append(cloud.select(np.flatnonzero(outside)[::step]))
    candidates = [
        _Candidate(
            label,
            Cloud.concatenate([c for _, c in seen]).voxel_downsample(voxel_m),
            tuple(name for name, _ in seen),
        )
        for label, seen in sorted(parts.items())
    ]
    return candidates, Cloud.concatenate(supports or rest)


def register_views(
    views: list[View],
    config: RegistrationConfig | None = None,
    *,
    mask_provider: MaskProvider | None = None,
    namer: Namer | None = None,
) -> RegistrationResult:
    """Register views into a scene. See the module docstring for the stages.

    Args:
        views: one per camera, calibrated in the base frame.
        config: options.
        mask_provider: optional plug-in giving masks for views without them (e.g. Grounding-DINO+SAM2).
        namer: optional plug-in naming objects and choosing their shapes (e.g. a VLM).
    """
    started = clock = time.perf_counter()
    timings: dict[str, float] = {}

    def lap(stage: str) -> None:
        nonlocal clock
        now = time.perf_counter()
        timings[stage] = timings.get(stage, 0.0) + now - clock
        clock = now

    config = config or RegistrationConfig()
    if not views:
        raise InputError("registration needs at least one view")
    if mask_provider is not None:
        views = [v if v.masks else View(v.camera, v.color, v.depth_m, mask_provider.masks(v)) for v in views]
    rng = np.random.default_rng(config.seed)
    raw = [_view_cloud(v, config) for v in views]
    if sum(len(c) for c, _ in raw) == 0:
        raise InputError("no view has a depth reading in range; check depth.png and depth_scale")
    step = max(config.coarse_step, 1)
    lap("back-projection")
    names = [v.camera.name for v in views]
    alignment = align_views(names, [c.select(slice(None, None, step)) for c, _ in raw], config.alignment)
    clouds = [
        _transform(c, a.correction) if a.applied else c for (c, _), a in zip(raw, alignment, strict=True)
    ]
    pixels = [p for _, p in raw]
    lap("alignment")

    use_masks = config.use_masks and any(v.masks for v in views)
    seg = config.segmentation
    if use_masks:
        candidates, support_points = _mask_candidates(views, clouds, pixels, config.voxel_m, step)
        support = find_support_plane(support_points.voxel_downsample(seg.table_voxel_m), seg, config.seed)
    else:
        coarse = Cloud.concatenate([c.select(slice(None, None, step)) for c in clouds])
        support = find_support_plane(coarse.voxel_downsample(seg.table_voxel_m), seg, config.seed)
        if support is None:
            raise InputError(
                "no support plane (table) found, so objects cannot be segmented automatically; "
                "give masks in <camera>/masks/*.png"
            )
        fused = Cloud.concatenate(clouds)
        clusters = segment_tabletop(fused, support, seg, config.voxel_m, config.cleaning)
        candidates = [_Candidate("", c, (), cleaned=True) for c in clusters]
    lap("segmentation")

    objects: list[SceneObject] = []
    reports: list[ObjectReport] = []
    for cand in candidates:
        result = _fit_candidate(cand, support, config, rng, namer)
        if result is not None:
            objects.append(result[0])
            reports.append(result[1])
    lap("fitting")
    names = unique_names([o.name for o in objects])
    objects = [SceneObject(n, o.primitive, o.attributes) for n, o in zip(names, objects, strict=True)]
    reports = [
        ObjectReport(n, r.label, r.shape_source, r.points, r.cameras, r.fit, r.scores)
        for n, r in zip(names, reports, strict=True)
    ]
    if config.add_table and support is not None:
        table_name = unique_names([*names, "table"])[-1]
        table = support.table(config.segmentation.table_thickness_m, table_name)
        objects.insert(
            0,
            SceneObject(
                table_name, table, {"color": color_name(support.inliers.colors), "category": "table"}
            ),
        )
        reports.insert(0, ObjectReport(table_name, "", "support", len(support.inliers), (), None, {}))
    seconds = time.perf_counter() - started
    logger.info("registered %d objects in %.2f s", len(objects), seconds)
    return RegistrationResult(
        Scene(tuple(objects)),
        tuple(reports),
        tuple(alignment),
        support,
        "masks" if use_masks else "automatic",
        seconds,
        timings,
    )


def _fit_candidate(
    cand: _Candidate,
    support: SupportPlane | None,
    config: RegistrationConfig,
    rng: np.random.Generator,
    namer: Namer | None,
) -> tuple[SceneObject, ObjectReport] | None:
    cloud = cand.cloud if cand.cleaned else clean_object_cloud(cand.cloud, config.cleaning)
    if len(cloud) < config.segmentation.min_object_points:
        logger.info("dropped %s: %d points after cleaning", cand.label or "a cluster", len(cloud))
        return None
    label = parse_label(cand.label) if cand.label else None
    color = label.color if label is not None and label.color else color_name(cloud.colors)
    shape, source = None, "fit"
    if label is not None and label.shape and config.shape_by_label:
        shape, source = label.shape, "label"
    suggestion = namer.name(cloud, color) if namer is not None else None
    if suggestion is not None and suggestion.shape and shape is None:
        shape, source = suggestion.shape, "plugin"
    if shape is not None:
        fit = fit_shape(cloud.points, shape, support, config.fitting, rng)
        scores = {shape: fit.score}
    else:
        fit, fits = fit_best(cloud.points, support, config.fitting, rng)
        scores = {k: f.score for k, f in fits.items()}
    if label is not None:
        name = label.name
    elif suggestion is not None and suggestion.name:
        name = suggestion.name
    else:
        name = f"{color} {fit.primitive.shape}"
    attributes: dict[str, Any] = {"color": color}
    if label is not None and label.category:
        attributes["category"] = label.category
    obj = SceneObject(name, fit.primitive, attributes)
    return obj, ObjectReport(name, cand.label, source, len(cloud), cand.cameras, fit, scores)


def register_folder(
    folder: str | os.PathLike[str], config: RegistrationConfig | None = None, **plugins: Any
) -> RegistrationResult:
    """Read a views folder (``shared/contracts.md``) and register it."""
    config = config or RegistrationConfig()
    return register_views(load_views(folder, masks=config.use_masks), config, **plugins)
