"""Compiled safety check and repair, run once after the iterations of a solve.

The guarantee of :func:`gelato.engine.solve`: every waypoint, and points along every segment at most
``spacing`` metres apart, keep at least the margin from every real primitive — or ``safe`` is false.
Both functions take the object table ``geo (M, GEO_COLUMNS)`` of :mod:`gelato.engine.kernels`.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from gelato.engine.kernels import _lower_bound, query

__all__ = ["clearance_scan", "repair"]


@njit(cache=True)
def _n_samples(P, i, spacing):
    dx, dy, dz = P[i + 1, 0] - P[i, 0], P[i + 1, 1] - P[i, 1], P[i + 1, 2] - P[i, 2]
    return int(np.ceil(np.sqrt(dx * dx + dy * dy + dz * dz) / spacing))


@njit(cache=True)
def clearance_scan(P, geo, margin, spacing, exempt):
    """Safety of a path ``P (N, >=3)`` against the primitives, at the waypoints and along the segments.

    A waypoint flagged in ``exempt (N,)`` (a fixed end that was already closer than the margin) need not
    keep the margin, and the samples of its segments need only stay outside (``>= 0``).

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
        threshold = 0.0 if (exempt[i] or exempt[i + 1]) else margin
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


@njit(cache=True)
def repair(P, movable, exempt, geo, margin, spacing, rounds):
    """Project a path ``P (N, >=3)`` in place until it keeps ``margin`` from every primitive.

    A waypoint closer than the margin moves out along the normal by its deficit; a segment sample moves
    its two end waypoints by the least-norm split of the deficit (weights ``(1 - t, t)``). Waypoints
    with ``movable`` false never move.

    Returns:
        ``(passes, clean)``: the passes run and whether the last one found nothing to fix.
    """
    n, n_obj = P.shape[0], geo.shape[0]
    push = margin * (1.0 + 1e-3) + 1e-7
    for r in range(rounds):
        moved = False
        for i in range(n):
            if not movable[i]:
                continue
            for m in range(n_obj):
                if _lower_bound(geo, m, P[i, 0], P[i, 1], P[i, 2]) > push:
                    continue
                nx, ny, nz, sd = query(geo, m, P[i, 0], P[i, 1], P[i, 2])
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
                    if _lower_bound(geo, m, x, y, z) > goal:
                        continue
                    nx, ny, nz, sd = query(geo, m, x, y, z)
                    if sd >= goal:
                        continue
                    d = goal - sd
                    a = (1.0 - t) if movable[i] else 0.0
                    b = t if movable[i + 1] else 0.0
                    # least-norm split; next to a fixed end (a or b = 0) it would move the free end
                    # by d / t, which diverges near that end: cap the move at 2 d per pass
                    scale = d / max(a * a + b * b, 0.5)
                    P[i, 0] += a * scale * nx
                    P[i, 1] += a * scale * ny
                    P[i, 2] += a * scale * nz
                    P[i + 1, 0] += b * scale * nx
                    P[i + 1, 1] += b * scale * ny
                    P[i + 1, 2] += b * scale * nz
                    moved = True
                    fixed_one = True
                    break
                if fixed_one:
                    break
        if not moved:
            return r + 1, True
    return rounds, False
