"""ICP refinement of the cameras' extrinsic calibration against each other.

The first camera is the reference (the base frame is defined through its calibration). Every other
camera's cloud is aligned to the union of the clouds already aligned by point-to-plane ICP with the
paper's correspondence threshold of 0.02 m, starting from the given calibration (target normals by
Open3D). The correction ``T_corr`` (base -> base) updates the calibration as
``T_base_camera <- T_corr T_base_camera``.

Two cameras facing each other across a table share mostly the table top and the objects' tops, which
pin the height and the tilt between them but barely their horizontal offset and yaw: plain 6-DoF ICP
(Open3D's ``registration_icp``) slides along the table, by several millimetres with an exact
calibration and by centimetres in bad cases, and makes a good calibration worse. So each ICP step is
solved only in the directions the correspondences constrain (degeneracy-aware ICP, after Zhang et
al., ICRA 2016). With correspondences ``p_i -> q_i``, target normals ``n_i``, residuals
``r_i = n_i . (p_i - q_i)``, weights ``w_i``, weighted centroid ``c`` and RMS radius ``L``, a small
motion ``xi = (L omega, t)`` (a rotation about ``c``, then a shift) changes the residuals by ``J_i xi``:

    J_i = [ ((p_i - c) x n_i) / L,  n_i ],
    H = sum_i w_i J_i^T J_i / sum_i w_i   (6 x 6, dimensionless, eigenvalues in [0, 1]),
    g = sum_i w_i J_i^T r_i / sum_i w_i,

and the step is ``xi = -sum_k v_k (v_k . g) / lambda_k`` over the eigenpairs of ``H`` with
``lambda_k >= min_eigenvalue`` only. The weights ``w_i = 1 / (1 + (r_i / s)^2)`` (``s`` a quarter of
the threshold) soften wrong correspondences. A correction is applied only when enough of the camera's
points have a correspondence (``fitness``) and it stays within ``max_translation_m`` /
``max_rotation_deg``; every correction is reported either way.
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

__all__ = ["AlignmentConfig", "AlignmentReport", "align_views", "constrained_step"]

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
        max_translation_m, max_rotation_deg: largest correction applied (beyond the threshold ICP
            cannot have found correspondences that justify it).
        min_eigenvalue: directions of motion constrained less than this (eigenvalues of ``H``, between 0
            and 1) are left as calibrated.
    """

    enabled: bool = True
    threshold_m: float = 0.02
    voxel_m: float = 0.01
    normal_radius_m: float = 0.025
    max_iterations: int = 15
    min_fitness: float = 0.3
    max_translation_m: float = 0.02
    max_rotation_deg: float = 3.0
    min_eigenvalue: float = 0.05


@dataclass(frozen=True)
class AlignmentReport:
    """What ICP did to one camera.

    Attributes:
        camera: its name.
        correction: ``(4, 4)`` ``T_corr`` applied (identity for the reference camera, or when not applied).
        translation_m, rotation_deg: size of the correction ICP found: how far it moves the centroid
            of the camera's points (metres; a rotation about the far-away base origin would inflate
            the translation of ``T_corr`` itself) and its rotation angle.
        constrained: how many of the 6 directions of motion the overlap constrains (at the last step).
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
            "constrained_directions": self.constrained,
        }


def _reference(name: str) -> AlignmentReport:
    return AlignmentReport(name, np.eye(4), 0.0, 0.0, 1.0, 0.0, False, "reference camera")


def constrained_step(
    points: NDArray[np.float64],
    normals: NDArray[np.float64],
    residuals: NDArray[np.float64],
    min_eigenvalue: float,
    weights: NDArray[np.float64] | None = None,
) -> tuple[NDArray[np.float64], int]:
    """One Gauss-Newton step ``(4, 4)`` of point-to-plane ICP in the constrained directions only.

    Args:
        points: ``(N, 3)`` source points (base frame, metres).
        normals: ``(N, 3)`` unit normals of their target correspondences.
        residuals: ``(N,)`` signed point-to-plane distances ``n . (p - q)``, metres.
        min_eigenvalue: directions whose eigenvalue of ``H`` is below this are left alone.
        weights: ``(N,)`` optional correspondence weights.

    Returns:
        The rigid step and how many of the six directions it may move along (module docstring).
    """
    from gelato.perception.fitting import rotation_from_rotvec

    if points.shape[0] < 6:
        return np.eye(4), 0
    w = np.ones(points.shape[0]) if weights is None else weights
    c = (w @ points) / w.sum()
    L = max(float(np.sqrt((w @ np.sum((points - c) ** 2, axis=1)) / w.sum())), 1e-3)
    J = np.hstack([np.cross(points - c, normals) / L, normals])  # (N, 6)
    H = (J * w[:, None]).T @ J / w.sum()
    g = (J * w[:, None]).T @ residuals / w.sum()
    eigenvalues, V = np.linalg.eigh(H)
    keep = eigenvalues >= min_eigenvalue
    xi = -V[:, keep] @ ((V[:, keep].T @ g) / eigenvalues[keep])
    R = rotation_from_rotvec(xi[:3] / L)
    step = np.eye(4)
    step[:3, :3] = R
    step[:3, 3] = xi[3:] + c - R @ c  # p -> R (p - c) + c + t
    return step, int(keep.sum())


def _icp(
    source: NDArray[np.float64],
    target: NDArray[np.float64],
    normals: NDArray[np.float64],
    config: AlignmentConfig,
) -> tuple[NDArray[np.float64], float, float, int]:
    """Degeneracy-aware point-to-plane ICP: ``(T (4, 4), fitness, RMSE m, constrained directions)``."""
    from scipy.spatial import cKDTree

    tree = cKDTree(target)
    T = np.eye(4)
    constrained = 0
    scale = config.threshold_m / 4
    for iteration in range(config.max_iterations + 1):
        moved = transform_points(T, source)
        distance, index = tree.query(moved, distance_upper_bound=config.threshold_m)
        found = np.isfinite(distance)
        p, n = moved[found], normals[index[found]]
        r = np.einsum("ij,ij->i", p - target[index[found]], n)
        fitness = float(found.mean())
        rmse = float(np.sqrt(np.mean(r * r))) if r.size else 0.0
        if r.size < 6 or iteration == config.max_iterations:
            break
        step, constrained = constrained_step(p, n, r, config.min_eigenvalue, 1.0 / (1.0 + (r / scale) ** 2))
        T = step @ T
        translation, angle = _size_at(step, p.mean(axis=0))
        if translation < 1e-5 and angle < 1e-3:
            break
    return T, fitness, rmse, constrained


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
    target = clouds[0].voxel_downsample(config.voxel_m)
    for name, cloud in zip(names[1:], clouds[1:], strict=True):
        source = cloud.voxel_downsample(config.voxel_m)
        if len(source) < 10 or len(target) < 10:
            reports.append(AlignmentReport(name, np.eye(4), 0.0, 0.0, 0.0, 0.0, False, "too few points"))
            continue
        pcd = target.to_open3d()
        pcd.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=config.normal_radius_m, max_nn=30))
        T, fitness, rmse, constrained = _icp(source.points, target.points, np.asarray(pcd.normals), config)
        translation, rotation = _size_at(T, source.points.mean(axis=0))
        reason = ""
        if fitness < config.min_fitness:
            reason = f"overlap too small (fitness {fitness:.2f} < {config.min_fitness})"
        elif translation > config.max_translation_m or rotation > config.max_rotation_deg:
            reason = f"correction too large ({translation * 1000:.1f} mm, {rotation:.2f} deg)"
        applied = not reason
        correction = T if applied else np.eye(4)
        reports.append(
            AlignmentReport(
                name, correction, translation, rotation, fitness, rmse, applied, reason, constrained
            )
        )
        logger.info(
            "ICP %s: %.1f mm, %.2f deg, %d/6 directions, fitness %.2f%s",
            name,
            translation * 1000,
            rotation,
            constrained,
            fitness,
            "" if applied else f" (not applied: {reason})",
        )
        target = Cloud.concatenate(
            [target, Cloud(transform_points(correction, source.points), source.colors)]
        )
    return reports


def _size_at(T: NDArray[np.float64], point: NDArray[np.float64]) -> tuple[float, float]:
    """``(|T p - p|, rotation angle in degrees)`` of a rigid ``T`` (4, 4) at ``point`` (3,)."""
    _, angle = rigid_correction(T)
    return float(np.linalg.norm(T[:3, :3] @ point + T[:3, 3] - point)), angle
