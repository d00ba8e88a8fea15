"""Compiled hot loop of the engine: the fields and the iterations of Algorithm 1, the safety repair.

Everything that runs ``N waypoints x M objects x J iterations`` lives here, in numba, and calls the
geometry stage's closest-point kernel (:func:`gelato.geometry.kernels.local_query`) directly. The Python
modules around it (:mod:`~gelato.engine.fields`, :mod:`~gelato.engine.solver`) only pack arrays;
the final safety check and repair (once per solve) are in :mod:`gelato.engine.safety`.

Force terms (paper, "Constraint Generation and Satisfaction"; ``w_i`` a waypoint position, ``(0)`` the
path given to the solve). Forces are in metres; ``eta * F`` is a displacement:

* ``F_wp`` (eq. wp): ``f_i = k (|d_i| - |d_i^0|) d_i/|d_i|`` with ``d_i = w_{i+1} - w_i``, and
  ``F_wp,i = f_i - f_{i-1}``. The paper prints ``f_{i-1} - f_i``, which pushes a stretched segment
  further apart; we use the restoring sign.
* ``F_ang`` (eq. ang): ``c_i = (w_{i+2} - w_{i+1})/2 - (w_{i+1} - w_i)/2`` and
  ``F_ang,i+1 = k_ang (|c_i| - |c_i^0|) c_i/|c_i|`` (zero where ``|c_i| = 0``).
* ``F_self`` (eq. self): ``k_self (w_i^0 - w_i)``, pulling back (the printed ``w_i - w_i^0`` would
  push away).
* ``F_ext`` (eq. ext): ``sum_c k_c G_c(w_i)`` plus the always-on obstacle repulsion
  ``k_obs (r - d) n`` for ``d < r``, with ``d`` and ``n`` the signed distance and the outward normal at
  the closest surface point of each object.
* Speed channel: ``F_v,i = k_speed (v_i^0 exp(sum_c a_c w_c(d_i) ln f_c) - v_i)``.

The update is Jacobi: every force of iteration ``j`` is computed from ``xi^(j)`` before any waypoint
moves. Waypoint 0 never moves; the last one only when the goal is free.

Layouts (few arrays, because every array argument of a numba call costs reference counting):

* object table ``geo (M, GEO_COLUMNS)``: ``[code, a, b, c, R_world_local row-major (9), position (3),
  bounding radius, repulsion range]`` — a point object (point-based mode) is a sphere of radius 0;
* field table ``fields (F, N_COLUMNS)``: one row per field, columns ``COL_*`` below.
"""

from __future__ import annotations

import numpy as np

from gelato.geometry._jit import njit  # numba's, deferred (see gelato.geometry.kernel_cache)
from gelato.geometry.kernels import local_query

__all__ = [
    "COL_AMOUNT",
    "COL_BLEND",
    "COL_EXPONENT",
    "COL_GAIN",
    "COL_GOAL",
    "COL_KIND",
    "COL_LOG_FACTOR",
    "COL_RAMP",
    "COL_RANGE",
    "COL_TARGET",
    "COL_UX",
    "GEO_COLUMNS",
    "KIND_ABOVE",
    "KIND_BELOW",
    "KIND_CARTESIAN",
    "KIND_CLOSER",
    "KIND_FARTHER",
    "KIND_SPEED",
    "N_COLUMNS",
    "curvature_terms",
    "external_forces",
    "external_pass",
    "falloff",
    "field_locality",
    "internal_forces",
    "object_reach",
    "query",
    "rest_shape",
    "segment_forces",
    "solve_loop",
    "vertical_gap",
]

# field kinds (one row of the field table each)
KIND_CLOSER = 0
KIND_FARTHER = 1
KIND_CARTESIAN = 2
KIND_SPEED = 3
KIND_ABOVE = 4
KIND_BELOW = 5

# columns of a field row (float64)
COL_GAIN = 0  # k_c, dimensionless
COL_RANGE = 1  # region of influence from the surface, m
COL_BLEND = 2  # width of the fall-off beyond the range, m
COL_GOAL = 3  # distance goal (closer/farther) or clearance (above/below), m
COL_UX = 4  # columns 4..6: unit direction (Cartesian) or the "up" of above/below
COL_AMOUNT = 7  # Cartesian displacement, m
COL_LOG_FACTOR = 8  # ln of the speed factor
COL_EXPONENT = 9  # weight a_c of the speed factor
COL_KIND = 10  # KIND_* code
COL_TARGET = 11  # object index, -1 for none
COL_RAMP = 12  # Cartesian: fraction of the path length over which a shift fades in from a fixed end
N_COLUMNS = 13

# columns of an object row (float64)
G_CODE, G_PARAMS, G_ROT, G_POS, G_RADIUS, G_REPULSION = 0, 1, 4, 13, 16, 17
GEO_COLUMNS = 18

_TRACE_STEPS = 64
_TRACE_HIT_M = 1e-5


@njit(cache=True, inline="always")
def falloff(d: float, r: float, b: float) -> float:
    """Weight 1 for ``d <= r``, 0 for ``d >= r + b``, a smoothstep between (``b = 0``: a step)."""
    if d <= r:
        return 1.0
    if b <= 0.0 or d >= r + b:
        return 0.0
    x = (d - r) / b
    return 1.0 - x * x * (3.0 - 2.0 * x)


@njit(cache=True, error_model="numpy")
def segment_forces(P, L0, k, out):
    """``f_i = k (|d_i| - |d_i^0|) d_i / |d_i|`` of each segment into ``out (N-1, 3)``.

    ``F_wp,i = f_i - f_{i-1}`` (restoring sign; ``f_{-1} = f_{N-1} = 0``).
    """
    for i in range(P.shape[0] - 1):
        dx, dy, dz = P[i + 1, 0] - P[i, 0], P[i + 1, 1] - P[i, 1], P[i + 1, 2] - P[i, 2]
        length = np.sqrt(dx * dx + dy * dy + dz * dz)
        s = k * (length - L0[i]) / length if length > 0.0 else 0.0
        out[i, 0], out[i, 1], out[i, 2] = s * dx, s * dy, s * dz


@njit(cache=True, error_model="numpy")
def curvature_terms(P, c0, k_ang, out):
    """``F_ang,i+1 = k_ang (|c_i| - |c_i^0|) c_i / |c_i|`` into ``out[i + 1]`` (``out (N, 3)``, ends 0)."""
    for i in range(P.shape[0] - 2):
        cx = 0.5 * (P[i + 2, 0] - 2.0 * P[i + 1, 0] + P[i, 0])
        cy = 0.5 * (P[i + 2, 1] - 2.0 * P[i + 1, 1] + P[i, 1])
        cz = 0.5 * (P[i + 2, 2] - 2.0 * P[i + 1, 2] + P[i, 2])
        nc = np.sqrt(cx * cx + cy * cy + cz * cz)
        s = k_ang * (nc - c0[i]) / nc if nc > 0.0 else 0.0
        out[i + 1, 0], out[i + 1, 1], out[i + 1, 2] = s * cx, s * cy, s * cz


@njit(cache=True)
def rest_shape(P0):
    """Rest lengths ``|d_i^0| (N-1,)`` and curvature norms ``|c_i^0| (N-2,)`` of the initial path."""
    n = P0.shape[0]
    L0 = np.zeros(max(n - 1, 0))
    c0 = np.zeros(max(n - 2, 0))
    for i in range(n - 1):
        dx, dy, dz = P0[i + 1, 0] - P0[i, 0], P0[i + 1, 1] - P0[i, 1], P0[i + 1, 2] - P0[i, 2]
        L0[i] = np.sqrt(dx * dx + dy * dy + dz * dz)
    for i in range(n - 2):
        cx = 0.5 * (P0[i + 2, 0] - 2.0 * P0[i + 1, 0] + P0[i, 0])
        cy = 0.5 * (P0[i + 2, 1] - 2.0 * P0[i + 1, 1] + P0[i, 1])
        cz = 0.5 * (P0[i + 2, 2] - 2.0 * P0[i + 1, 2] + P0[i, 2])
        c0[i] = np.sqrt(cx * cx + cy * cy + cz * cz)
    return L0, c0


@njit(cache=True)
def internal_forces(P, P0, k, k_ang):
    """``(F_wp, F_ang)``, each ``(N, 3)``, of positions ``P`` against the initial path ``P0``."""
    n = P.shape[0]
    L0, c0 = rest_shape(P0)
    sf = np.zeros((max(n - 1, 0), 3))
    f_ang = np.zeros((n, 3))
    segment_forces(P, L0, k, sf)
    curvature_terms(P, c0, k_ang, f_ang)
    f_wp = np.zeros((n, 3))
    for i in range(n - 1):
        f_wp[i] += sf[i]
        f_wp[i + 1] -= sf[i]
    return f_wp, f_ang


@njit(cache=True, inline="always")
def query(geo, m, x, y, z):
    """Outward unit normal and signed distance ``(nx, ny, nz, sd)`` of world point ``(x, y, z)`` to ``m``.

    Calls the geometry stage's :func:`~gelato.geometry.kernels.local_query` in the object's frame. The
    pose is read as twelve scalars (``_query_one`` takes ``R[m]`` views, which cost reference counting
    on every call: measured 3x slower here).
    """
    wx, wy, wz = x - geo[m, G_POS], y - geo[m, G_POS + 1], z - geo[m, G_POS + 2]
    r00, r01, r02 = geo[m, G_ROT], geo[m, G_ROT + 1], geo[m, G_ROT + 2]
    r10, r11, r12 = geo[m, G_ROT + 3], geo[m, G_ROT + 4], geo[m, G_ROT + 5]
    r20, r21, r22 = geo[m, G_ROT + 6], geo[m, G_ROT + 7], geo[m, G_ROT + 8]
    lx = r00 * wx + r10 * wy + r20 * wz
    ly = r01 * wx + r11 * wy + r21 * wz
    lz = r02 * wx + r12 * wy + r22 * wz
    code = int(geo[m, G_CODE])
    _, _, _, ax, ay, az, sd = local_query(code, geo[m, 1], geo[m, 2], geo[m, 3], lx, ly, lz)
    return r00 * ax + r01 * ay + r02 * az, r10 * ax + r11 * ay + r12 * az, r20 * ax + r21 * ay + r22 * az, sd


@njit(cache=True, inline="always")
def _is_point(geo, m):
    return geo[m, G_CODE] == 0.0 and geo[m, G_PARAMS] == 0.0


@njit(cache=True, inline="always")
def _lower_bound(geo, m, x, y, z):
    """``|p - centre| - bounding radius``: no primitive's signed distance is smaller."""
    dx, dy, dz = x - geo[m, G_POS], y - geo[m, G_POS + 1], z - geo[m, G_POS + 2]
    return np.sqrt(dx * dx + dy * dy + dz * dz) - geo[m, G_RADIUS]


@njit(cache=True)
def vertical_gap(geo, m, point_range, x, y, z, ux, uy, uz):
    """Height of ``(x, y, z)`` along ``u`` above object ``m``'s surface, if the point is over its footprint.

    The surface is the first one met when coming down along ``-u`` from above the object (sphere
    tracing on the exact distance, from the top of the bounding ball). A point object (point-based
    mode) has a disc of ``point_range`` metres as its footprint.

    Returns:
        ``(over_footprint, gap_m)``; the gap is negative below the top surface.
    """
    px, py, pz = geo[m, G_POS], geo[m, G_POS + 1], geo[m, G_POS + 2]
    wx, wy, wz = x - px, y - py, z - pz
    h0 = wx * ux + wy * uy + wz * uz
    lx, ly, lz = wx - h0 * ux, wy - h0 * uy, wz - h0 * uz
    lateral = np.sqrt(lx * lx + ly * ly + lz * lz)
    if _is_point(geo, m):
        return lateral <= point_range, h0
    radius = geo[m, G_RADIUS]
    if not np.isfinite(radius):  # infinite plane: exact gap along u when u is not parallel to it
        nx, ny, nz, sd = query(geo, m, x, y, z)
        facing = nx * ux + ny * uy + nz * uz
        if facing < 1e-6:
            return False, 0.0
        return True, sd / facing
    if lateral > radius:
        return False, 0.0
    top = radius + 1e-3
    sx, sy, sz = px + lx + top * ux, py + ly + top * uy, pz + lz + top * uz
    tau = 0.0
    for _ in range(_TRACE_STEPS):
        sd = query(geo, m, sx - tau * ux, sy - tau * uy, sz - tau * uz)[3]
        if sd < _TRACE_HIT_M:
            return True, h0 - (top - tau)
        tau += sd
        if tau > 2.0 * top:
            return False, 0.0
    return False, 0.0


@njit(cache=True)
def object_reach(fields, geo):
    """Per object, how far from its surface anything acts, and where only constant terms act.

    Returns:
        ``(M, 2)``: column 0 ``reach`` — beyond it nothing acts on a waypoint; column 1 ``flat_hi`` —
        for ``repulsion range <= d <= flat_hi`` only speed fields at full weight act (``-inf`` where
        some field depends on the distance to the object).
    """
    n_obj = geo.shape[0]
    out = np.empty((n_obj, 2))
    has_speed = np.zeros(n_obj, dtype=np.bool_)
    for m in range(n_obj):
        out[m, 0], out[m, 1] = geo[m, G_REPULSION], np.inf
    for f in range(fields.shape[0]):
        m, kind = int(fields[f, COL_TARGET]), int(fields[f, COL_KIND])
        if m < 0 or kind == KIND_CARTESIAN:  # Cartesian locality is fixed on the initial path
            continue
        if kind == KIND_FARTHER:
            r = fields[f, COL_GOAL]
            out[m, 1] = -np.inf
        elif kind in (KIND_ABOVE, KIND_BELOW):
            # acts within the clearance of the surface; a point object's footprint is the range wide
            r = fields[f, COL_GOAL] + (fields[f, COL_RANGE] if _is_point(geo, m) else 0.0)
            out[m, 1] = -np.inf
        elif kind == KIND_SPEED:
            r = fields[f, COL_RANGE] + fields[f, COL_BLEND]
            has_speed[m] = True
            out[m, 1] = min(out[m, 1], fields[f, COL_RANGE])
        else:  # KIND_CLOSER: its waypoints are pinned to the target (see solve_loop)
            r = 0.0
            out[m, 1] = -np.inf
        out[m, 0] = max(out[m, 0], r)
    for m in range(n_obj):
        if not has_speed[m]:
            out[m, 1] = -np.inf
    return out


@njit(cache=True)
def field_locality(P0, fields, geo, fix_goal):
    """``(F, N)`` weight ``s_i`` of each Cartesian and ``closer`` field per waypoint of the initial path.

    The region these fields act on is decided on the path given to the solve: ``s_i = phi(d_i^0)``
    near a target (1 for a Cartesian shift without one). Measured on the moving path instead, the
    region of ``closer`` grows as the path approaches (a slow creep, 700 iterations instead of 300 on
    the paper's scenes). A Cartesian weight is also multiplied by a smoothstep in the arc length from
    the fixed start (and from the goal when it is fixed) over ``COL_RAMP`` of the path's length, so a
    shift fades in instead of kinking next to a waypoint that cannot move.
    """
    n, n_f = P0.shape[0], fields.shape[0]
    loc = np.zeros((n_f, n))
    arc = np.zeros(n)
    for i in range(1, n):
        dx, dy, dz = P0[i, 0] - P0[i - 1, 0], P0[i, 1] - P0[i - 1, 1], P0[i, 2] - P0[i - 1, 2]
        arc[i] = arc[i - 1] + np.sqrt(dx * dx + dy * dy + dz * dz)
    for f in range(n_f):
        kind = int(fields[f, COL_KIND])
        if kind != KIND_CARTESIAN and kind != KIND_CLOSER:
            continue
        m = int(fields[f, COL_TARGET])
        rng, blend = fields[f, COL_RANGE], fields[f, COL_BLEND]
        ramp = fields[f, COL_RAMP] * arc[n - 1] if kind == KIND_CARTESIAN else 0.0
        for i in range(n):
            if m < 0:
                w = 1.0
            elif _lower_bound(geo, m, P0[i, 0], P0[i, 1], P0[i, 2]) <= rng + blend:
                w = falloff(query(geo, m, P0[i, 0], P0[i, 1], P0[i, 2])[3], rng, blend)
            else:
                continue
            if ramp > 0.0:
                w *= falloff(ramp - arc[i], 0.0, ramp)
                if fix_goal:
                    w *= falloff(ramp - (arc[n - 1] - arc[i]), 0.0, ramp)
            loc[f, i] = w
    return loc


@njit(cache=True, error_model="numpy")
def external_pass(
    P, P0, fields, locality, geo, reach, skip, cache, k_self, k_obs, max_step, it, out, out_logv
):
    """``F_ext (N, 3)`` into ``out`` and the speed log-factor ``(N,)`` into ``out_logv`` at positions ``P``.

    Each object is queried once per waypoint and its answer shared by the repulsion and every field on
    it. A waypoint ``D`` metres beyond ``reach[m, 0]`` cannot come within reach for ``D / max_step``
    iterations (no waypoint moves farther per iteration), and one inside the flat band of ``m`` (only
    full-weight speed fields act) stays in it as long: ``skip (N, M + 1)`` holds the iteration until which
    the pair needs no query (-1: never skip, a ``closer`` field acts on the pair; its last column:
    until when the waypoint needs no object at all), and ``cache (N, M)`` the distance of a flat pair
    (``-inf`` otherwise).
    Both shortcuts are exact, not approximations.
    """
    n_obj = geo.shape[0]
    near, sdm, nrm = np.zeros(n_obj, dtype=np.bool_), np.zeros(n_obj), np.zeros((n_obj, 3))
    for i in range(P.shape[0]):
        x, y, z = P[i, 0], P[i, 1], P[i, 2]
        fx = fy = fz = 0.0
        logv = 0.0  # targeted speed fields: the more specific words
        logv_global = 0.0  # speed fields without a target, which give way to them (1 - sum of weights)
        zoned = 0.0
        # column n_obj of skip: until when no object at all needs this waypoint (one test, not M)
        quiet = skip[i, n_obj] > it
        until = np.iinfo(np.int64).max
        for m in range(0 if quiet else n_obj):
            pinned = skip[i, m] < 0  # a closer field acts here: query every iteration
            near[m] = False
            if skip[i, m] > it:
                if cache[i, m] > -np.inf:
                    near[m] = True
                    sdm[m] = cache[i, m]
                    until = it
                else:
                    until = min(until, skip[i, m])
                continue
            cache[i, m] = -np.inf
            lower = _lower_bound(geo, m, x, y, z)
            if lower > reach[m, 0] and not pinned:
                skip[i, m] = it + int((lower - reach[m, 0]) / max_step)
                until = min(until, skip[i, m])
                continue
            nx, ny, nz, sd = query(geo, m, x, y, z)
            if sd > reach[m, 0] and not pinned:
                skip[i, m] = it + int((sd - reach[m, 0]) / max_step)
                until = min(until, skip[i, m])
                continue
            until = it
            near[m] = True
            sdm[m] = sd
            nrm[m, 0], nrm[m, 1], nrm[m, 2] = nx, ny, nz
            r = geo[m, G_REPULSION]
            if sd < r:  # always-on obstacle repulsion: k_obs (r - d) n for d < r
                s = k_obs * (r - sd)
                fx += s * nx
                fy += s * ny
                fz += s * nz
            elif sd <= reach[m, 1] and not pinned:
                skip[i, m] = it + int(min(sd - r, reach[m, 1] - sd) / max_step)
                cache[i, m] = sd
        if not quiet:
            skip[i, n_obj] = until
        for f in range(fields.shape[0]):
            kind = int(fields[f, COL_KIND])
            g = fields[f, COL_GAIN]
            ux, uy, uz = fields[f, COL_UX], fields[f, COL_UX + 1], fields[f, COL_UX + 2]
            if kind == KIND_CARTESIAN:
                # k_self A s u cancels F_self at the shifted path; k_c (A s - delta.u) u holds it there
                s_i = locality[f, i]
                if s_i == 0.0:
                    continue
                a = fields[f, COL_AMOUNT] * s_i
                moved = (x - P0[i, 0]) * ux + (y - P0[i, 1]) * uy + (z - P0[i, 2]) * uz
                mag = k_self * a + g * (a - moved)
                fx += mag * ux
                fy += mag * uy
                fz += mag * uz
                continue
            m = int(fields[f, COL_TARGET])
            if m < 0:  # a global speed change
                if kind == KIND_SPEED:
                    logv_global += fields[f, COL_EXPONENT] * fields[f, COL_LOG_FACTOR]
                continue
            if quiet or not near[m]:
                continue
            goal = fields[f, COL_GOAL]
            if kind in (KIND_ABOVE, KIND_BELOW):
                footprint = fields[f, COL_RANGE]  # used by point objects only
                if sdm[m] > goal + (footprint if _is_point(geo, m) else 0.0):
                    continue
                hit, gap = vertical_gap(geo, m, footprint, x, y, z, ux, uy, uz)
                if hit and gap < goal:
                    mag = g * (goal - gap)
                    fx += mag * ux
                    fy += mag * uy
                    fz += mag * uz
                continue
            sd = sdm[m]
            rng, blend = fields[f, COL_RANGE], fields[f, COL_BLEND]
            if kind == KIND_SPEED:
                weight = falloff(sd, rng, blend)
                logv += fields[f, COL_EXPONENT] * weight * fields[f, COL_LOG_FACTOR]
                zoned += weight
                continue
            if kind == KIND_CLOSER:  # pull along -n towards the goal, weight s_i from the initial path
                mag = -g * locality[f, i] * (sd - goal)
            else:  # KIND_FARTHER: push along n out to the goal distance
                mag = g * (goal - sd) if sd < goal else 0.0
            fx += mag * nrm[m, 0]
            fy += mag * nrm[m, 1]
            fz += mag * nrm[m, 2]
        out[i, 0], out[i, 1], out[i, 2] = fx, fy, fz
        out_logv[i] = logv + max(0.0, 1.0 - zoned) * logv_global


@njit(cache=True, export="external_forces")
def external_forces(P, P0, fields, geo, k_self, k_obs):
    """``F_ext (N, 3)`` and the speed log-factor ``(N,)`` at positions ``P`` (initial path ``P0``)."""
    n, n_obj = P.shape[0], geo.shape[0]
    out, out_logv = np.zeros((n, 3)), np.zeros(n)
    reach = object_reach(fields, geo)
    reach[:, 1] = -np.inf
    skip = np.zeros((n, n_obj + 1), dtype=np.int64)
    cache = np.full((n, n_obj), -np.inf)
    # np.bool_ / np.int64, not the literals False / 0: numba would compile field_locality and
    # external_pass again for literal arguments instead of sharing solve_loop's specialisations
    locality = field_locality(P0, fields, geo, np.bool_(False))
    for f in range(fields.shape[0]):  # closer fields need their target's distance every iteration
        if int(fields[f, COL_KIND]) == KIND_CLOSER:
            for i in range(n):
                if locality[f, i] > 0.0:
                    skip[i, int(fields[f, COL_TARGET])] = -1
    it = np.int64(0)
    external_pass(P, P0, fields, locality, geo, reach, skip, cache, k_self, k_obs, 1.0, it, out, out_logv)
    return out, out_logv


@njit(cache=True, error_model="numpy", export="solve_loop")
def solve_loop(
    W0, fields, geo, k, k_ang, k_self, k_speed, k_obs, eta, iterations, tol, max_step, fix_goal, W, norms
):
    """Algorithm 1 from ``W0 (N, 4)`` into ``W (N, 4)``.

    Jacobi: every term of iteration ``j`` is computed from ``xi^(j)`` before any waypoint moves.
    ``norms (5,)`` receives the Frobenius norms of ``F_wp, F_ang, F_ext, F_self, F_v`` over the
    movable waypoints at the last iteration. The speed channel ends at its fixed point
    ``v0 exp(logv)`` evaluated on the final path (it is linear and drives nothing else), so a speed
    ``factor`` is met exactly rather than to the tolerance.

    Returns:
        ``(iterations_run, converged)``.
    """
    n, n_obj = W0.shape[0], geo.shape[0]
    if W.shape[0] != n or W.shape[1] != W0.shape[1]:
        raise ValueError("W must have the shape of W0")
    # an element loop, not ``W[:, :] = W0``: a slice assignment compiles numba's shape-error message
    # formatting (string code), about a quarter of this kernel's compile time
    for i in range(n):
        for c in range(W0.shape[1]):
            W[i, c] = W0[i, c]
    L0, c0 = rest_shape(W0)
    locality = field_locality(W0, fields, geo, fix_goal)
    reach = object_reach(fields, geo)
    skip = np.zeros((n, n_obj + 1), dtype=np.int64)
    for f in range(fields.shape[0]):  # closer fields need their target's distance every iteration
        if int(fields[f, COL_KIND]) == KIND_CLOSER:
            for i in range(n):
                if locality[f, i] > 0.0:
                    skip[i, int(fields[f, COL_TARGET])] = -1
    cache = np.full((n, n_obj), -np.inf)
    f_ext, logvs = np.zeros((n, 3)), np.zeros(n)
    last_logv, target_v = np.zeros(n), W0[:, 3].copy()
    sf = np.zeros((max(n - 1, 0), 3))
    f_ang = np.zeros((n, 3))
    last = n - 1 if fix_goal else n
    max_step2 = max_step * max_step
    done = 0
    converged = False
    for j in range(iterations):
        segment_forces(W, L0, k, sf)
        curvature_terms(W, c0, k_ang, f_ang)
        external_pass(
            W, W0, fields, locality, geo, reach, skip, cache, k_self, k_obs, max_step, j, f_ext, logvs
        )
        s_wp = s_ang = s_ext = s_self = s_v = 0.0
        step_max2 = 0.0
        for i in range(n):
            # speed channel: F_v = k_speed (v0 exp(logv) - v); exp only when logv changed
            if logvs[i] != last_logv[i]:
                last_logv[i] = logvs[i]
                target_v[i] = W0[i, 3] * np.exp(logvs[i])
            fv = k_speed * (target_v[i] - W[i, 3])
            dv = eta * fv
            W[i, 3] += dv
            s_v += fv * fv
            if dv * dv > step_max2:
                step_max2 = dv * dv
            if i == 0 or i >= last:
                continue
            # F_wp,i = f_i - f_{i-1} (i >= 1 here; f_{N-1} = 0)
            ax, ay, az = -sf[i - 1, 0], -sf[i - 1, 1], -sf[i - 1, 2]
            if i < n - 1:
                ax, ay, az = ax + sf[i, 0], ay + sf[i, 1], az + sf[i, 2]
            bx, by, bz = f_ang[i, 0], f_ang[i, 1], f_ang[i, 2]
            ex, ey, ez = f_ext[i, 0], f_ext[i, 1], f_ext[i, 2]
            x, y, z = W[i, 0], W[i, 1], W[i, 2]
            gx, gy, gz = k_self * (W0[i, 0] - x), k_self * (W0[i, 1] - y), k_self * (W0[i, 2] - z)
            s_wp += ax * ax + ay * ay + az * az
            s_ang += bx * bx + by * by + bz * bz
            s_ext += ex * ex + ey * ey + ez * ez
            s_self += gx * gx + gy * gy + gz * gz
            sx = eta * (ax + bx + ex + gx)
            sy = eta * (ay + by + ey + gy)
            sz = eta * (az + bz + ez + gz)
            step2 = sx * sx + sy * sy + sz * sz
            if step2 > max_step2:  # clamp the step to max_step
                scale = max_step / np.sqrt(step2)
                sx, sy, sz, step2 = sx * scale, sy * scale, sz * scale, max_step2
            W[i, 0] = x + sx
            W[i, 1] = y + sy
            W[i, 2] = z + sz
            if step2 > step_max2:
                step_max2 = step2
        done += 1
        norms[0], norms[1], norms[2] = np.sqrt(s_wp), np.sqrt(s_ang), np.sqrt(s_ext)
        norms[3], norms[4] = np.sqrt(s_self), np.sqrt(s_v)
        if step_max2 < tol * tol:
            converged = True
            break
    # the speed channel is linear and coupled to nothing: set it to its fixed point at the final path
    if done:
        external_pass(
            W, W0, fields, locality, geo, reach, skip, cache, k_self, k_obs, max_step, done, f_ext, logvs
        )
        for i in range(n):
            W[i, 3] = W0[i, 3] * np.exp(logvs[i]) if logvs[i] != 0.0 else W0[i, 3]
    return done, converged
