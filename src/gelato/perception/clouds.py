"""Coloured point clouds and the cleaning steps of the paper: statistical outliers, then DBSCAN.

Every length is in metres. :class:`CleaningConfig` holds gelato's defaults, chosen for a 4 mm
voxel grid on tabletop objects; :meth:`CleaningConfig.paper` gives the values of the paper's real-world
set-up (20 neighbours / 1.0 sigma, DBSCAN radius 0.15 m / 15 points).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.perception._deps import require_open3d

__all__ = ["CleaningConfig", "Cloud", "clean_object_cloud", "dbscan_labels", "remove_statistical_outliers"]


@dataclass(frozen=True)
class Cloud:
    """Points with colours, in the base frame.

    Attributes:
        points: ``(N, 3)`` float64 metres.
        colors: ``(N, 3)`` uint8 RGB.
    """

    points: NDArray[np.float64]
    colors: NDArray[np.uint8]

    def __len__(self) -> int:
        return int(self.points.shape[0])

    @classmethod
    def empty(cls) -> Cloud:
        return cls(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.uint8))

    @classmethod
    def concatenate(cls, clouds: list[Cloud]) -> Cloud:
        if not clouds:
            return cls.empty()
        return cls(np.vstack([c.points for c in clouds]), np.vstack([c.colors for c in clouds]))

    def select(self, index: NDArray[Any] | slice) -> Cloud:
        """The points at ``index`` (integer indices, a boolean mask or a slice)."""
        return Cloud(self.points[index], self.colors[index])

    def to_open3d(self) -> Any:
        o3d = require_open3d()
        pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(self.points))
        pcd.colors = o3d.utility.Vector3dVector(self.colors.astype(np.float64) / 255.0)
        return pcd

    @classmethod
    def from_open3d(cls, pcd: Any) -> Cloud:
        colors = np.asarray(pcd.colors) if pcd.has_colors() else np.zeros((len(pcd.points), 3))
        return cls(np.asarray(pcd.points).copy(), np.clip(np.rint(colors * 255.0), 0, 255).astype(np.uint8))

    def voxel_downsample(self, voxel_m: float) -> Cloud:
        """One point per occupied cube of edge ``voxel_m`` (the mean of its points and colours).

        The result is ordered by cube (x-major), so it does not depend on the input's order or on
        thread scheduling: registration is repeatable.
        """
        if len(self) == 0 or voxel_m <= 0:
            return self
        cells = np.floor(self.points / voxel_m).astype(np.int64)
        cells -= cells.min(axis=0)
        span = cells.max(axis=0) + 1
        keys = (cells[:, 0] * span[1] + cells[:, 1]) * span[2] + cells[:, 2]
        _, inverse, counts = np.unique(keys, return_inverse=True, return_counts=True)
        inverse = inverse.reshape(-1)

        def mean(values: NDArray[Any]) -> NDArray[np.float64]:
            sums = np.stack([np.bincount(inverse, weights=values[:, k]) for k in range(3)], axis=1)
            return sums / counts[:, None]

        colors = np.clip(np.rint(mean(self.colors.astype(np.float64))), 0, 255).astype(np.uint8)
        return Cloud(mean(self.points), colors)


@dataclass(frozen=True)
class CleaningConfig:
    """How one object's fused cloud is cleaned before fitting.

    Attributes:
        outlier_neighbors: neighbours of the statistical outlier test (a point is dropped when its mean
            distance to them exceeds the cloud's mean by ``outlier_std_ratio`` standard deviations).
        outlier_std_ratio: the cut-off in standard deviations.
        dbscan_eps_m: DBSCAN neighbourhood radius, metres; only the largest cluster is kept.
        dbscan_min_points: DBSCAN core-point threshold.
    """

    outlier_neighbors: int = 20
    outlier_std_ratio: float = 2.0
    dbscan_eps_m: float = 0.015
    dbscan_min_points: int = 10

    @classmethod
    def paper(cls) -> CleaningConfig:
        """The paper's real-world values: 20 neighbours / 1.0 sigma; DBSCAN 0.15 m / 15 points."""
        return cls(outlier_neighbors=20, outlier_std_ratio=1.0, dbscan_eps_m=0.15, dbscan_min_points=15)


def remove_statistical_outliers(cloud: Cloud, neighbors: int, std_ratio: float) -> Cloud:
    """Drop points whose mean distance to their ``neighbors`` nearest exceeds mean + ``std_ratio`` sigma."""
    if len(cloud) <= neighbors:
        return cloud
    _, kept = cloud.to_open3d().remove_statistical_outlier(nb_neighbors=neighbors, std_ratio=std_ratio)
    return cloud.select(np.asarray(kept, dtype=np.int64))


def dbscan_labels(cloud: Cloud, eps_m: float, min_points: int) -> NDArray[np.int64]:
    """DBSCAN cluster index ``(N,)`` of each point (-1 = noise)."""
    if len(cloud) == 0:
        return np.zeros(0, dtype=np.int64)
    o3d = require_open3d()
    with o3d.utility.VerbosityContextManager(o3d.utility.VerbosityLevel.Error):
        labels = cloud.to_open3d().cluster_dbscan(eps=eps_m, min_points=min_points, print_progress=False)
    return np.asarray(labels, dtype=np.int64)


def clean_object_cloud(cloud: Cloud, config: CleaningConfig) -> Cloud:
    """Statistical outlier removal, then the largest DBSCAN cluster (the paper's two cleaning steps)."""
    cloud = remove_statistical_outliers(cloud, config.outlier_neighbors, config.outlier_std_ratio)
    labels = dbscan_labels(cloud, config.dbscan_eps_m, config.dbscan_min_points)
    if labels.size == 0 or labels.max() < 0:
        return cloud if labels.size == 0 else Cloud.empty()
    largest = int(np.argmax(np.bincount(labels[labels >= 0])))
    return cloud.select(labels == largest)
