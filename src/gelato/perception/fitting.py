"""Primitive fitting to one object's cloud: least squares on the primitive's exact signed distance.

The cameras see only part of each object, so the bounding box of the seen points is biased (a
cylinder's half-seen side gives a box shifted towards the cameras and too narrow). Instead the
primitive ``P(theta)`` is fitted to the *surface* points by robust non-linear least squares,

    min_theta  sum_i rho( sd_P(theta)(p_i)^2 ),       rho = soft-L1 with scale ``f_scale_m``,

with ``sd`` the exact signed distance of :mod:`gelato.geometry` (compiled kernels), started from the
oriented bounding box and solved by :func:`gelato.perception.solver.robust_least_squares`. For an
object resting on the support plane, contact is built into the
parameters: only the centre's two in-plane coordinates are free and its height above the plane is the
primitive's own extent below its centre along the plane normal ``n`` (``e(theta)``), so the unseen
bottom sits exactly on the table:

    c = B2 c2 + n (d + e(theta)),   e = r (sphere), sum_i |n . R_i| s_i / 2 (cuboid),
    e = |n . a| h / 2 + r sqrt(1 - (n . a)^2) (cylinder), ...

Orientation is ``R = R0 exp([omega]_x)``: three angles for a box, two for an axial shape (a turn about
its own axis changes nothing). Sizes are fitted as logarithms, so they stay positive.

Automatic shape choice compares the fits by ``score = rms (1 + complexity_penalty k)``, with ``rms``
the root-mean-square distance of the points to the fitted surface (each clipped at ``truncate_m``) and
``k`` the shape's number of parameters (sphere 4, cylinder / cone / capsule 7, cuboid 9).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gelato.errors import InputError
from gelato.geometry import SHAPES, Pose, Primitive, kernels, quaternion_xyzw_from_matrix
from gelato.perception.obb import OrientedBox, box_closest_to_identity, pca_box, support_aligned_box
from gelato.perception.segmentation import SupportPlane
from gelato.perception.solver import robust_least_squares

__all__ = ["Fit", "FittingConfig", "fit_best", "fit_shape", "resting_on", "rotation_from_rotvec"]

FloatArray = NDArray[np.float64]
#: sizes are fitted as logarithms, kept within [0.1 mm, 20 m] so that a wild trial step stays finite
_LOG_SIZE_MIN, _LOG_SIZE_MAX = float(np.log(1e-4)), float(np.log(20.0))


@dataclass(frozen=True)
class FittingConfig:
    """Options of the primitive fit (metres).

    Attributes:
        shapes: candidates of the automatic choice (when no label names the shape).
        complexity_penalty: relative score increase per parameter (see the module docstring).
        max_points: points used by the optimiser (a seeded random subset of larger clouds).
        f_scale_m: residual scale of the soft-L1 loss: points farther off count less than quadratically.
        truncate_m: distance at which a point's residual is clipped in the selection score.
        support_gap_m: an object whose lowest seen point is at most this above the support plane rests
            on it (and gets the contact parametrisation).
        max_evaluations: budget of residual evaluations per start.
        refine: run the least-squares fit; False keeps the primitive read off the bounding box (the
            paper's OBB -> primitive step, kept as the benchmark's baseline).
    """

    shapes: tuple[str, ...] = ("sphere", "cylinder", "cone", "cuboid")
    complexity_penalty: float = 0.05
    max_points: int = 600
    f_scale_m: float = 0.003
    truncate_m: float = 0.01
    support_gap_m: float = 0.03
    max_evaluations: int = 150
    refine: bool = True


@dataclass(frozen=True)
class Fit:
    """One fitted primitive and how well it explains the points.

    Attributes:
        primitive: the fit, base frame.
        rms_m: clipped root-mean-square signed distance of all the object's points, metres.
        score: ``rms_m (1 + complexity_penalty k)``; lower is better.
        resting: whether the contact parametrisation was used.
        box: the oriented bounding box the fit started from.
    """

    primitive: Primitive
    rms_m: float
    score: float
    resting: bool
    box: OrientedBox


def rotation_from_rotvec(omega: FloatArray) -> FloatArray:
    """``(3, 3)`` rotation ``exp([omega]_x)`` (Rodrigues): angle ``|omega|`` about ``omega / |omega|``."""
    theta = float(np.sqrt(omega @ omega))
    K = np.array([[0.0, -omega[2], omega[1]], [omega[2], 0.0, -omega[0]], [-omega[1], omega[0], 0.0]])
    if theta < 1e-12:
        return np.eye(3) + K
    return np.eye(3) + (np.sin(theta) / theta) * K + ((1.0 - np.cos(theta)) / theta**2) * (K @ K)


# -- per-shape parametrisation: the one table of that dispatch ----------------------------------------
def _axial_cos(R: FloatArray, n: FloatArray) -> tuple[float, float]:
    c = float(np.clip(R[:, 2] @ n, -1.0, 1.0))
    return c, float(np.sqrt(max(0.0, 1.0 - c * c)))


def _cone_extent(R: FloatArray, d: FloatArray, n: FloatArray) -> float:
    c, s = _axial_cos(R, n)
    return -min(c * d[1] / 2, -c * d[1] / 2 - d[0] * s)


@dataclass(frozen=True)
class _Spec:
    code: int
    n_rot: int  #: orientation parameters
    complexity: int  #: k of the selection score
    kernel: Callable[[FloatArray], FloatArray]  #: sizes -> kernel parameters (a, b, c)
    extent: Callable[[FloatArray, FloatArray, FloatArray], float]  #: (R, sizes, n) -> depth of lowest point


_SPECS: dict[str, _Spec] = {
    "sphere": _Spec(
        kernels.CODE_SPHERE, 0, 4, lambda d: np.array([d[0], 0.0, 0.0]), lambda R, d, n: float(d[0])
    ),
    "cuboid": _Spec(
        kernels.CODE_CUBOID, 3, 9, lambda d: 0.5 * d, lambda R, d, n: 0.5 * float(np.abs(n @ R) @ d)
    ),
    "cylinder": _Spec(
        kernels.CODE_CYLINDER,
        2,
        7,
        lambda d: np.array([d[0], d[1] / 2, 0.0]),
        lambda R, d, n: abs(_axial_cos(R, n)[0]) * d[1] / 2 + d[0] * _axial_cos(R, n)[1],
    ),
    "cone": _Spec(kernels.CODE_CONE, 2, 7, lambda d: np.array([d[0], d[1] / 2, 0.0]), _cone_extent),
    "capsule": _Spec(
        kernels.CODE_CAPSULE,
        2,
        7,
        lambda d: np.array([d[0], d[1] / 2, 0.0]),
        lambda R, d, n: abs(_axial_cos(R, n)[0]) * d[1] / 2 + d[0],
    ),
}


def _starts(shape: str, box: OrientedBox, resting: bool) -> list[tuple[FloatArray, FloatArray]]:
    """Initial ``(R0, sizes)`` pairs from the box (columns of ``box.R``: long, short, up / PCA axes)."""
    e = np.maximum(box.extents, 0.005)
    R = box.R
    if shape == "sphere":
        return [(np.eye(3), np.array([e[2] / 2 if resting else e.mean() / 2]))]
    if shape == "cuboid":
        return [(R, e.copy())]
    if resting:
        upright = (R, np.array([e[:2].mean() / 2, e[2]]))
        starts = [upright]
        if shape != "cone" and e[0] > 1.2 * e[2]:  # long and low: maybe lying on its side
            lying = np.column_stack([R[:, 1], R[:, 2], R[:, 0]])
            starts.append((lying, np.array([e[2] / 2, e[0]])))
    else:  # each principal axis in turn as the shape's axis (both ways for a cone)
        starts = []
        for k in range(3):
            i, j = (k + 1) % 3, (k + 2) % 3
            Rk = np.column_stack([R[:, i], R[:, j], R[:, k]])
            sizes = np.array([(e[i] + e[j]) / 4, e[k]])
            starts.append((Rk, sizes))
            if shape == "cone":
                starts.append((np.column_stack([R[:, j], R[:, i], -R[:, k]]), sizes))
    if shape == "capsule":
        starts = [(R0, np.array([s[0], max(s[1] - 2 * s[0], 0.2 * s[1])])) for R0, s in starts]
    return starts


class _Problem:
    """The residual vector of one shape and start: signed distances of the points (and nothing else)."""

    def __init__(self, shape: str, points: FloatArray, R0: FloatArray, support: SupportPlane | None) -> None:
        self.spec = _SPECS[shape]
        self.points = np.ascontiguousarray(points)
        self.R0 = R0
        self.support = support
        if support is not None:
            from gelato.perception.obb import plane_basis

            self.B2 = plane_basis(support.normal)[:, :2]

    def unpack(self, x: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Parameters -> ``(centre (3,), R (3, 3), sizes)``."""
        n_c = 2 if self.support is not None else 3
        omega = np.zeros(3)
        omega[: self.spec.n_rot] = x[n_c : n_c + self.spec.n_rot]
        R = self.R0 @ rotation_from_rotvec(omega)
        sizes = np.exp(np.clip(x[n_c + self.spec.n_rot :], _LOG_SIZE_MIN, _LOG_SIZE_MAX))
        if self.support is None:
            return x[:3].copy(), R, sizes
        n = self.support.normal
        height = self.support.offset_m + self.spec.extent(R, sizes, n)
        return self.B2 @ x[:2] + n * height, R, sizes

    def pack(self, center: FloatArray, sizes: FloatArray) -> FloatArray:
        c = self.B2.T @ center if self.support is not None else center
        return np.concatenate([c, np.zeros(self.spec.n_rot), np.log(sizes)])

    def distances(self, x: FloatArray, points: FloatArray | None = None) -> FloatArray:
        center, R, sizes = self.unpack(x)
        pts = self.points if points is None else points
        # positional call: the stable part of the kernel interface
        return kernels.query_points(
            self.spec.code, self.spec.kernel(sizes), np.ascontiguousarray(R), center, pts
        )[2]


def _canonical(shape: str, center: FloatArray, R: FloatArray, sizes: FloatArray) -> Primitive:
    """The primitive with the simplest equivalent orientation (closest to the identity)."""
    if shape == "sphere":
        R = np.eye(3)
    elif shape == "cuboid":
        R, sizes = box_closest_to_identity(R, sizes)
    else:  # axial: the shortest rotation taking +z to the axis; the turn about the axis is arbitrary
        a = R[:, 2]
        if shape != "cone" and a[2] < 0:  # a cylinder or capsule is the same upside down
            a = -a
        R = _rotation_z_to(a)
    pose = Pose(position=center, quaternion_xyzw=quaternion_xyzw_from_matrix(R))
    if shape == "cuboid":
        return SHAPES["cuboid"](size=tuple(sizes.tolist()), pose=pose)  # type: ignore[call-arg]
    if shape == "sphere":
        return SHAPES["sphere"](radius=float(sizes[0]), pose=pose)  # type: ignore[call-arg]
    return SHAPES[shape](radius=float(sizes[0]), height=float(sizes[1]), pose=pose)  # type: ignore[call-arg]


def _rotation_z_to(a: FloatArray) -> FloatArray:
    z = np.array([0.0, 0.0, 1.0])
    axis = np.cross(z, a)
    s, c = float(np.linalg.norm(axis)), float(np.clip(z @ a, -1.0, 1.0))
    if s < 1e-12:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    return rotation_from_rotvec(axis / s * np.arctan2(s, c))


def _clipped_rms(sd: FloatArray, truncate_m: float) -> float:
    return float(np.sqrt(np.mean(np.minimum(sd * sd, truncate_m * truncate_m)))) if sd.size else float("inf")


def resting_on(points: FloatArray, support: SupportPlane | None, config: FittingConfig) -> bool:
    """Whether the object whose points ``(N, 3)`` these are stands on the support plane."""
    return support is not None and float(support.height(points).min()) <= config.support_gap_m


def fit_shape(
    points: FloatArray,
    shape: str,
    support: SupportPlane | None = None,
    config: FittingConfig | None = None,
    rng: np.random.Generator | None = None,
) -> Fit:
    """Fit one primitive of ``shape`` to an object's surface points ``(N, 3)`` (base frame, metres).

    ``support`` is the plane the object may rest on (see :func:`resting_on`); the best of the starts
    of :func:`_starts` by clipped RMS is returned.
    """
    if shape not in _SPECS:
        raise InputError(f"cannot fit shape {shape!r}; fittable shapes: {', '.join(_SPECS)}")
    config = config or FittingConfig()
    points = np.asarray(points, dtype=np.float64)
    if points.shape[0] < 10:
        raise InputError(f"an object needs at least 10 points to fit a {shape}, got {points.shape[0]}")
    rng = rng or np.random.default_rng(0)
    subset = points
    if points.shape[0] > config.max_points:
        subset = points[rng.choice(points.shape[0], config.max_points, replace=False)]
    plane = support if support is not None and resting_on(points, support, config) else None
    resting = plane is not None
    box = support_aligned_box(points, plane.normal, plane.offset_m) if plane is not None else pca_box(points)
    best: tuple[float, Primitive] | None = None
    for R0, sizes0 in _starts(shape, box, resting):
        problem = _Problem(shape, subset, R0, plane)
        x0 = problem.pack(box.center, sizes0)
        x = x0
        if config.refine:
            x = robust_least_squares(
                problem.distances,
                x0,
                f_scale=config.f_scale_m,
                steps=1e-6,
                max_evaluations=config.max_evaluations,
            ).x
        rms = _clipped_rms(problem.distances(x, np.ascontiguousarray(points)), config.truncate_m)
        if best is None or rms < best[0]:
            best = (rms, _canonical(shape, *problem.unpack(x)))
    assert best is not None
    rms, primitive = best
    score = rms * (1.0 + config.complexity_penalty * _SPECS[shape].complexity)
    return Fit(primitive, rms, score, resting, box)


def fit_best(
    points: FloatArray,
    support: SupportPlane | None = None,
    config: FittingConfig | None = None,
    rng: np.random.Generator | None = None,
    shapes: tuple[str, ...] | None = None,
) -> tuple[Fit, dict[str, Fit]]:
    """Fit every candidate shape; return the lowest-score fit and all fits by shape."""
    config = config or FittingConfig()
    rng = rng or np.random.default_rng(0)
    fits = {shape: fit_shape(points, shape, support, config, rng) for shape in (shapes or config.shapes)}
    best = min(fits.values(), key=lambda f: f.score)
    return best, fits
