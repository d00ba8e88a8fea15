"""Compiled safety check and repair, run once after the iterations of a solve.

The guarantee of :func:`gelato.engine.solve`: every waypoint, and every point of every segment, keeps
at least the margin from every real primitive — or ``safe`` is false. Segments are sampled ``h <=
spacing`` metres apart and a sample must keep ``margin + h/2``: a signed distance is 1-Lipschitz, so
no point of the segment (at most ``h/2`` from a sample) then comes closer than the margin. Both
functions take the object table ``geo (M, GEO_COLUMNS)`` of :mod:`gelato.engine.kernels`.
"""

from __future__ import annotations

import numpy as np

from gelato.engine.kernels import _lower_bound, query
from gelato.geometry._jit import njit  # numba's, deferred (see gelato.geometry.kernel_cache)

__all__ = ["clearance_scan", "repair"]


@njit(cache=True)
def _length(P, i):
    dx, dy, dz = P[i + 1, 0] - P[i, 0], P[i + 1, 1] - P[i, 1], P[i + 1, 2] - P[i, 2]
    return np.sqrt(dx * dx + dy * dy + dz * dz)


@njit(cache=True)
def _n_samples(P, i, spacing):
    return max(int(np.ceil(_length(P, i) / spacing)), 2)


@njit(cache=True, export="clearance_scan")
def clearance_scan(P, geo, margin, spacing, exempt):
    """Safety of a path ``P (N, >=3)`` against the primitives, at the waypoints and along the segments.

    A waypoint flagged in ``exempt (N,)`` (a fixed end that was already closer than the margin) need not
    keep the margin, and its segments need only stay outside.

    Returns:
        ``(min_clearance_m, penetrating_waypoints, violations)``: the smallest signed distance seen,
        the number of waypoints inside some solid, and the number of points below their threshold.
    """
    n, n_obj = P.shape[0], geo.shape[0]
    best = np.inf
    penetrating = 0
    violations = 0
    for i in range(n):
        inside = False
        for m in range(n_obj):
            sd = query(geo, m, P[i, 0], P[i, 1], P[i, 2])[3]
            best = min(best, sd)
            inside = inside or sd < 0.0
            if sd < margin and not exempt[i]:
                violations += 1
        if inside:
            penetrating += 1
    for i in range(n - 1):
        n_s = _n_samples(P, i, spacing)
        half = 0.5 * _length(P, i) / n_s  # no point of the segment is farther from a sample
        threshold = half if (exempt[i] or exempt[i + 1]) else margin + half
        for s in range(1, n_s):
            t = s / n_s
            x = (1.0 - t) * P[i, 0] + t * P[i + 1, 0]
            y = (1.0 - t) * P[i, 1] + t * P[i + 1, 1]
            z = (1.0 - t) * P[i, 2] + t * P[i + 1, 2]
            for m in range(n_obj):
                lower = _lower_bound(geo, m, x, y, z)
                if lower > best and lower > threshold:
                    continue
                sd = query(geo, m, x, y, z)[3]
                best = min(best, sd)
                if sd < threshold:
                    violations += 1
    return best, penetrating, violations


@njit(cache=True, export="repair")
def repair(P, movable, exempt, geo, margin, spacing, rounds):
    """Project a path ``P (N, >=3)`` in place until it keeps ``margin`` from every primitive.

    A waypoint closer than the margin moves out along the normal to a little past it; the deepest
    sample of a segment below its threshold (``margin + h/2``) moves the segment's two ends by the
    least-norm split of its deficit (weights ``(1 - t, t)``). Waypoints with ``movable`` false never
    move; a segment at an exempt end is left alone (moving its other end cannot clear it).

    Returns:
        ``(passes, clean)``: the passes run and whether the last one found nothing to fix.
    """
    n, n_obj = P.shape[0], geo.shape[0]
    push = margin * (1.0 + 1e-3) + 1e-7  # what a fix aims for: a little past the margin
    for r in range(rounds):
        moved = False
        for i in range(n):
            if not movable[i]:
                continue
            for m in range(n_obj):
                if _lower_bound(geo, m, P[i, 0], P[i, 1], P[i, 2]) >= margin:
                    continue
                nx, ny, nz, sd = query(geo, m, P[i, 0], P[i, 1], P[i, 2])
                if sd < margin:
                    d = push - sd
                    P[i, 0] += d * nx
                    P[i, 1] += d * ny
                    P[i, 2] += d * nz
                    moved = True
        for i in range(n - 1):
            if not (movable[i] or movable[i + 1]) or exempt[i] or exempt[i + 1]:
                continue
            n_s = _n_samples(P, i, spacing)
            need = margin + 0.5 * _length(P, i) / n_s  # see the module docstring
            worst, wt, wx, wy, wz = need, 0.0, 0.0, 0.0, 0.0  # the deepest sample below its need
            for s in range(1, n_s):
                t = s / n_s
                x = (1.0 - t) * P[i, 0] + t * P[i + 1, 0]
                y = (1.0 - t) * P[i, 1] + t * P[i + 1, 1]
                z = (1.0 - t) * P[i, 2] + t * P[i + 1, 2]
                for m in range(n_obj):
                    if _lower_bound(geo, m, x, y, z) >= worst:
                        continue
                    nx, ny, nz, sd = query(geo, m, x, y, z)
                    if sd < worst:
                        worst, wt, wx, wy, wz = sd, t, nx, ny, nz
            if worst < need:
                d = need * (1.0 + 1e-3) + 1e-7 - worst
                a = (1.0 - wt) if movable[i] else 0.0
                b = wt if movable[i + 1] else 0.0
                # least-norm split; next to a fixed end (a or b = 0) it would move the free end by
                # d / t, which diverges near that end: cap the move at 2 d per pass
                scale = d / max(a * a + b * b, 0.5)
                P[i, 0] += a * scale * wx
                P[i, 1] += a * scale * wy
                P[i, 2] += a * scale * wz
                P[i + 1, 0] += b * scale * wx
                P[i + 1, 1] += b * scale * wy
                P[i + 1, 2] += b * scale * wz
                moved = True
        if not moved:
            return r + 1, True
    return rounds, False
