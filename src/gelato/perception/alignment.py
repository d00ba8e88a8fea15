"""ICP refinement of the cameras' extrinsic calibration against each other.

The first camera is the reference (the base frame is defined through its calibration). Every other
camera's cloud is aligned to the union of the clouds already aligned by point-to-plane ICP (Open3D,
correspondence threshold 0.02 m as in the paper), starting from the given calibration. The correction
``T_corr`` (base -> base) updates the calibration as ``T_base_camera <- T_corr T_base_camera``.

Two cameras facing each other across a table share mostly the table top and the objects' tops, which
pin the height and the tilt between them but barely their horizontal offset: plain ICP then slides by
millimetres along the table and makes a good calibration worse. So the correction is restricted to the
directions the correspondences constrain (degeneracy-aware ICP, after Zhang et al., ICRA 2016). With
the correspondences' target normals ``n_i`` at points ``p_i`` (centroid ``c``, RMS radius ``L``), a
small motion ``xi = (L omega, t)`` moves each residual by ``J_i xi`` with

    J_i = [ ((p_i - c) x n_i) / L,  n_i ],      H = mean_i J_i^T J_i   (6 x 6, dimensionless),

and the components of ``xi`` along eigenvectors of ``H`` with eigenvalue below ``min_eigenvalue`` are
dropped. A correction is applied only when ICP found enough overlap (``fitness``, the share of source
points with a correspondence) and stays within ``max_translation_m`` / ``max_rotation_deg``; every
correction is reported either way.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.perception._deps import require_open3d
from gelato.perception.cameras import rigid_correction, transform_points
from gelato.perception.clouds import Cloud

__all__ = ["AlignmentConfig", "AlignmentReport", "align_views"]

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class AlignmentConfig:
    """Options of the ICP refinement (metres, degrees).

    Attributes:
        enabled: run ICP at all (off: trust the calibration as given).
        threshold_m: largest correspondence distance (the paper: 0.02 m).
        voxel_m: grid the clouds are reduced to before ICP.
        normal_radius_m: neighbourhood radius of the target normals.
        max_iterations: ICP iterations.
        min_fitness: least share of source points with a correspondence for a correction to apply.
        max_translation_m, max_rotation_deg: largest correction applied.
        min_eigenvalue: directions of motion constrained less than this (eigenvalues of ``H``, between 0
            and 1) are left as calibrated.
    """

    enabled: bool = True
    threshold_m: float = 0.02
    voxel_m: float = 0.015
    normal_radius_m: float = 0.035
    max_iterations: int = 15
    min_fitness: float = 0.3
    max_translation_m: float = 0.05
    max_rotation_deg: float = 5.0
    min_eigenvalue: float = 0.05


@dataclass(frozen=True)
class AlignmentReport:
    """What ICP did to one camera.

    Attributes:
        camera: its name.
        correction: ``(4, 4)`` ``T_corr`` applied: ICP's, restricted to the constrained directions
            (identity for the reference camera, or when not applied).
        translation_m, rotation_deg: size of that correction: how far it moves the centroid of the
            camera's points (metres; a rotation about the far-away base origin would inflate the
            translation of ``T_corr`` itself) and its rotation angle.
        icp_translation_m, icp_rotation_deg: the same for the unrestricted ICP result.
        constrained: how many of the 6 directions of motion the overlap constrains.
        fitness: share of its points with a correspondence within the threshold.
        rmse_m: RMS distance of those correspondences after ICP.
        applied: whether the correction was applied.
        reason: why it was not (empty when applied or for the reference).
    """

    camera: str
    correction: NDArray[np.float64]
    translation_m: float
    rotation_deg: float
    fitness: float
    rmse_m: float
    applied: bool
    reason: str = ""
    icp_translation_m: float = 0.0
    icp_rotation_deg: float = 0.0
    constrained: int = 0

    def to_dict(self) -> dict[str, Any]:
        return {
            "camera": self.camera,
            "correction": self.correction.tolist(),
            "translation_m": self.translation_m,
            "rotation_deg": self.rotation_deg,
            "fitness": self.fitness,
            "rmse_m": self.rmse_m,
            "applied": self.applied,
            "reason": self.reason,
            "icp_translation_m": self.icp_translation_m,
            "icp_rotation_deg": self.icp_rotation_deg,
            "constrained_directions": self.constrained,
        }


def _reference(name: str) -> AlignmentReport:
    return AlignmentReport(name, np.eye(4), 0.0, 0.0, 1.0, 0.0, False, "reference camera")


def restrict_to_constrained(
    T: NDArray[np.float64], points: NDArray[np.float64], normals: NDArray[np.float64], min_eigenvalue: float
) -> tuple[NDArray[np.float64], int]:
    """The part of a small rigid correction ``T`` (4, 4) that correspondences ``(N, 3)`` constrain.

    See the module docstring for ``H``; returns the restricted correction and how many of the six
    directions were kept.
    """
    from scipy.spatial.transform import Rotation

    if points.shape[0] < 6:
        return np.eye(4), 0
    c = points.mean(axis=0)
    L = max(float(np.sqrt(np.mean(np.sum((points - c) ** 2, axis=1)))), 1e-3)
    J = np.hstack([np.cross(points - c, normals) / L, normals])  # (N, 6)
    H = J.T @ J / points.shape[0]
    eigenvalues, V = np.linalg.eigh(H)
    keep = eigenvalues >= min_eigenvalue
    omega = Rotation.from_matrix(T[:3, :3]).as_rotvec()
    t_about_c = T[:3, :3] @ c + T[:3, 3] - c  # the same motion written as a rotation about c, then t
    xi = np.concatenate([L * omega, t_about_c])
    xi = V @ (keep * (V.T @ xi))
    R = Rotation.from_rotvec(xi[:3] / L).as_matrix()
    out = np.eye(4)
    out[:3, :3] = R
    out[:3, 3] = xi[3:] + c - R @ c
    return out, int(keep.sum())


def align_views(names: list[str], clouds: list[Cloud], config: AlignmentConfig) -> list[AlignmentReport]:
    """ICP corrections for each camera's cloud ``(base frame, as calibrated)``; the first is the reference."""
    if not names:
        return []
    reports = [_reference(names[0])]
    if not config.enabled or len(clouds) < 2:
        reports += [
            AlignmentReport(n, np.eye(4), 0.0, 0.0, 0.0, 0.0, False, "ICP disabled") for n in names[1:]
        ]
        return reports
    o3d = require_open3d("ICP alignment")
    reg = o3d.pipelines.registration
    target = clouds[0].voxel_downsample(config.voxel_m).to_open3d()
    for name, cloud in zip(names[1:], clouds[1:], strict=True):
        source = cloud.voxel_downsample(config.voxel_m).to_open3d()
        if len(source.points) < 10 or len(target.points) < 10:
            reports.append(AlignmentReport(name, np.eye(4), 0.0, 0.0, 0.0, 0.0, False, "too few points"))
            continue
        target.estimate_normals(
            o3d.geometry.KDTreeSearchParamHybrid(radius=config.normal_radius_m, max_nn=30)
        )
        result = reg.registration_icp(
            source,
            target,
            config.threshold_m,
            np.eye(4),
            reg.TransformationEstimationPointToPlane(),
            reg.ICPConvergenceCriteria(max_iteration=config.max_iterations),
        )
        T_icp = np.asarray(result.transformation, dtype=np.float64).copy()
        centroid = np.asarray(source.points).mean(axis=0)
        icp_translation, icp_rotation = _size_at(T_icp, centroid)
        T, constrained = _constrained_part(T_icp, source, target, config)
        translation, rotation = _size_at(T, centroid)
        reason = ""
        if result.fitness < config.min_fitness:
            reason = f"overlap too small (fitness {result.fitness:.2f} < {config.min_fitness})"
        elif translation > config.max_translation_m or rotation > config.max_rotation_deg:
            reason = f"correction too large ({translation * 1000:.1f} mm, {rotation:.2f} deg)"
        applied = not reason
        if not applied:
            T, translation, rotation = np.eye(4), 0.0, 0.0
        reports.append(
            AlignmentReport(
                name,
                T,
                translation,
                rotation,
                float(result.fitness),
                float(result.inlier_rmse),
                applied,
                reason,
                icp_translation,
                icp_rotation,
                constrained,
            )
        )
        logger.info(
            "ICP %s: %.1f mm, %.2f deg, fitness %.2f%s",
            name,
            translation * 1000,
            rotation,
            result.fitness,
            "" if applied else f" (not applied: {reason})",
        )
        if applied:
            source.transform(T)
        target += source
    return reports


def _size_at(T: NDArray[np.float64], point: NDArray[np.float64]) -> tuple[float, float]:
    """``(|T p - p|, rotation angle in degrees)`` of a rigid ``T`` (4, 4) at ``point`` (3,)."""
    _, angle = rigid_correction(T)
    return float(np.linalg.norm(T[:3, :3] @ point + T[:3, 3] - point)), angle


def _constrained_part(
    T_icp: NDArray[np.float64], source: Any, target: Any, config: AlignmentConfig
) -> tuple[NDArray[np.float64], int]:
    from scipy.spatial import cKDTree

    src = transform_points(T_icp, np.asarray(source.points))
    tgt = np.asarray(target.points)
    distance, index = cKDTree(tgt).query(src, distance_upper_bound=config.threshold_m)
    found = np.isfinite(distance)
    points, normals = tgt[index[found]], np.asarray(target.normals)[index[found]]
    return restrict_to_constrained(T_icp, points, normals, config.min_eigenvalue)
