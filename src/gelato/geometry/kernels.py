"""Compiled closest-point kernels: the one hot loop of the geometry stage.

Every primitive is reduced to a shape code, three parameters and a pose; :func:`local_query` answers
one point in the primitive's local frame and the batched drivers loop over points (and objects) in
machine code through numba. Nothing here allocates per point.

Parameter layout per code (all metres):

=====  ================  =========================================  ================================
code   shape             params ``(a, b, c)``                       local geometry
=====  ================  =========================================  ================================
0      sphere            ``(radius, -, -)``                         centred at the origin
1      cuboid            half edges ``(hx, hy, hz)``                ``|x|<=hx, |y|<=hy, |z|<=hz``
2      cylinder          ``(radius, half_height, -)``               axis z, caps at ``z = +-h/2``
3      cone              ``(radius, half_height, 1/slant)``         base at ``z=-h/2``, apex ``+h/2``
4      capsule           ``(radius, half_length, -)``               segment ``z in [-h/2, h/2]``
5      finite plane      half sizes ``(hx, hy, -)``                 rectangle in ``z = 0``, unsigned
6      infinite plane    ``(-, -, -)``                              ``z = 0``, solid below (``z<0``)
=====  ================  =========================================  ================================

Degenerate points follow fixed rules so the answers are deterministic and finite: where the radial
direction is undefined (a sphere's centre, a point on the axis of a cylinder, cone or capsule) the local
``+x`` direction is used; an inside point equidistant from two faces takes the first in the order
cap/base before side, and x before y before z (the ``+`` face when the coordinate is 0).

Each query returns the closest point ``q`` on the **surface**, the outward unit normal ``n`` at ``q``
and the signed distance ``sd`` (negative inside; never negative for the finite plane).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

# numba's njit, deferred until a kernel runs under numba (the ahead-of-time twins need no numba)
from gelato.geometry._jit import njit, prange

__all__ = [
    "CODE_CAPSULE",
    "CODE_CONE",
    "CODE_CUBOID",
    "CODE_CYLINDER",
    "CODE_INFINITE_PLANE",
    "CODE_PLANE",
    "CODE_SPHERE",
    "local_query",
    "query_points",
    "query_scene",
]

CODE_SPHERE = 0
CODE_CUBOID = 1
CODE_CYLINDER = 2
CODE_CONE = 3
CODE_CAPSULE = 4
CODE_PLANE = 5
CODE_INFINITE_PLANE = 6

MODE_ALL = 0  #: closest points, normals and signed distances
MODE_CLOSEST = 1  #: closest points only
MODE_DISTANCE = 2  #: signed distances only

#: Batches at least this large use both cores (numba ``prange``); smaller ones stay on one thread,
#: where starting the thread pool would cost more than it saves.
PARALLEL_MIN_POINTS = 20_000


@njit(cache=True, inline="always")
def _clamp(v: float, lo: float, hi: float) -> float:
    # min/max compile to branch-free selects; a branchy clamp is several times slower on random points
    return min(max(v, lo), hi)


@njit(cache=True, error_model="numpy")
def _sphere(r, x, y, z):
    d = np.sqrt(x * x + y * y + z * z)
    if d > 0.0:
        inv = 1.0 / d
        ux, uy, uz = x * inv, y * inv, z * inv
    else:
        ux, uy, uz = 1.0, 0.0, 0.0
    return r * ux, r * uy, r * uz, ux, uy, uz, d - r


@njit(cache=True, error_model="numpy")
def _cuboid(hx, hy, hz, x, y, z):
    ax, ay, az = abs(x), abs(y), abs(z)
    if ax > hx or ay > hy or az > hz:
        qx, qy, qz = _clamp(x, -hx, hx), _clamp(y, -hy, hy), _clamp(z, -hz, hz)
        dx, dy, dz = x - qx, y - qy, z - qz
        d = np.sqrt(dx * dx + dy * dy + dz * dz)
        if d > 0.0:
            inv = 1.0 / d
            return qx, qy, qz, dx * inv, dy * inv, dz * inv, d
    gx, gy, gz = hx - ax, hy - ay, hz - az
    if gx <= gy and gx <= gz:
        s = 1.0 if x >= 0.0 else -1.0
        return s * hx, y, z, s, 0.0, 0.0, -gx
    if gy <= gz:
        s = 1.0 if y >= 0.0 else -1.0
        return x, s * hy, z, 0.0, s, 0.0, -gy
    s = 1.0 if z >= 0.0 else -1.0
    return x, y, s * hz, 0.0, 0.0, s, -gz


@njit(cache=True, inline="always")
def _radial(x, y):
    rho = np.sqrt(x * x + y * y)
    if rho > 0.0:
        inv = 1.0 / rho
        return rho, x * inv, y * inv
    return 0.0, 1.0, 0.0


@njit(cache=True, error_model="numpy")
def _cylinder(r, hh, x, y, z):
    rho, ux, uy = _radial(x, y)
    if rho > r or abs(z) > hh:
        qr = min(rho, r)
        qz = _clamp(z, -hh, hh)
        qx, qy = qr * ux, qr * uy
        dx, dy, dz = x - qx, y - qy, z - qz
        d = np.sqrt(dx * dx + dy * dy + dz * dz)
        if d > 0.0:
            inv = 1.0 / d
            return qx, qy, qz, dx * inv, dy * inv, dz * inv, d
        # rounding put a surface point a hair outside: answer it as a surface point below
    gap_side = r - rho
    gap_cap = hh - abs(z)
    if gap_cap <= gap_side:
        s = 1.0 if z >= 0.0 else -1.0
        return x, y, s * hh, 0.0, 0.0, s, -gap_cap
    return r * ux, r * uy, z, ux, uy, 0.0, -gap_side


@njit(cache=True, error_model="numpy")
def _capsule(r, hh, x, y, z):
    zc = _clamp(z, -hh, hh)
    dz = z - zc
    d = np.sqrt(x * x + y * y + dz * dz)
    if d > 0.0:
        inv = 1.0 / d
        ux, uy, uz = x * inv, y * inv, dz * inv
    else:
        ux, uy, uz = 1.0, 0.0, 0.0
    return r * ux, r * uy, zc + r * uz, ux, uy, uz, d - r


@njit(cache=True, error_model="numpy")
def _cone(R, hh, inv_L, x, y, z):
    # Work in the (rho, z) half-plane: the surface is the revolution of the base segment
    # (0, -hh)-(R, -hh) and the slant segment (R, -hh)-(0, hh). Squared distances are compared
    # so that only the winner pays for a square root; ``inv_L`` = 1 / |slant| (0: computed here).
    rho, ux, uy = _radial(x, y)
    bq = _clamp(rho, 0.0, R)
    d2_base = (rho - bq) ** 2 + (z + hh) ** 2
    # slant segment A + t*D, A = (R, -hh), D = (-R, 2hh)
    Dr, Dz = -R, 2.0 * hh
    if inv_L <= 0.0:
        inv_L = 1.0 / np.sqrt(Dr * Dr + Dz * Dz)
    t = _clamp(((rho - R) * Dr + (z + hh) * Dz) * inv_L * inv_L, 0.0, 1.0)
    sr, sz = R + t * Dr, -hh + t * Dz
    d2_slant = (rho - sr) ** 2 + (z - sz) ** 2
    # inside the solid: between base and apex and within the radius R (hh - z) / (2 hh) at that height
    inside = z >= -hh and z <= hh and Dz * rho <= R * (hh - z)
    if d2_base <= d2_slant:
        qr, qz, d = bq, -hh, np.sqrt(d2_base)
        fr, fz = 0.0, -1.0
    else:
        qr, qz, d = sr, sz, np.sqrt(d2_slant)
        fr, fz = Dz * inv_L, R * inv_L  # outward normal of the slant line in (rho, z)
    qx, qy = qr * ux, qr * uy
    if inside or d == 0.0:
        return qx, qy, qz, fr * ux, fr * uy, fz, -d
    inv = 1.0 / d
    return qx, qy, qz, (x - qx) * inv, (y - qy) * inv, (z - qz) * inv, d


@njit(cache=True, error_model="numpy")
def _plane(hx, hy, x, y, z):
    qx, qy = _clamp(x, -hx, hx), _clamp(y, -hy, hy)
    dx, dy = x - qx, y - qy
    d = np.sqrt(dx * dx + dy * dy + z * z)
    if d > 0.0:
        inv = 1.0 / d
        return qx, qy, 0.0, dx * inv, dy * inv, z * inv, d
    return qx, qy, 0.0, 0.0, 0.0, 1.0, 0.0


@njit(cache=True, error_model="numpy")
def local_query(code, a, b, c, x, y, z):
    """Closest surface point, outward normal and signed distance of one local point.

    Returns:
        ``(qx, qy, qz, nx, ny, nz, sd)`` in the primitive's local frame.
    """
    if code == 0:
        return _sphere(a, x, y, z)
    if code == 1:
        return _cuboid(a, b, c, x, y, z)
    if code == 2:
        return _cylinder(a, b, x, y, z)
    if code == 3:
        return _cone(a, b, c, x, y, z)
    if code == 4:
        return _capsule(a, b, x, y, z)
    if code == 5:
        return _plane(a, b, x, y, z)
    return x, y, 0.0, 0.0, 0.0, 1.0, z


@njit(cache=True, error_model="numpy", inline="always")
def _query_one(code, prm, R, t, px, py, pz):
    # local = R^T (p - t)
    wx, wy, wz = px - t[0], py - t[1], pz - t[2]
    lx = R[0, 0] * wx + R[1, 0] * wy + R[2, 0] * wz
    ly = R[0, 1] * wx + R[1, 1] * wy + R[2, 1] * wz
    lz = R[0, 2] * wx + R[1, 2] * wy + R[2, 2] * wz
    qx, qy, qz, nx, ny, nz, sd = local_query(code, prm[0], prm[1], prm[2], lx, ly, lz)
    # world = R q + t ; normals rotate only
    return (
        R[0, 0] * qx + R[0, 1] * qy + R[0, 2] * qz + t[0],
        R[1, 0] * qx + R[1, 1] * qy + R[1, 2] * qz + t[1],
        R[2, 0] * qx + R[2, 1] * qy + R[2, 2] * qz + t[2],
        R[0, 0] * nx + R[0, 1] * ny + R[0, 2] * nz,
        R[1, 0] * nx + R[1, 1] * ny + R[1, 2] * nz,
        R[2, 0] * nx + R[2, 1] * ny + R[2, 2] * nz,
        sd,
    )


@njit(cache=True, error_model="numpy", inline="always")
def _points_body(code, mode, prm, R, t, points, q_out, n_out, sd_out):  # pragma: no cover - compiled
    # Inlined into each dispatcher below with ``code`` and ``mode`` as constants, so the shape's branch
    # and the unused outputs fold away and the pose is hoisted out of the loop. Measured: 2-3x faster
    # than one loop that dispatches on a run-time code per point.
    a, b, c = prm[0], prm[1], prm[2]
    r00, r01, r02 = R[0, 0], R[0, 1], R[0, 2]
    r10, r11, r12 = R[1, 0], R[1, 1], R[1, 2]
    r20, r21, r22 = R[2, 0], R[2, 1], R[2, 2]
    tx, ty, tz = t[0], t[1], t[2]
    for i in prange(points.shape[0]):
        wx, wy, wz = points[i, 0] - tx, points[i, 1] - ty, points[i, 2] - tz
        lx = r00 * wx + r10 * wy + r20 * wz  # local = R^T (p - t)
        ly = r01 * wx + r11 * wy + r21 * wz
        lz = r02 * wx + r12 * wy + r22 * wz
        qx, qy, qz, nx, ny, nz, sd = local_query(code, a, b, c, lx, ly, lz)
        if mode != MODE_DISTANCE:  # world = R q + t
            q_out[i, 0] = r00 * qx + r01 * qy + r02 * qz + tx
            q_out[i, 1] = r10 * qx + r11 * qy + r12 * qz + ty
            q_out[i, 2] = r20 * qx + r21 * qy + r22 * qz + tz
        if mode == MODE_ALL:  # normals rotate only
            n_out[i, 0] = r00 * nx + r01 * ny + r02 * nz
            n_out[i, 1] = r10 * nx + r11 * ny + r12 * nz
            n_out[i, 2] = r20 * nx + r21 * ny + r22 * nz
        if mode != MODE_CLOSEST:
            sd_out[i] = sd


_EXPORT_NAMES = {MODE_ALL: "points_all", MODE_CLOSEST: "points_closest", MODE_DISTANCE: "points_distance"}


def _make_points_loop(mode: int, parallel: bool) -> Any:
    """The batched loop of one output ``mode``, on one or all cores (compiled on first call).

    The single-core loops have ahead-of-time twins (:mod:`gelato.geometry.kernel_cache`).
    """

    def loop(code, prm, R, t, points, q_out, n_out, sd_out):  # pragma: no cover - compiled
        if code == CODE_SPHERE:
            _points_body(CODE_SPHERE, mode, prm, R, t, points, q_out, n_out, sd_out)
        elif code == CODE_CUBOID:
            _points_body(CODE_CUBOID, mode, prm, R, t, points, q_out, n_out, sd_out)
        elif code == CODE_CYLINDER:
            _points_body(CODE_CYLINDER, mode, prm, R, t, points, q_out, n_out, sd_out)
        elif code == CODE_CONE:
            _points_body(CODE_CONE, mode, prm, R, t, points, q_out, n_out, sd_out)
        elif code == CODE_CAPSULE:
            _points_body(CODE_CAPSULE, mode, prm, R, t, points, q_out, n_out, sd_out)
        elif code == CODE_PLANE:
            _points_body(CODE_PLANE, mode, prm, R, t, points, q_out, n_out, sd_out)
        else:
            _points_body(CODE_INFINITE_PLANE, mode, prm, R, t, points, q_out, n_out, sd_out)

    export = None if parallel else _EXPORT_NAMES[mode]
    return njit(cache=True, error_model="numpy", parallel=parallel, export=export)(loop)


#: (mode, parallel) -> compiled batched loop
_POINTS_LOOPS = {
    (mode, parallel): _make_points_loop(mode, parallel)
    for mode in (MODE_ALL, MODE_CLOSEST, MODE_DISTANCE)
    for parallel in (False, True)
}


@njit(cache=True, error_model="numpy", export="query_scene")
def _query_scene_serial(codes, prms, Rs, ts, points, q_out, n_out, sd_out):
    for i in range(points.shape[0]):
        for m in range(codes.shape[0]):
            r = _query_one(codes[m], prms[m], Rs[m], ts[m], points[i, 0], points[i, 1], points[i, 2])
            q_out[i, m, 0], q_out[i, m, 1], q_out[i, m, 2] = r[0], r[1], r[2]
            n_out[i, m, 0], n_out[i, m, 1], n_out[i, m, 2] = r[3], r[4], r[5]
            sd_out[i, m] = r[6]


@njit(cache=True, error_model="numpy", parallel=True)
def _query_scene_parallel(codes, prms, Rs, ts, points, q_out, n_out, sd_out):
    for i in prange(points.shape[0]):
        for m in range(codes.shape[0]):
            r = _query_one(codes[m], prms[m], Rs[m], ts[m], points[i, 0], points[i, 1], points[i, 2])
            q_out[i, m, 0], q_out[i, m, 1], q_out[i, m, 2] = r[0], r[1], r[2]
            n_out[i, m, 0], n_out[i, m, 1], n_out[i, m, 2] = r[3], r[4], r[5]
            sd_out[i, m] = r[6]


def query_points(
    code: int,
    params: NDArray[np.float64],
    R_world_local: NDArray[np.float64],
    position: NDArray[np.float64],
    points: NDArray[np.float64],
    *,
    mode: int = MODE_ALL,
    out: tuple[NDArray[np.float64] | None, NDArray[np.float64] | None, NDArray[np.float64] | None]
    | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Closest points ``(N, 3)``, normals ``(N, 3)`` and signed distances ``(N,)`` for one primitive.

    ``points`` must be a C-contiguous float64 ``(N, 3)`` array in the world frame. ``mode`` selects
    what is computed (:data:`MODE_ALL`, :data:`MODE_CLOSEST`, :data:`MODE_DISTANCE`); the results not
    asked for are empty arrays. ``out`` may give preallocated arrays to write into.
    """
    n = points.shape[0]
    given = out if out is not None else (None, None, None)
    empty3 = np.empty((0, 3))
    q = given[0] if given[0] is not None else (np.empty((n, 3)) if mode != MODE_DISTANCE else empty3)
    nrm = given[1] if given[1] is not None else (np.empty((n, 3)) if mode == MODE_ALL else empty3)
    sd = given[2] if given[2] is not None else (np.empty(n) if mode != MODE_CLOSEST else np.empty(0))
    _POINTS_LOOPS[mode, n >= PARALLEL_MIN_POINTS](code, params, R_world_local, position, points, q, nrm, sd)
    return q, nrm, sd


def query_scene(
    codes: NDArray[np.int64],
    params: NDArray[np.float64],
    Rs: NDArray[np.float64],
    positions: NDArray[np.float64],
    points: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Closest points ``(N, M, 3)``, normals ``(N, M, 3)`` and signed distances ``(N, M)`` to M objects."""
    n, m = points.shape[0], codes.shape[0]
    q = np.empty((n, m, 3))
    nrm = np.empty((n, m, 3))
    sd = np.empty((n, m))
    if m:
        (_query_scene_parallel if n * m >= PARALLEL_MIN_POINTS else _query_scene_serial)(
            codes, params, Rs, positions, points, q, nrm, sd
        )
    return q, nrm, sd
