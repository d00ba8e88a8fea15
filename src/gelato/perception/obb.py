"""Oriented bounding boxes of point clouds: the paper's OBB step, and the start of every fit.

Two kinds: a box aligned with the support plane (its z axis the plane normal, its footprint the
minimum-area rectangle of the points seen from above, its bottom on the plane: right for objects that
stand on a table), and the PCA box of free-standing clouds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gelato.geometry import Cuboid, Pose, quaternion_xyzw_from_matrix

__all__ = [
    "OrientedBox",
    "box_closest_to_identity",
    "box_symmetries",
    "min_area_rectangle",
    "pca_box",
    "plane_basis",
    "support_aligned_box",
]

FloatArray = NDArray[np.float64]

#: No box edge is reported shorter than this (a flat patch still has a thickness), metres.
MIN_EXTENT_M = 0.002


@dataclass(frozen=True)
class OrientedBox:
    """A box in the base frame.

    Attributes:
        center: ``(3,)`` metres.
        R: ``(3, 3)`` rotation whose columns are the box axes in the base frame (det +1).
        extents: ``(3,)`` full edge lengths along those axes, metres.
    """

    center: NDArray[np.float64]
    R: NDArray[np.float64]
    extents: NDArray[np.float64]

    def to_cuboid(self, name: str = "") -> Cuboid:
        """The box as a cuboid, described by the rotation closest to the identity."""
        R, extents = box_closest_to_identity(self.R, self.extents)
        pose = Pose(position=self.center, quaternion_xyzw=quaternion_xyzw_from_matrix(R))
        lx, ly, lz = np.maximum(extents, MIN_EXTENT_M).tolist()
        return Cuboid(size=(lx, ly, lz), pose=pose, name=name)


def box_symmetries() -> list[tuple[FloatArray, NDArray[np.int64]]]:
    """The 24 proper signed permutations ``G`` (``(3, 3)``) with the axis order each one applies."""
    import itertools

    out = []
    for perm in itertools.permutations(range(3)):
        for signs in itertools.product((1.0, -1.0), repeat=3):
            G = np.zeros((3, 3))
            for col, (row, sign) in enumerate(zip(perm, signs, strict=True)):
                G[row, col] = sign
            if np.linalg.det(G) > 0:
                out.append((G, np.asarray(perm, dtype=np.int64)))
    return out


def box_closest_to_identity(R: FloatArray, sizes: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The same box described by the rotation closest to the identity (and its sizes in that order)."""
    best = max(box_symmetries(), key=lambda gp: float(np.trace(R @ gp[0])))
    G, perm = best
    return R @ G, sizes[perm]


def plane_basis(normal: NDArray[np.float64]) -> NDArray[np.float64]:
    """``(3, 3)`` right-handed basis ``[e1, e2, n]`` (columns) with ``e1`` as close to base x as possible."""
    n = normal / np.linalg.norm(normal)
    ref = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = ref - (ref @ n) * n
    e1 /= np.linalg.norm(e1)
    return np.column_stack([e1, np.cross(n, e1), n])


def min_area_rectangle(
    xy: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Smallest-area rectangle holding 2-D points ``(N, 2)``.

    One side of the optimal rectangle lies along an edge of the convex hull, so every hull edge
    direction is tried (rotating calipers, vectorised).

    Returns:
        ``center (2,)``, ``axes (2, 2)`` (columns: unit side directions, right-handed) and
        ``extents (2,)`` side lengths, the first the longer.
    """
    from scipy.spatial import ConvexHull, QhullError

    pts = np.asarray(xy, dtype=np.float64)
    try:
        hull = pts[ConvexHull(pts).vertices]
    except (QhullError, ValueError):  # fewer than 3 points, or all on a line
        hull = pts
    if hull.shape[0] < 2:
        c = hull.mean(axis=0) if hull.size else np.zeros(2)
        return c, np.eye(2), np.zeros(2)
    edges = np.roll(hull, -1, axis=0) - hull
    angles = np.unique(np.mod(np.arctan2(edges[:, 1], edges[:, 0]), np.pi / 2))
    u = np.stack([np.cos(angles), np.sin(angles)], axis=1)  # (A, 2)
    v = np.stack([-u[:, 1], u[:, 0]], axis=1)
    pu = hull @ u.T  # (H, A)
    pv = hull @ v.T
    area = np.ptp(pu, axis=0) * np.ptp(pv, axis=0)
    k = int(np.argmin(area))
    a, b = u[k], v[k]
    ext = np.array([np.ptp(pu[:, k]), np.ptp(pv[:, k])])
    center = a * (pu[:, k].max() + pu[:, k].min()) / 2 + b * (pv[:, k].max() + pv[:, k].min()) / 2
    if ext[1] > ext[0]:
        a, b, ext = b, -a, ext[::-1]
    return center, np.column_stack([a, b]), ext


def support_aligned_box(
    points: NDArray[np.float64], normal: NDArray[np.float64], offset_m: float, *, to_plane: bool = True
) -> OrientedBox:
    """The box of points ``(N, 3)`` standing on the plane ``normal . p = offset_m``.

    Its z axis is ``normal``; its footprint the minimum-area rectangle of the points projected on the
    plane; it spans heights from the plane (``to_plane``, the hidden bottom of a standing object) or
    from the lowest point, up to the highest point.
    """
    B = plane_basis(normal)
    local = np.einsum("nj,ji->ni", points, B)  # (e1, e2, height + offset)
    height = local[:, 2] - offset_m
    center_2d, axes_2d, ext_2d = min_area_rectangle(local[:, :2])
    low = 0.0 if to_plane else float(height.min())
    high = float(height.max())
    e1 = B[:, :2] @ axes_2d[:, 0]
    e2 = B[:, :2] @ axes_2d[:, 1]
    R = np.column_stack([e1, e2, B[:, 2]])
    center = B[:, :2] @ center_2d + B[:, 2] * (offset_m + (low + high) / 2)
    return OrientedBox(center, R, np.array([ext_2d[0], ext_2d[1], high - low]))


def pca_box(points: NDArray[np.float64]) -> OrientedBox:
    """The box of points ``(N, 3)`` along their principal axes (largest variance first)."""
    mean = points.mean(axis=0)
    centred = points - mean
    _, vectors = np.linalg.eigh(centred.T @ centred)
    R = vectors[:, ::-1].copy()  # largest variance first
    if np.linalg.det(R) < 0:
        R[:, 2] *= -1
    local = centred @ R
    lo, hi = local.min(axis=0), local.max(axis=0)
    return OrientedBox(mean + R @ ((lo + hi) / 2), R, hi - lo)
