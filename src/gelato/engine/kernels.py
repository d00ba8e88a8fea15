"""Compiled hot loop of the engine: the fields and the iterations of Algorithm 1, the safety repair.

Everything that runs ``N waypoints x M objects x J iterations`` lives here, in numba, and calls the
geometry stage's closest-point kernel (:func:`gelato.geometry.kernels.local_query`) directly. The Python
modules around it (:mod:`~gelato.engine.fields`, :mod:`~gelato.engine.solve`) only pack arrays.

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
"""

from __future__ import annotations

import numpy as np
from numba import njit

from gelato.geometry.kernels import local_query

__all__ = [
    "COL_AMOUNT",
    "COL_BLEND",
    "COL_EXPONENT",
    "COL_GAIN",
    "COL_GOAL",
    "COL_LOG_FACTOR",
    "COL_RANGE",
    "COL_UX",
    "KIND_ABOVE",
    "KIND_BELOW",
    "KIND_CARTESIAN",
    "KIND_CLOSER",
    "KIND_FARTHER",
    "KIND_SPEED",
    "N_COLUMNS",
    "clearance_scan",
    "curvature_forces",
    "external_forces",
    "falloff",
    "repair",
    "solve_loop",
    "spring_forces",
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
N_COLUMNS = 10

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


@njit(cache=True)
def spring_forces(P, L0, k, out):
    """Add ``F_wp`` (restoring sign) for positions ``P (N, >=3)`` and rest lengths ``L0 (N-1,)`` to ``out``."""
    for i in range(P.shape[0] - 1):
        dx, dy, dz = P[i + 1, 0] - P[i, 0], P[i + 1, 1] - P[i, 1], P[i + 1, 2] - P[i, 2]
        length = np.sqrt(dx * dx + dy * dy + dz * dz)
        if length <= 0.0:
            continue
        s = k * (length - L0[i]) / length
        out[i, 0] += s * dx
        out[i, 1] += s * dy
        out[i, 2] += s * dz
        out[i + 1, 0] -= s * dx
        out[i + 1, 1] -= s * dy
        out[i + 1, 2] -= s * dz


@njit(cache=True)
def curvature_forces(P, c0, k_ang, out):
    """Add ``F_ang`` for positions ``P (N, >=3)`` and initial ``|c_i^0| (N-2,)`` to ``out``."""
    for i in range(P.shape[0] - 2):
        cx = 0.5 * (P[i + 2, 0] - 2.0 * P[i + 1, 0] + P[i, 0])
        cy = 0.5 * (P[i + 2, 1] - 2.0 * P[i + 1, 1] + P[i, 1])
        cz = 0.5 * (P[i + 2, 2] - 2.0 * P[i + 1, 2] + P[i, 2])
        nc = np.sqrt(cx * cx + cy * cy + cz * cz)
        if nc <= 0.0:
            continue
        s = k_ang * (nc - c0[i]) / nc
        out[i + 1, 0] += s * cx
        out[i + 1, 1] += s * cy
        out[i + 1, 2] += s * cz


@njit(cache=True, inline="always")
def _query(codes, prms, poses, m, x, y, z):
    """Outward normal and signed distance of world point ``(x, y, z)`` to object ``m``.

    ``poses (M, 12)`` holds ``R_world_local`` row-major then the position. Reading the pose as twelve
    scalars (rather than ``_query_one``'s ``R[m]`` views) keeps it in registers: measured 3x faster.
    """
    wx, wy, wz = x - poses[m, 9], y - poses[m, 10], z - poses[m, 11]
    r00, r01, r02 = poses[m, 0], poses[m, 1], poses[m, 2]
    r10, r11, r12 = poses[m, 3], poses[m, 4], poses[m, 5]
    r20, r21, r22 = poses[m, 6], poses[m, 7], poses[m, 8]
    lx = r00 * wx + r10 * wy + r20 * wz
    ly = r01 * wx + r11 * wy + r21 * wz
    lz = r02 * wx + r12 * wy + r22 * wz
    _, _, _, ax, ay, az, sd = local_query(codes[m], prms[m, 0], prms[m, 1], prms[m, 2], lx, ly, lz)
    return r00 * ax + r01 * ay + r02 * az, r10 * ax + r11 * ay + r12 * az, r20 * ax + r21 * ay + r22 * az, sd


@njit(cache=True)
def vertical_gap(codes, prms, poses, radii, m, point_range, x, y, z, ux, uy, uz):
    """Height of ``(x, y, z)`` along ``u`` above object ``m``'s surface, if the point is over its footprint.

    The surface is the first one met when coming down along ``-u`` from above the object (sphere
    tracing on the exact distance, from the top of the bounding ball). A point object (a sphere of
    radius 0, point-based mode) has a disc of ``point_range`` metres as its footprint.

    Returns:
        ``(over_footprint, gap_m)``; the gap is negative below the top surface.
    """
    wx, wy, wz = x - poses[m, 9], y - poses[m, 10], z - poses[m, 11]
    h0 = wx * ux + wy * uy + wz * uz
    lx, ly, lz = wx - h0 * ux, wy - h0 * uy, wz - h0 * uz
    lateral = np.sqrt(lx * lx + ly * ly + lz * lz)
    if codes[m] == 0 and prms[m, 0] == 0.0:
        return lateral <= point_range, h0
    radius = radii[m]
    if not np.isfinite(radius):  # infinite plane: exact gap along u when u is not parallel to it
        nx, ny, nz, sd = _query(codes, prms, poses, m, x, y, z)
        facing = nx * ux + ny * uy + nz * uz
        if facing < 1e-6:
            return False, 0.0
        return True, sd / facing
    if lateral > radius:
        return False, 0.0
    top = radius + 1e-3
    sx, sy, sz = poses[m, 9] + lx + top * ux, poses[m, 10] + ly + top * uy, poses[m, 11] + lz + top * uz
    tau = 0.0
    for _ in range(_TRACE_STEPS):
        sd = _query(codes, prms, poses, m, sx - tau * ux, sy - tau * uy, sz - tau * uz)[3]
        if sd < _TRACE_HIT_M:
            return True, h0 - (top - tau)
        tau += sd
        if tau > 2.0 * top:
            return False, 0.0
    return False, 0.0


@njit(cache=True)
def object_reach(kinds, targets, fparams, rep_range, codes, prms):
    """``(M,)`` distance from each object's surface beyond which nothing acts on a waypoint, metres."""
    reach = rep_range.copy()
    for f in range(kinds.shape[0]):
        m = targets[f]
        if m < 0 or kinds[f] == KIND_CARTESIAN:  # Cartesian locality is fixed on the initial path
            continue
        kind = kinds[f]
        if kind == KIND_FARTHER:
            r = fparams[f, COL_GOAL]
        elif kind == KIND_ABOVE or kind == KIND_BELOW:
            # acts within the clearance of the surface; a point object's footprint is the range wide
            is_point = codes[m] == 0 and prms[m, 0] == 0.0
            r = fparams[f, COL_GOAL] + (fparams[f, COL_RANGE] if is_point else 0.0)
        else:
            r = fparams[f, COL_RANGE] + fparams[f, COL_BLEND]
        reach[m] = max(reach[m], r)
    return reach


@njit(cache=True)
def external_forces(
    P, P0, kinds, targets, fparams, locality, codes, prms, poses, radii, rep_range, reach,
    k_self, k_obs, max_step, iteration, skip_until, out, out_logv,
):  # fmt: skip
    """``F_ext`` ``(N, 3)`` into ``out`` and the speed channel's log-factor ``(N,)`` into ``out_logv``.

    ``locality (F, N)`` holds each Cartesian field's weight per waypoint (1 without a target). Each
    object is queried once per waypoint and the answer shared by the repulsion and every field on it.
    A waypoint whose distance to an object exceeds ``reach[m]`` by ``D`` cannot come within reach for
    ``D / max_step`` iterations (no waypoint moves farther per iteration), so ``skip_until (N, M)``
    skips those queries: exact, not an approximation.
    """
    n_obj = codes.shape[0]
    near = np.zeros(n_obj, dtype=np.bool_)
    sdm = np.zeros(n_obj)
    nrm = np.zeros((n_obj, 3))
    for i in range(P.shape[0]):
        x, y, z = P[i, 0], P[i, 1], P[i, 2]
        fx = fy = fz = 0.0
        logv = 0.0
        for m in range(n_obj):
            near[m] = False
            if skip_until[i, m] > iteration:
                continue
            dx, dy, dz = x - poses[m, 9], y - poses[m, 10], z - poses[m, 11]
            lower = np.sqrt(dx * dx + dy * dy + dz * dz) - radii[m]  # sd >= lower for every primitive
            if lower > reach[m]:
                skip_until[i, m] = iteration + int((lower - reach[m]) / max_step)
                continue
            nx, ny, nz, sd = _query(codes, prms, poses, m, x, y, z)
            if sd > reach[m]:
                skip_until[i, m] = iteration + int((sd - reach[m]) / max_step)
                continue
            near[m] = True
            sdm[m] = sd
            nrm[m, 0], nrm[m, 1], nrm[m, 2] = nx, ny, nz
            # always-on obstacle repulsion: k_obs (r - d) n for d < r
            r = rep_range[m]
            if sd < r:
                s = k_obs * (r - sd)
                fx += s * nx
                fy += s * ny
                fz += s * nz
        for f in range(kinds.shape[0]):
            kind = kinds[f]
            g = fparams[f, COL_GAIN]
            ux, uy, uz = fparams[f, COL_UX], fparams[f, COL_UX + 1], fparams[f, COL_UX + 2]
            if kind == KIND_CARTESIAN:
                # k_self A s u cancels F_self at the shifted path; k_c (A s - delta.u) u holds it there
                s_i = locality[f, i]
                if s_i == 0.0:
                    continue
                a = fparams[f, COL_AMOUNT] * s_i
                moved = (x - P0[i, 0]) * ux + (y - P0[i, 1]) * uy + (z - P0[i, 2]) * uz
                mag = k_self * a + g * (a - moved)
                fx += mag * ux
                fy += mag * uy
                fz += mag * uz
                continue
            m = targets[f]
            if m < 0:  # a global speed change
                if kind == KIND_SPEED:
                    logv += fparams[f, COL_EXPONENT] * fparams[f, COL_LOG_FACTOR]
                continue
            if not near[m]:
                continue
            goal = fparams[f, COL_GOAL]
            if kind == KIND_ABOVE or kind == KIND_BELOW:
                footprint = fparams[f, COL_RANGE]  # used by point objects only
                hit, gap = vertical_gap(codes, prms, poses, radii, m, footprint, x, y, z, ux, uy, uz)
                if hit and gap < goal:
                    mag = g * (goal - gap)
                    fx += mag * ux
                    fy += mag * uy
                    fz += mag * uz
                continue
            sd = sdm[m]
            rng, blend = fparams[f, COL_RANGE], fparams[f, COL_BLEND]
            if kind == KIND_CLOSER:
                # pull along -n towards the goal distance, full weight within the range
                mag = -g * falloff(sd, rng, blend) * (sd - goal)
            elif kind == KIND_FARTHER:
                mag = g * (goal - sd) if sd < goal else 0.0
            else:  # KIND_SPEED
                logv += fparams[f, COL_EXPONENT] * falloff(sd, rng, blend) * fparams[f, COL_LOG_FACTOR]
                continue
            fx += mag * nrm[m, 0]
            fy += mag * nrm[m, 1]
            fz += mag * nrm[m, 2]
        out[i, 0], out[i, 1], out[i, 2] = fx, fy, fz
        out_logv[i] = logv


@njit(cache=True)
def cartesian_locality(P0, kinds, targets, fparams, codes, prms, poses, radii):
    """``(F, N)`` weight of each Cartesian field at each waypoint of the initial path (0 elsewhere)."""
    n, n_f = P0.shape[0], kinds.shape[0]
    loc = np.zeros((n_f, n))
    for f in range(n_f):
        if kinds[f] != KIND_CARTESIAN:
            continue
        m = targets[f]
        rng, blend = fparams[f, COL_RANGE], fparams[f, COL_BLEND]
        for i in range(n):
            if m < 0:
                loc[f, i] = 1.0
                continue
            dx, dy, dz = P0[i, 0] - poses[m, 9], P0[i, 1] - poses[m, 10], P0[i, 2] - poses[m, 11]
            reach = radii[m] + rng + blend
            if dx * dx + dy * dy + dz * dz > reach * reach:
                continue
            sd = _query(codes, prms, poses, m, P0[i, 0], P0[i, 1], P0[i, 2])[3]
            loc[f, i] = falloff(sd, rng, blend)
    return loc


@njit(cache=True)
def solve_loop(
    W0, kinds, targets, fparams, codes, prms, poses, radii, rep_range,
    k, k_ang, k_self, k_speed, k_obs, eta, iterations, tol, max_step, fix_goal, W, norms,
):  # fmt: skip
    """Algorithm 1 from ``W0 (N, 4)`` into ``W (N, 4)``.

    ``norms (5,)`` receives the Frobenius norms of ``F_wp, F_ang, F_ext, F_self, F_v`` over the movable
    waypoints at the last iteration.

    Returns:
        ``(iterations_run, converged)``.
    """
    n = W0.shape[0]
    W[:, :] = W0
    L0 = np.empty(max(n - 1, 0))
    for i in range(n - 1):
        d = W0[i + 1, :3] - W0[i, :3]
        L0[i] = np.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
    c0 = np.empty(max(n - 2, 0))
    for i in range(n - 2):
        c = 0.5 * (W0[i + 2, :3] - 2.0 * W0[i + 1, :3] + W0[i, :3])
        c0[i] = np.sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2])
    locality = cartesian_locality(W0, kinds, targets, fparams, codes, prms, poses, radii)
    reach = object_reach(kinds, targets, fparams, rep_range, codes, prms)
    skip_until = np.zeros((n, codes.shape[0]), dtype=np.int64)
    f_wp = np.zeros((n, 3))
    f_ang = np.zeros((n, 3))
    f_ext = np.zeros((n, 3))
    logv = np.zeros(n)
    last = n - 1 if fix_goal else n
    max_step2 = max_step * max_step
    done = 0
    converged = False
    for j in range(iterations):
        f_wp[:, :] = 0.0
        f_ang[:, :] = 0.0
        spring_forces(W, L0, k, f_wp)
        curvature_forces(W, c0, k_ang, f_ang)
        external_forces(
            W, W0, kinds, targets, fparams, locality, codes, prms, poses, radii, rep_range, reach,
            k_self, k_obs, max_step, j, skip_until, f_ext, logv,
        )  # fmt: skip
        s_wp = s_ang = s_ext = s_self = s_v = 0.0
        step_max2 = 0.0
        for i in range(1, last):
            gx, gy, gz = (
                k_self * (W0[i, 0] - W[i, 0]),
                k_self * (W0[i, 1] - W[i, 1]),
                k_self * (W0[i, 2] - W[i, 2]),
            )
            ax, ay, az = f_wp[i, 0], f_wp[i, 1], f_wp[i, 2]
            bx, by, bz = f_ang[i, 0], f_ang[i, 1], f_ang[i, 2]
            ex, ey, ez = f_ext[i, 0], f_ext[i, 1], f_ext[i, 2]
            s_wp += ax * ax + ay * ay + az * az
            s_ang += bx * bx + by * by + bz * bz
            s_ext += ex * ex + ey * ey + ez * ez
            s_self += gx * gx + gy * gy + gz * gz
            tx, ty, tz = ax + bx + ex + gx, ay + by + ey + gy, az + bz + ez + gz
            sx, sy, sz = eta * tx, eta * ty, eta * tz
            step2 = sx * sx + sy * sy + sz * sz
            if step2 > max_step2:  # clamp the step to max_step
                scale = max_step / np.sqrt(step2)
                sx, sy, sz, step2 = sx * scale, sy * scale, sz * scale, max_step2
            W[i, 0] += sx
            W[i, 1] += sy
            W[i, 2] += sz
            if step2 > step_max2:
                step_max2 = step2
        for i in range(n):
            target = W0[i, 3] * np.exp(logv[i]) if logv[i] != 0.0 else W0[i, 3]
            fv = k_speed * (target - W[i, 3])
            s_v += fv * fv
            dv = eta * fv
            W[i, 3] += dv
            if dv * dv > step_max2:
                step_max2 = dv * dv
        done += 1
        norms[0], norms[1], norms[2] = np.sqrt(s_wp), np.sqrt(s_ang), np.sqrt(s_ext)
        norms[3], norms[4] = np.sqrt(s_self), np.sqrt(s_v)
        if step_max2 < tol * tol:
            converged = True
            break
    return done, converged


@njit(cache=True)
def _n_samples(P, i, spacing):
    d = P[i + 1, :3] - P[i, :3]
    length = np.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
    return int(np.ceil(length / spacing))


@njit(cache=True)
def clearance_scan(P, codes, prms, poses, radii, margin, spacing, exempt):
    """Safety of a path against the real primitives, at the waypoints and along the segments.

    Segments are sampled at most ``spacing`` metres apart. A waypoint flagged in ``exempt (N,)`` (a
    fixed end that was already closer than the margin) need not keep the margin, and the samples of
    its segments need only stay outside (``>= 0``).

    Returns:
        ``(min_clearance_m, penetrating_waypoints, violations)``: the smallest signed distance seen,
        the number of waypoints inside some solid, and the number of points below their threshold.
    """
    n, n_obj = P.shape[0], codes.shape[0]
    best = np.inf
    penetrating = 0
    violations = 0
    for i in range(n):
        inside = False
        for m in range(n_obj):
            sd = _query(codes, prms, poses, m, P[i, 0], P[i, 1], P[i, 2])[3]
            best = min(best, sd)
            if sd < 0.0:
                inside = True
            if sd < margin and not exempt[i]:
                violations += 1
        if inside:
            penetrating += 1
    for i in range(n - 1):
        n_s = _n_samples(P, i, spacing)
        threshold = 0.0 if (exempt[i] or exempt[i + 1]) else margin
        for s in range(1, n_s):
            t = s / n_s
            x = (1.0 - t) * P[i, 0] + t * P[i + 1, 0]
            y = (1.0 - t) * P[i, 1] + t * P[i + 1, 1]
            z = (1.0 - t) * P[i, 2] + t * P[i + 1, 2]
            for m in range(n_obj):
                dx, dy, dz = x - poses[m, 9], y - poses[m, 10], z - poses[m, 11]
                lower = np.sqrt(dx * dx + dy * dy + dz * dz) - radii[m]  # sd >= this for every primitive
                if lower > best and lower > threshold:
                    continue
                sd = _query(codes, prms, poses, m, x, y, z)[3]
                best = min(best, sd)
                if sd < threshold:
                    violations += 1
    return best, penetrating, violations


@njit(cache=True)
def repair(P, movable, exempt, codes, prms, poses, radii, margin, spacing, rounds):
    """Project a path ``P (N, >=3)`` in place until it keeps ``margin`` from every primitive.

    A waypoint closer than the margin moves out along the normal by its deficit; a segment sample moves
    its two end waypoints by the least-norm split of the deficit (``(1 - t, t)`` weights). Fixed
    waypoints (``movable`` false) never move.

    Returns:
        ``(passes, clean)``: the passes run and whether the last found nothing to fix.
    """
    n, n_obj = P.shape[0], codes.shape[0]
    push = margin * (1.0 + 1e-3) + 1e-7
    for r in range(rounds):
        moved = False
        for i in range(n):
            if not movable[i]:
                continue
            for m in range(n_obj):
                dx, dy, dz = P[i, 0] - poses[m, 9], P[i, 1] - poses[m, 10], P[i, 2] - poses[m, 11]
                if np.sqrt(dx * dx + dy * dy + dz * dz) - radii[m] > push:
                    continue
                nx, ny, nz, sd = _query(codes, prms, poses, m, P[i, 0], P[i, 1], P[i, 2])
                if sd < push:
                    d = push - sd
                    P[i, 0] += d * nx
                    P[i, 1] += d * ny
                    P[i, 2] += d * nz
                    moved = True
        for i in range(n - 1):
            if not (movable[i] or movable[i + 1]):
                continue
            goal = push if not (exempt[i] or exempt[i + 1]) else 1e-7
            n_s = _n_samples(P, i, spacing)
            fixed_one = False
            for s in range(1, n_s):
                t = s / n_s
                x = (1.0 - t) * P[i, 0] + t * P[i + 1, 0]
                y = (1.0 - t) * P[i, 1] + t * P[i + 1, 1]
                z = (1.0 - t) * P[i, 2] + t * P[i + 1, 2]
                for m in range(n_obj):
                    dx, dy, dz = x - poses[m, 9], y - poses[m, 10], z - poses[m, 11]
                    if np.sqrt(dx * dx + dy * dy + dz * dz) - radii[m] > goal:
                        continue
                    nx, ny, nz, sd = _query(codes, prms, poses, m, x, y, z)
                    if sd >= goal:
                        continue
                    d = goal - sd
                    a, b = (1.0 - t) if movable[i] else 0.0, t if movable[i + 1] else 0.0
                    denom = a * a + b * b
                    for c in range(3):
                        nc = nx if c == 0 else (ny if c == 1 else nz)
                        P[i, c] += a * d / denom * nc
                        P[i + 1, c] += b * d / denom * nc
                    moved = True
                    fixed_one = True
                    break
                if fixed_one:
                    break
        if not moved:
            return r + 1, True
    return rounds, False
