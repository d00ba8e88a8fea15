"""Automatic tabletop segmentation: the support plane by RANSAC, then clusters of what stands on it.

1. RANSAC finds the largest plane whose normal is within ``max_tilt_deg`` of ``up_base`` (walls and
   box sides are skipped); its normal is turned to point up.
2. The plane's inliers, cleaned by DBSCAN on a coarse grid, give the table: the minimum-area rectangle
   of the seen top, extruded ``table_thickness_m`` downwards (a cuboid, so that paths through the table
   count as collisions; only the top is ever seen).
3. Points between ``min_height_m`` and ``max_height_m`` above the plane, over the table's rectangle,
   are clustered by DBSCAN with radius ``cluster_eps_m``: one cluster per object. Objects closer than
   that radius to each other merge (then give masks).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gelato.geometry import Cuboid
from gelato.perception.clouds import CleaningConfig, Cloud, dbscan_labels, remove_statistical_outliers
from gelato.perception.obb import OrientedBox, support_aligned_box

__all__ = ["SegmentationConfig", "SupportPlane", "find_support_plane", "segment_tabletop"]

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class SegmentationConfig:
    """Options of the support plane and of the automatic tabletop segmentation (metres, degrees).

    Attributes:
        up_base: ``(3,)`` the up direction of the base frame (the support's normal is near it).
        max_tilt_deg: largest angle between a support plane's normal and ``up_base``.
        plane_distance_m: RANSAC inlier distance (a few sensor sigmas at working range).
        plane_iterations: RANSAC iterations.
        plane_attempts: planes tried (largest first) before giving up on finding a support.
        min_plane_points: fewest inliers a support plane may have.
        table_voxel_m: grid of the inliers when finding the table's extent.
        table_thickness_m: thickness given to the table cuboid below its seen top.
        min_height_m: points closer than this to the plane belong to it, not to an object.
        max_height_m: points higher than this above the plane are ignored.
        footprint_margin_m: how far beyond the table's rectangle object points may lie.
        cluster_eps_m: DBSCAN radius separating objects.
        cluster_min_points: DBSCAN core-point threshold; smaller clusters are dropped.
        min_object_points: fewest points an object needs to be fitted.
        min_object_height_m: a cluster whose highest point is lower than this above the plane is sensor
            noise (far readings of the table scatter by several millimetres), not an object.
    """

    up_base: tuple[float, float, float] = (0.0, 0.0, 1.0)
    max_tilt_deg: float = 30.0
    plane_distance_m: float = 0.006
    plane_iterations: int = 500
    plane_attempts: int = 3
    min_plane_points: int = 500
    table_voxel_m: float = 0.01
    table_thickness_m: float = 0.04
    min_height_m: float = 0.008
    max_height_m: float = 0.6
    footprint_margin_m: float = 0.02
    cluster_eps_m: float = 0.012
    cluster_min_points: int = 10
    min_object_points: int = 50
    min_object_height_m: float = 0.012


@dataclass(frozen=True)
class SupportPlane:
    """The plane ``normal . p = offset_m`` everything stands on, and the table's seen rectangle.

    Attributes:
        normal: ``(3,)`` unit normal pointing up (base frame).
        offset_m: plane offset, metres.
        box: the seen top as a flat box (its z axis ``normal``; zero thickness).
        inliers: the plane's points (cleaned).
    """

    normal: NDArray[np.float64]
    offset_m: float
    box: OrientedBox
    inliers: Cloud

    def height(self, points: NDArray[np.float64]) -> NDArray[np.float64]:
        """Signed height ``(N,)`` of points ``(N, 3)`` above the plane, metres."""
        return points @ self.normal - self.offset_m

    def over_footprint(self, points: NDArray[np.float64], margin_m: float) -> NDArray[np.bool_]:
        """Whether each point ``(N, 3)`` lies over the table's rectangle grown by ``margin_m``."""
        local = np.einsum("nj,ji->ni", points - self.box.center, self.box.R)
        half = self.box.extents[:2] / 2 + margin_m
        return np.all(np.abs(local[:, :2]) <= half, axis=1)

    def table(self, thickness_m: float, name: str = "table") -> Cuboid:
        """The table as a cuboid: the seen top rectangle, ``thickness_m`` thick, top face on the plane."""
        center = self.box.center - self.normal * (thickness_m / 2)
        extents = np.array([self.box.extents[0], self.box.extents[1], thickness_m])
        return OrientedBox(center, self.box.R, extents).to_cuboid(name)


def find_support_plane(cloud: Cloud, config: SegmentationConfig, seed: int = 0) -> SupportPlane | None:
    """The support plane of a fused cloud (base frame), or None when no near-horizontal plane is found."""
    from gelato.perception._deps import require_open3d

    o3d = require_open3d()
    o3d.utility.random.seed(seed)
    up = np.asarray(config.up_base, dtype=np.float64)
    up /= np.linalg.norm(up)
    remaining = np.arange(len(cloud))
    for _ in range(config.plane_attempts):
        if remaining.size < max(config.min_plane_points, 3):
            return None
        pcd = cloud.select(remaining).to_open3d()
        model, inliers = pcd.segment_plane(
            distance_threshold=config.plane_distance_m, ransac_n=3, num_iterations=config.plane_iterations
        )
        inliers = np.asarray(inliers, dtype=np.int64)
        if inliers.size < config.min_plane_points:
            return None
        normal = np.asarray(model[:3], dtype=np.float64)
        scale = float(np.linalg.norm(normal))
        normal, offset = normal / scale, -float(model[3]) / scale
        if normal @ up < 0:
            normal, offset = -normal, -offset
        if np.degrees(np.arccos(np.clip(normal @ up, -1.0, 1.0))) <= config.max_tilt_deg:
            candidates = cloud.select(remaining)
            normal, offset, inside = _refine_plane(candidates.points, normal, offset, config.plane_distance_m)
            return _support(candidates.select(inside), normal, offset, config)
        logger.info("skipped a plane tilted away from up (normal %s)", np.round(normal, 3))
        remaining = np.delete(remaining, inliers)
    return None


def _refine_plane(
    points: NDArray[np.float64],
    normal: NDArray[np.float64],
    offset: float,
    distance_m: float,
    rounds: int = 3,
) -> tuple[NDArray[np.float64], float, NDArray[np.bool_]]:
    """Least-squares plane of the points within ``distance_m`` of the plane, repeated ``rounds`` times.

    RANSAC's model comes from three points and its inliers from one random draw (multi-threaded, so
    not repeatable); refitting to every point near the plane makes the result depend on the data only.
    """
    inside = np.abs(points @ normal - offset) <= distance_m
    for _ in range(rounds):
        centroid = points[inside].mean(axis=0)
        centred = points[inside] - centroid
        _, vectors = np.linalg.eigh(np.einsum("ni,nj->ij", centred, centred))  # not SVD: see transform_points
        normal = vectors[:, 0] if vectors[:, 0] @ normal > 0 else -vectors[:, 0]
        offset = float(normal @ centroid)
        inside = np.abs(points @ normal - offset) <= distance_m
    return normal, offset, inside


def _support(
    inliers: Cloud, normal: NDArray[np.float64], offset: float, config: SegmentationConfig
) -> SupportPlane:
    coarse = inliers.voxel_downsample(config.table_voxel_m)
    labels = dbscan_labels(coarse, 2.5 * config.table_voxel_m, 4)
    if labels.size and labels.max() >= 0:
        coarse = coarse.select(labels == int(np.argmax(np.bincount(labels[labels >= 0]))))
    box = support_aligned_box(coarse.points, normal, offset, to_plane=False)
    flat = OrientedBox(
        box.center - normal * (box.center @ normal - offset),
        box.R,
        np.array([box.extents[0], box.extents[1], 0.0]),
    )
    return SupportPlane(normal, offset, flat, inliers)


def segment_tabletop(
    cloud: Cloud,
    plane: SupportPlane,
    config: SegmentationConfig,
    voxel_m: float = 0.0,
    cleaning: CleaningConfig | None = None,
) -> list[Cloud]:
    """Clusters (one Cloud per object) of the points standing on the support plane, largest first.

    The points above the plane are reduced to a ``voxel_m`` grid (the table's many points never are)
    and, with ``cleaning``, rid of statistical outliers before DBSCAN clusters them: the paper's two
    cleaning steps, with DBSCAN doing the segmentation too (so ``cleaning.dbscan_*`` is not used).
    """
    height = plane.height(cloud.points)
    above = cloud.select((height > config.min_height_m) & (height < config.max_height_m))
    above = above.select(plane.over_footprint(above.points, config.footprint_margin_m)).voxel_downsample(
        voxel_m
    )
    if cleaning is not None:
        above = remove_statistical_outliers(above, cleaning.outlier_neighbors, cleaning.outlier_std_ratio)
    labels = dbscan_labels(above, config.cluster_eps_m, config.cluster_min_points)
    if labels.size == 0 or labels.max() < 0:
        return []
    counts = np.bincount(labels[labels >= 0])
    clusters = []
    for k in np.argsort(-counts):
        if counts[k] < config.min_object_points:
            break
        cluster = above.select(labels == k)
        if float(plane.height(cluster.points).max()) >= config.min_object_height_m:
            clusters.append(cluster)
    return clusters
