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
3      cone              ``(radius, half_height, -)``               base at ``z=-h/2``, apex ``+h/2``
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

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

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

#: Batches at least this large use both cores (numba ``prange``); smaller ones stay on one thread,
#: where starting the thread pool would cost more than it saves.
PARALLEL_MIN_POINTS = 20_000


@njit(cache=True, inline="always")
def _clamp(v: float, lo: float, hi: float) -> float:
    return lo if v < lo else (hi if v > hi else v)


@njit(cache=True)
def _sphere(r, x, y, z):
    d = np.sqrt(x * x + y * y + z * z)
    if d > 0.0:
        ux, uy, uz = x / d, y / d, z / d
    else:
        ux, uy, uz = 1.0, 0.0, 0.0
    return r * ux, r * uy, r * uz, ux, uy, uz, d - r


@njit(cache=True)
def _cuboid(hx, hy, hz, x, y, z):
    ax, ay, az = abs(x), abs(y), abs(z)
    if ax > hx or ay > hy or az > hz:
        qx, qy, qz = _clamp(x, -hx, hx), _clamp(y, -hy, hy), _clamp(z, -hz, hz)
        dx, dy, dz = x - qx, y - qy, z - qz
        d = np.sqrt(dx * dx + dy * dy + dz * dz)
        if d > 0.0:
            return qx, qy, qz, dx / d, dy / d, dz / d, d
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
        return rho, x / rho, y / rho
    return 0.0, 1.0, 0.0


@njit(cache=True)
def _cylinder(r, hh, x, y, z):
    rho, ux, uy = _radial(x, y)
    if rho > r or abs(z) > hh:
        qr = rho if rho < r else r
        qz = _clamp(z, -hh, hh)
        qx, qy = qr * ux, qr * uy
        dx, dy, dz = x - qx, y - qy, z - qz
        d = np.sqrt(dx * dx + dy * dy + dz * dz)
        if d > 0.0:
            return qx, qy, qz, dx / d, dy / d, dz / d, d
        # rounding put a surface point a hair outside: answer it as a surface point below
    gap_side = r - rho
    gap_cap = hh - abs(z)
    if gap_cap <= gap_side:
        s = 1.0 if z >= 0.0 else -1.0
        return x, y, s * hh, 0.0, 0.0, s, -gap_cap
    return r * ux, r * uy, z, ux, uy, 0.0, -gap_side


@njit(cache=True)
def _capsule(r, hh, x, y, z):
    zc = _clamp(z, -hh, hh)
    dz = z - zc
    d = np.sqrt(x * x + y * y + dz * dz)
    if d > 0.0:
        ux, uy, uz = x / d, y / d, dz / d
    else:
        ux, uy, uz = 1.0, 0.0, 0.0
    return r * ux, r * uy, zc + r * uz, ux, uy, uz, d - r


@njit(cache=True)
def _cone(R, hh, x, y, z):
    # Work in the (rho, z) half-plane: the surface is the revolution of the base segment
    # (0, -hh)-(R, -hh) and the slant segment (R, -hh)-(0, hh).
    rho, ux, uy = _radial(x, y)
    # base segment
    bq = _clamp(rho, 0.0, R)
    d_base = np.sqrt((rho - bq) ** 2 + (z + hh) ** 2)
    # slant segment A + t*D, A = (R, -hh), D = (-R, 2hh)
    Dr, Dz = -R, 2.0 * hh
    L2 = Dr * Dr + Dz * Dz
    t = _clamp(((rho - R) * Dr + (z + hh) * Dz) / L2, 0.0, 1.0)
    sr, sz = R + t * Dr, -hh + t * Dz
    d_slant = np.sqrt((rho - sr) ** 2 + (z - sz) ** 2)
    # inside the solid: between base and apex and within the radius at that height
    inside = z >= -hh and z <= hh and rho <= R * (hh - z) / (2.0 * hh)
    L = np.sqrt(L2)
    if d_base <= d_slant:
        qr, qz, d = bq, -hh, d_base
        fr, fz = 0.0, -1.0
    else:
        qr, qz, d = sr, sz, d_slant
        fr, fz = Dz / L, R / L  # outward normal of the slant line in (rho, z)
    qx, qy = qr * ux, qr * uy
    if inside or d == 0.0:
        return qx, qy, qz, fr * ux, fr * uy, fz, -d
    return qx, qy, qz, (x - qx) / d, (y - qy) / d, (z - qz) / d, d


@njit(cache=True)
def _plane(hx, hy, x, y, z):
    qx, qy = _clamp(x, -hx, hx), _clamp(y, -hy, hy)
    dx, dy = x - qx, y - qy
    d = np.sqrt(dx * dx + dy * dy + z * z)
    if d > 0.0:
        return qx, qy, 0.0, dx / d, dy / d, z / d, d
    return qx, qy, 0.0, 0.0, 0.0, 1.0, 0.0


@njit(cache=True)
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
        return _cone(a, b, x, y, z)
    if code == 4:
        return _capsule(a, b, x, y, z)
    if code == 5:
        return _plane(a, b, x, y, z)
    return x, y, 0.0, 0.0, 0.0, 1.0, z


@njit(cache=True, inline="always")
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


@njit(cache=True)
def _query_points_serial(code, prm, R, t, points, q_out, n_out, sd_out):
    for i in range(points.shape[0]):
        r = _query_one(code, prm, R, t, points[i, 0], points[i, 1], points[i, 2])
        q_out[i, 0], q_out[i, 1], q_out[i, 2] = r[0], r[1], r[2]
        n_out[i, 0], n_out[i, 1], n_out[i, 2] = r[3], r[4], r[5]
        sd_out[i] = r[6]


@njit(cache=True, parallel=True)
def _query_points_parallel(code, prm, R, t, points, q_out, n_out, sd_out):
    for i in prange(points.shape[0]):
        r = _query_one(code, prm, R, t, points[i, 0], points[i, 1], points[i, 2])
        q_out[i, 0], q_out[i, 1], q_out[i, 2] = r[0], r[1], r[2]
        n_out[i, 0], n_out[i, 1], n_out[i, 2] = r[3], r[4], r[5]
        sd_out[i] = r[6]


@njit(cache=True)
def _signed_distance_serial(code, prm, R, t, points, sd_out):
    for i in range(points.shape[0]):
        sd_out[i] = _query_one(code, prm, R, t, points[i, 0], points[i, 1], points[i, 2])[6]


@njit(cache=True, parallel=True)
def _signed_distance_parallel(code, prm, R, t, points, sd_out):
    for i in prange(points.shape[0]):
        sd_out[i] = _query_one(code, prm, R, t, points[i, 0], points[i, 1], points[i, 2])[6]


@njit(cache=True)
def _query_scene_serial(codes, prms, Rs, ts, points, q_out, n_out, sd_out):
    for i in range(points.shape[0]):
        for m in range(codes.shape[0]):
            r = _query_one(codes[m], prms[m], Rs[m], ts[m], points[i, 0], points[i, 1], points[i, 2])
            q_out[i, m, 0], q_out[i, m, 1], q_out[i, m, 2] = r[0], r[1], r[2]
            n_out[i, m, 0], n_out[i, m, 1], n_out[i, m, 2] = r[3], r[4], r[5]
            sd_out[i, m] = r[6]


@njit(cache=True, parallel=True)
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
    distance_only: bool = False,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Closest points ``(N, 3)``, normals ``(N, 3)`` and signed distances ``(N,)`` for one primitive.

    ``points`` must be a C-contiguous float64 ``(N, 3)`` array in the world frame. With
    ``distance_only`` the first two results are empty ``(0, 3)`` arrays.
    """
    n = points.shape[0]
    sd = np.empty(n)
    parallel = n >= PARALLEL_MIN_POINTS
    if distance_only:
        (_signed_distance_parallel if parallel else _signed_distance_serial)(
            code, params, R_world_local, position, points, sd
        )
        return np.empty((0, 3)), np.empty((0, 3)), sd
    q = np.empty((n, 3))
    nrm = np.empty((n, 3))
    (_query_points_parallel if parallel else _query_points_serial)(
        code, params, R_world_local, position, points, q, nrm, sd
    )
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
