"""Edits of the path's positions beyond one constraint per object (issue #21; ``docs/edits.md``).

Explicit, not forces, and plain numpy. Two groups, by when they run in :func:`gelato.engine.solver.solve`:

**Shape edits, before the iterations** (:func:`apply_shape_edits`): the path the solve was given is
edited, and Algorithm 1 then runs *from the edited path* — the springs' rest lengths and angles and
``F_self`` all refer to the path handed to the compiled loop, so the band holds the edit instead of
pulling it back. They are applied in the fixed order :data:`SHAPE_ORDER` (the resampling ones first, so
that the later ones, and the observer's views of them, keep waypoint ``i`` matched to waypoint ``i``):

* **stop** — the path cut where it first *comes* within ``within`` (0.1 m) of the target's surface
  (:func:`gelato.engine.where.first_entry`, refined on that segment to the point at that distance),
  resampled along its arc length to the same N (each waypoint at the original's arc fraction of the
  shorter path); the speeds are the original's at the same arc length, and the new goal keeps the
  original goal's speed when the robot was to stop there (below 1 mm/s). A path that never comes that
  near is left as it is (the observer's check fails and says the nearest approach).
* **extend** — the path to its goal, then ``amount`` (0.1 m x intensity when none is given) along the
  direction word or, without one, along the direction of motion at the goal (the chord over the last
  3 cm); resampled to N the same way. Speeds on the extension are the goal's — the mean speed where the
  goal is at rest, and the new goal is at rest again.
* **smooth_corners** — each turn of the course sharper than ``angle_deg`` (30 deg,
  :func:`gelato.engine.where.course_turns`) is rounded by a Gaussian average of the path along its arc
  length (odd reflection at the ends, so the ends stay exactly), blended in over the corner only: the
  smallest width ``sigma`` (4 mm to 6 cm) whose result turns by at most 90 % of the angle there, within
  :attr:`EditDefaults.smooth_max_deviation_m` of where it was and :attr:`EditDefaults.smooth_reach_m` of
  arc of the corner (the sharpest width tried when none is enough: the observer then says so).
* **pattern** — a lateral offset ``A f(2 pi P s / L) b(s)`` along the horizontal direction across the
  motion (``up x`` the chord over 3 cm either side), ``f`` a sine or a triangle wave, ``A`` the amplitude
  (0.02 m x intensity by default), ``P`` the periods (one per 20 cm of path, at least 2), and ``b`` the
  smoothstep blend over the first and last 10 % of the length (the ends stay).

**Projections, after the iterations and the speed shaping** (:func:`enforce_projections`): they must
hold on the returned path, so they run last, alternating with the safety repair (``repair`` then
``project``, up to :data:`ENFORCE_ROUNDS` rounds, ending with a projection — the limits the user gave are
exact; where they and the margin cannot both hold, the solve says ``safe = False``):

* **bound** — every waypoint outside a half-space ``n . p <= c`` is projected onto its plane, the rest
  stay (the least change; segments are then inside too, a half-space being convex). The fixed start is
  not moved (a bound it breaks is a conflict, :mod:`gelato.agents.position_edit_conflicts`).
* **not_over** — the target's footprint (the set of horizontal positions whose vertical line meets the
  solid, :class:`Footprint`) widened by the margin (plus :data:`PROJECTION_BUFFER_M`) is cleared by the
  least lateral change: each stretch of the path over it (waypoints and segment samples) moves along
  the horizontal direction across its chord, to the side that needs the smaller shift, by exactly what
  each point needs (:meth:`Footprint.lateral_bounds`), blended into the path over
  ``max(5 cm, 1.5 x the shift)`` of arc on either side (a smooth bump, never less than a point needs).

Every mask comes from :mod:`gelato.engine.where`; the observer's checks
(:mod:`gelato.agents.position_edit_checks`) and the certified stage's rows
(:mod:`gelato.agents.position_edit_rows`) read the same functions, so the engine and its judges mean
the same waypoints, footprints and half-spaces. The waypoint count N is kept.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.engine import where
from gelato.engine.whole_path import smoothstep
from gelato.errors import ConstraintError
from gelato.geometry.primitives import Capsule, Cone, Cuboid, Cylinder, Plane, Primitive, Sphere
from gelato.scene.model import DIRECTION_WORDS
from gelato.trajectory.spacing import local_spacing, thinned_length

__all__ = [
    "ENFORCE_ROUNDS",
    "POSITION_EDIT_TYPES",
    "PROJECTION_TYPES",
    "RESAMPLING_TYPES",
    "SHAPE_ORDER",
    "EditDefaults",
    "Footprint",
    "HalfSpace",
    "apply_shape_edits",
    "bound_extent_problem",
    "bound_halfspaces",
    "build_position_edit",
    "check_bound_extents",
    "clear_footprint",
    "enforce_projections",
    "extend_direction",
    "extend_path",
    "footprint",
    "lateral_directions",
    "motion_direction",
    "pattern_offsets",
    "pattern_path",
    "places_goal",
    "project_halfspaces",
    "resample_like",
    "scene_extent",
    "shape_stages",
    "smooth_corners_path",
    "stop_cut",
    "stop_path",
]

Array = NDArray[np.float64]
Mask = NDArray[np.bool_]

#: the shape edits, in the order they are applied (before the iterations).
SHAPE_ORDER: tuple[str, ...] = ("stop", "extend", "smooth_corners", "pattern")
#: the projections (after the iterations and the safety repair).
PROJECTION_TYPES: tuple[str, ...] = ("bound", "not_over")
#: every type of this module.
POSITION_EDIT_TYPES: tuple[str, ...] = SHAPE_ORDER + PROJECTION_TYPES
#: the edits that resample the path along its arc length (waypoint i is no longer the original's i).
RESAMPLING_TYPES: tuple[str, ...] = ("stop", "extend")
#: absolute limits: they hold at any intensity (a hold at intensity 0 still projects).
ABSOLUTE_TYPES: tuple[str, ...] = PROJECTION_TYPES

#: a waypoint slower than this (m/s) is at rest.
SPEED_FLOOR_MPS = 1e-3
#: the projections aim this far past their limit (m): the footprint is widened by the margin and this.
PROJECTION_BUFFER_M = 0.002
#: alternations of the projections and the safety repair at most.
ENFORCE_ROUNDS = 4
#: directions of the footprint's support function (a polygon circumscribing it, 3.75 deg apart).
FOOTPRINT_DIRECTIONS = 96
#: the Gaussian widths tried on a corner, metres (the smallest that rounds it is kept).
SMOOTH_SIGMAS_M: tuple[float, ...] = tuple(0.004 * 1.2**k for k in range(16))
#: a bound may lie at most this far outside the box around the scene's objects (m): beyond, a typo.
BOUND_EXTENT_M = 2.0


@dataclass(frozen=True)
class EditDefaults:
    """The defaults of the edits, read off an :class:`~gelato.engine.EngineConfig` or an
    :class:`~gelato.agents.ObserverConfig` (:meth:`of`) so that the engine and its judges agree.

    Attributes:
        extend_amount_m: an extension without ``amount`` goes this far (times the intensity), metres.
        stop_within_m: a stop without ``within`` cuts this far from the target's surface, metres.
        pattern_amplitude_m: a pattern without ``amplitude`` swings this far to either side (times the
            intensity), metres.
        pattern_period_m: a pattern without ``periods`` has one per this much path, metres ...
        pattern_min_periods: ... and at least this many.
        pattern_blend_fraction: a pattern fades in (out) over this fraction of the length at each end.
        smooth_max_deviation_m: corner rounding moves no waypoint farther than this, metres.
        smooth_reach_m: corner rounding changes nothing farther than this along the arc from a corner.
    """

    extend_amount_m: float = 0.1
    stop_within_m: float = 0.1
    pattern_amplitude_m: float = 0.02
    pattern_period_m: float = 0.2
    pattern_min_periods: float = 2.0
    pattern_blend_fraction: float = 0.1
    smooth_max_deviation_m: float = 0.09
    smooth_reach_m: float = 0.25

    @classmethod
    def of(cls, config: Any) -> EditDefaults:
        """The defaults of ``config`` (any object with some of these attribute names), else the class's."""
        base = cls()
        if config is None:
            return base
        values = {
            name: float(getattr(config, name, getattr(base, name))) for name in cls.__dataclass_fields__
        }
        return cls(**values)


# -- small shared pieces ---------------------------------------------------------------------------
def _fractions(p: Array) -> Array:
    """``(N,)`` arc length fractions of the waypoints (the index fraction for a path of no length)."""
    s = where.arc_length(p)
    if s[-1] <= 0.0:
        return np.linspace(0.0, 1.0, len(p))
    return s / s[-1]


def resample_like(w: Array, fractions: Array) -> Array:
    """The polyline ``w (K, C)`` sampled at ``fractions (N,)`` of its arc length (every channel)."""
    s = where.arc_length(w[:, :3])
    at = np.asarray(fractions, dtype=np.float64) * s[-1]
    return np.column_stack([np.interp(at, s, w[:, k]) for k in range(w.shape[1])])


def resample_at(w: Array, arcs: Array) -> Array:
    """The polyline ``w (K, C)`` sampled at arc lengths ``arcs (N,)`` from its start (every channel)."""
    s = where.arc_length(w[:, :3])
    return np.column_stack([np.interp(arcs, s, w[:, k]) for k in range(w.shape[1])])


#: a vertex of the path is kept as a waypoint when a resampling could cut it by more than this (m)
CORNER_CUT_M = 0.001


def _keep_corners(targets: Array, p: Array, upto: int, forced: Sequence[float] = ()) -> Array:
    """The arc lengths ``targets (N,)`` of a resampling of the polyline ``p (K, 3)``, with waypoints
    moved onto its vertices ``1 .. upto - 1`` that resampling would cut by more than
    :data:`CORNER_CUT_M` (half the shorter segment beside one times the sine of half its turn), the
    sharpest first, and onto the arcs ``forced`` before them: each onto the nearest free waypoint, when
    that keeps the order. A resampled polyline otherwise cuts the original's corners."""
    from gelato.trajectory.spacing import turning_angles

    t = np.array(targets, dtype=np.float64)
    n = len(t)
    if n < 3:
        return t
    s = where.arc_length(p)
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    turn = turning_angles(p)
    cut = np.zeros(len(p))
    cut[1:-1] = 0.5 * np.minimum(seg[:-1], seg[1:]) * np.sin(0.5 * turn[1:-1])
    vertices = [int(j) for j in np.argsort(-cut[:upto]) if 0 < j < upto and cut[j] > CORNER_CUT_M]
    used = np.zeros(n, dtype=bool)
    used[[0, -1]] = True
    for c in [*forced, *(float(s[j]) for j in vertices)]:
        i = int(np.clip(np.searchsorted(t, c), 1, n - 1))
        for j in sorted((i - 1, i), key=lambda j: abs(t[j] - c)):
            if not used[j] and t[j - 1] < c < t[j + 1]:
                t[j], used[j] = c, True
                break
    return t


def _at_arc(p: Array, s: Array, at: float) -> Array:
    return np.array([np.interp(at, s, p[:, k]) for k in range(3)])


def motion_direction(positions: ArrayLike, window_m: float = where.WINDOW_M) -> Array | None:
    """The unit direction of motion at the goal: the chord over the last ``window_m`` of arc (the whole
    path when shorter); None for a path of no length."""
    p = np.asarray(positions, dtype=np.float64)[:, :3]
    s = where.arc_length(p)
    if s[-1] <= 1e-12:
        return None
    chord = p[-1] - _at_arc(p, s, max(s[-1] - window_m, 0.0))
    size = float(np.linalg.norm(chord))
    if size <= 1e-12:
        chord, size = p[-1] - p[0], float(np.linalg.norm(p[-1] - p[0]))
    return chord / size if size > 1e-12 else None


def lateral_directions(positions: ArrayLike, up: ArrayLike, fallback: ArrayLike) -> Array:
    """``(N, 3)`` the horizontal unit vectors across the motion (``up x`` the chord over 3 cm either
    side, left of the motion); where the motion is vertical, the neighbours'; a path that only moves
    vertically (or not at all) takes ``fallback``."""
    p = np.asarray(positions, dtype=np.float64)[:, :3]
    n = len(p)
    u = np.asarray(up, dtype=np.float64)
    u = u / np.linalg.norm(u)
    mean = thinned_length(p) / max(n - 1, 1)
    k = max(1, round(where.WINDOW_M / mean)) if mean > 0.0 else 1
    index = np.arange(n)
    chord = p[np.clip(index + k, 0, n - 1)] - p[np.clip(index - k, 0, n - 1)]
    h = chord - np.outer(chord @ u, u)
    size = np.linalg.norm(h, axis=1)
    ok = size > 1e-9
    if not ok.any():
        f = np.asarray(fallback, dtype=np.float64)
        f = f - (f @ u) * u
        return np.tile(f / np.linalg.norm(f), (n, 1))
    good = np.flatnonzero(ok)
    fill = good[np.clip(np.searchsorted(good, index), 0, len(good) - 1)]  # the next good one (or last)
    h = h[fill] / size[fill][:, None]
    return np.cross(u, h)


# -- stop ---------------------------------------------------------------------------------------------
#: a stop at the closest approach cuts where the path first comes this near its nearest waypoint's distance
STOP_APPROACH_SLACK_M = 0.001


def stop_within(
    rec: Any, defaults: EditDefaults, positions: ArrayLike | None = None, scene: Any = None
) -> float:
    """How near the target a stop cuts: the distance said, else ``stop_within_m`` (0.1 m) — or, when the
    path (``positions``, with its ``scene``) never comes that near, its closest approach: its nearest
    waypoint's distance plus :data:`STOP_APPROACH_SLACK_M` ("stop when you get near the bowl" on a path
    that passes it 30 cm away stops where it passes it, not with a conflict; a distance that was said is
    kept, and a path that never comes that near is a conflict)."""
    if rec.within is not None:
        return float(rec.within)
    default = defaults.stop_within_m
    if positions is None or scene is None:
        return default
    p = np.asarray(positions, dtype=np.float64)[:, :3]
    nearest = float(scene.signed_distances(p)[:, scene.index(rec.target)].min())
    return default if nearest <= default else nearest + STOP_APPROACH_SLACK_M


def stop_cut(
    positions: ArrayLike, scene: Any, target: str, within_m: float
) -> tuple[int, float, Array] | None:
    """Where a path first *comes* within ``within_m`` of ``target``: ``(k, t, point)`` with the point at
    fraction ``t`` of the segment from waypoint ``k - 1`` to ``k`` where the distance falls to
    ``within_m`` (to about 0.1 mm); None when it never comes that near."""
    p = np.asarray(positions, dtype=np.float64)[:, :3]
    k = where.first_entry(scene, target, p, within_m)
    if k is None:
        return None
    a, b = p[k - 1], p[k]
    t = np.linspace(0.0, 1.0, 33)
    d = scene.signed_distances(a + t[:, None] * (b - a))[:, scene.index(target)]
    j = int(np.argmax(d <= within_m))
    j = max(j, 1)
    gap = d[j - 1] - d[j]
    frac = (d[j - 1] - within_m) / gap if gap > 1e-15 else 1.0
    tc = float(t[j - 1] + np.clip(frac, 0.0, 1.0) * (t[j] - t[j - 1]))
    return k, tc, a + tc * (b - a)


def stop_path(w: Array, rec: Any, scene: Any, defaults: EditDefaults) -> Array:
    """The waypoints ``w (N, 4)`` cut at the stop (see the module), N kept; unchanged without one."""
    cut = stop_cut(w, scene, rec.target, stop_within(rec, defaults, w, scene))
    if cut is None:
        return np.array(w, dtype=np.float64)
    k, t, point = cut
    speed = w[k - 1, 3] + t * (w[k, 3] - w[k - 1, 3])
    part = np.vstack([w[:k], np.r_[point, speed]])
    length = float(where.arc_length(part[:, :3])[-1])
    out = resample_at(part, _keep_corners(_fractions(w[:, :3]) * length, part[:, :3], k))
    out[-1, :3] = point
    if w[-1, 3] < SPEED_FLOOR_MPS:  # the robot was to stop at its goal: it stops here
        out[-1, 3] = w[-1, 3]
    return out


# -- extend -------------------------------------------------------------------------------------------
def extend_amount(rec: Any, defaults: EditDefaults) -> float:
    return float(rec.amount) if rec.amount is not None else defaults.extend_amount_m * float(rec.intensity)


def extend_direction(rec: Any, positions: ArrayLike, axes: Any) -> Array | None:
    """The unit direction of an extension: its word's, else the motion's at the goal."""
    if rec.direction:
        return np.asarray(axes.direction(rec.direction), dtype=np.float64)
    return motion_direction(positions)


def extension_speed(speeds: ArrayLike) -> tuple[float, bool]:
    """The speed on an extension and whether the goal is at rest: the goal's, else the mean speed."""
    v = np.asarray(speeds, dtype=np.float64)
    rest = bool(v[-1] < SPEED_FLOOR_MPS)
    return (float(np.mean(v)) if rest else float(v[-1])), rest


def extend_path(w: Array, rec: Any, scene: Any, defaults: EditDefaults) -> Array:
    """The waypoints ``w (N, 4)`` extended past the goal (see the module), N kept."""
    amount = extend_amount(rec, defaults)
    u = extend_direction(rec, w[:, :3], scene.axes)
    if amount <= 0.0 or u is None:
        return np.array(w, dtype=np.float64)
    speed, rest = extension_speed(w[:, 3])
    goal = w[-1, :3]
    tip = goal + amount * u
    step = min(1e-6, 1e-3 * amount)  # the extension starts at its own speed, not on a ramp from the goal
    ext = np.vstack([w, np.r_[goal + step * u, speed], np.r_[tip, speed]])
    length = float(where.arc_length(w[:, :3])[-1])
    # the old goal is a corner of the extended path: a waypoint goes onto it first (a reversal's tip
    # would be cut by half a spacing), then onto the original's corners
    arcs = _keep_corners(_fractions(w[:, :3]) * (length + amount), ext[:, :3], len(w) - 1, (length,))
    out = resample_at(ext, arcs)
    out[-1, :3] = tip
    if rest:
        out[-1, 3] = w[-1, 3]
    return out


# -- smooth corners -----------------------------------------------------------------------------------
def _reflected(p: Array, s: Array, x: Array) -> Array:
    """``(K, 3)`` the path at arc positions ``x``, continued past its ends by odd reflection
    (``p(-t) = 2 p(0) - p(t)``, likewise at the goal)."""
    length = float(s[-1])
    lo, hi = x < 0.0, x > length
    xr = np.clip(np.where(lo, -x, np.where(hi, 2.0 * length - x, x)), 0.0, length)
    pts = np.column_stack([np.interp(xr, s, p[:, k]) for k in range(3)])
    pts[lo] = 2.0 * p[0] - pts[lo]
    pts[hi] = 2.0 * p[-1] - pts[hi]
    return pts


#: the Gaussian average's grid: this many samples per ``sigma`` of arc, out to this many ``sigma``.
_GAUSS_STEPS, _GAUSS_REACH = 4, 4


def _gauss_kernel() -> Array:
    """``(2 R + 1,)`` the weights of the grid points ``-R .. R`` about a grid point (``R = steps *
    reach``) in the exact Gaussian average of the polyline through them, normalised.

    Segment ``o`` (from point ``o - R`` to ``o - R + 1``, in units of ``sigma / steps``) carries the
    Gaussian's mass ``m_o`` over it and its first moment ``sigma mu_o``; on it the path is ``p_o + (p_o+1
    - p_o)(t - t_o) / h``, so its share of the average is ``m_o p_o + (p_o+1 - p_o) (steps mu_o - (o - R)
    m_o)``: linear in the points, with weights that do not depend on ``sigma`` (the grid is in units of
    it)."""
    from scipy.special import ndtr

    reach = _GAUSS_STEPS * _GAUSS_REACH
    offset = np.arange(2 * reach) - reach
    ua = offset / _GAUSS_STEPS
    ub = ua + 1.0 / _GAUSS_STEPS
    mass = ndtr(ub) - ndtr(ua)
    moment = (np.exp(-0.5 * ua**2) - np.exp(-0.5 * ub**2)) / np.sqrt(2.0 * np.pi)
    lean = _GAUSS_STEPS * moment - offset * mass  # the weight of (p_o+1 - p_o) on segment o
    kernel = np.zeros(2 * reach + 1)
    kernel[:-1] += mass - lean
    kernel[1:] += lean
    return kernel / mass.sum()


_GAUSS_KERNEL = _gauss_kernel()


def _gaussian(p: Array, s: Array, at: Array, sigma: float) -> Array:
    """``(Q, 3)`` the path's Gaussian average (width ``sigma`` of arc, truncated at 4 ``sigma``) at arc
    positions ``at``, the path continued past its ends by odd reflection (so each end stays where it is).

    The path is sampled every ``sigma / 4`` of arc over the reach, and that polyline convolved exactly
    (each segment's integral in closed form: one fixed kernel on the grid, :func:`_gauss_kernel`) at the
    grid points, then interpolated at ``at``: the cost grows linearly with the arc ``at`` spans over
    ``sigma``, not with the waypoint count."""
    reach = _GAUSS_STEPS * _GAUSS_REACH  # grid points either side
    h = sigma / _GAUSS_STEPS
    a0, a1 = float(at.min()), float(at.max())
    count = int(np.ceil((a1 - a0) / h)) + 1  # grid points a0, a0 + h, ..., the last at or past a1
    pts = _reflected(p, s, a0 + h * np.arange(-reach, count + reach))
    smooth = np.column_stack([np.convolve(pts[:, k], _GAUSS_KERNEL[::-1], "valid") for k in range(3)])
    if count == 1:
        return np.repeat(smooth, len(at), axis=0)
    query = a0 + h * np.arange(count)
    return np.column_stack([np.interp(at, query, smooth[:, k]) for k in range(3)])


def _runs(mask: Mask, s: Array, gap_m: float) -> list[NDArray[np.int64]]:
    """The waypoints of ``mask`` grouped into runs whose arc gaps are at most ``gap_m``."""
    idx = np.flatnonzero(mask)
    if not len(idx):
        return []
    breaks = np.flatnonzero(np.diff(s[idx]) > gap_m) + 1
    return [r.astype(np.int64) for r in np.split(idx, breaks)]


def _index_runs(mask: Mask) -> list[NDArray[np.int64]]:
    """The waypoints of ``mask`` in runs of consecutive indices."""
    idx = np.flatnonzero(mask)
    if not len(idx):
        return []
    return [r.astype(np.int64) for r in np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1)]


def smooth_angle(rec: Any) -> float:
    return float(rec.angle_deg) if rec.angle_deg is not None else 30.0


def course_arc(positions: ArrayLike) -> Array:
    """``(N,)`` the arc length along the course, metres: the sum of the jitter-robust local spacings
    (:func:`gelato.trajectory.spacing.local_spacing`). A recording's segments are longer than the path
    they sample (0.3 mm of jitter at 0.7 mm spacing makes them half as long again), so a width along
    the raw arc would be a narrower one along the path."""
    p = np.asarray(positions, dtype=np.float64)[:, :3]
    h = local_spacing(p)
    if len(p) < 2 or not np.all(h > 0.0):
        return where.arc_length(p)
    return np.concatenate([[0.0], np.cumsum(0.5 * (h[:-1] + h[1:]))])


def _window_count(p: Array) -> int:
    """Waypoints in :data:`gelato.engine.where.WINDOW_M` of path at its mean spacing (as ``where``)."""
    mean = thinned_length(p) / max(len(p) - 1, 1)
    return max(1, round(where.WINDOW_M / mean)) if mean > 0.0 else 1


def _round_corner(
    p: Array,
    p0: Array,
    s: Array,
    s0: Array,
    centre: float,
    half: float,
    sigma: float,
    mine: NDArray[np.int64],
    defaults: EditDefaults,
    *,
    first: bool,
) -> tuple[float, Array] | None:
    """The corner about arc ``centre`` (its sharp run ``half`` either side) of the path ``p`` rounded at
    width ``sigma``: ``(its sharpest turn at the waypoints mine, the path)``, or None when that moves a
    waypoint farther than allowed or reaches too far along the path (except for the ``first`` width)."""
    r_in = half + 2.5 * sigma
    r_out = r_in + 1.5 * sigma
    if r_out > defaults.smooth_reach_m and not first:
        return None
    near = np.flatnonzero(np.abs(s0 - centre) < r_out)
    beta = 1.0 - smoothstep((np.abs(s0[near] - centre) - r_in) / (r_out - r_in))
    trial = p.copy()
    trial[near] += beta[:, None] * (_gaussian(p, s, s[near], sigma) - p[near])
    if float(np.linalg.norm(trial[near] - p0[near], axis=1).max()) > defaults.smooth_max_deviation_m:
        return None
    # as the observer reads it: its chord count from the trial's own spacing (a corner cut shortens the
    # path, and the count of a path spaced near the window's half flips with it)
    return float(where.course_turns(trial, at=mine, k=_window_count(trial)).max()), trial


def _smooth_corner(
    p: Array,
    p0: Array,
    s0: Array,
    run: NDArray[np.int64],
    phi: float,
    zone: Mask,
    limit: float,
    defaults: EditDefaults,
) -> Array:
    """``p`` with the corner of the sharp waypoints ``run`` (turning by ``phi``) rounded: see
    :func:`smooth_corners_path`."""
    from scipy.special import erfinv

    centre = 0.5 * float(s0[run[0]] + s0[run[-1]])
    half = 0.5 * float(s0[run[-1]] - s0[run[0]])
    mine = np.flatnonzero(zone & (np.abs(s0 - centre) <= half + where.TURN_REACH_M + 1e-12))
    s = s0 if p is p0 else course_arc(p)  # the first corner rounds the path as given
    tried: dict[int, tuple[float, Array] | None] = {}

    def attempt(level: int) -> tuple[float, Array] | None:
        """The corner rounded at width level ``level`` (cached): see :func:`_round_corner`."""
        if level not in tried:
            sigma = SMOOTH_SIGMAS_M[level]
            tried[level] = _round_corner(p, p0, s, s0, centre, half, sigma, mine, defaults, first=level == 0)
        return tried[level]

    # the smallest width that rounds the corner to 90 % of the angle, from the width a straight
    # corner of this angle needs (its turn over chords of w spread as erf(w / 2 sigma)) upwards;
    # past some width the limits refuse it: then the best width tried within them
    x = float(erfinv(min(0.9 * limit / max(phi, 1e-9), 0.999)))
    guess = where.WINDOW_M / (2.0 * np.sqrt(2.0) * max(x, 1e-3))
    # (measured: a corner needs about 1.4 times the width of that model, the blend and the chords' ends)
    level = min(int(np.searchsorted(SMOOTH_SIGMAS_M, 1.4 * guess)), len(SMOOTH_SIGMAS_M) - 1)
    got = attempt(level)
    if got is not None and got[0] <= 0.9 * limit and level > 0:  # one narrower, if that is enough
        narrower = attempt(level - 1)
        if narrower is not None and narrower[0] <= 0.9 * limit:
            level, got = level - 1, narrower
    while got is not None and got[0] > 0.9 * limit and level < len(SMOOTH_SIGMAS_M) - 1:
        level += 1
        got = attempt(level)
    if got is None and level > 0:  # too far: the widest width within the limits, once
        got = attempt(level - 1)
    fine = [tried[j] for j in sorted(tried) if tried[j] is not None and tried[j][0] <= 0.9 * limit]  # type: ignore[index]
    if fine:
        return fine[0][1]  # type: ignore[index]
    feasible = [c for c in tried.values() if c is not None]
    return min(feasible, key=lambda c: c[0])[1] if feasible else p


def smooth_corners_path(w: Array, rec: Any, defaults: EditDefaults) -> Array:
    """The waypoints ``w (N, 4)`` with the course's turns sharper than the angle rounded (see the
    module); positions only, the ends exactly kept."""

    out = np.array(w, dtype=np.float64)
    p0 = out[:, :3].copy()
    limit = np.radians(smooth_angle(rec))
    s0 = course_arc(p0)
    turns0 = where.course_turns(p0)
    sharp = turns0 > limit
    if not sharp.any() or s0[-1] <= 0.0:
        return out
    zone = where.near_arc(p0, sharp, where.TURN_REACH_M)
    corners = _runs(sharp, s0, 2.0 * where.WINDOW_M)
    corners.sort(key=lambda r: -float(turns0[r].max()))
    p = p0
    for run in corners:
        p = _smooth_corner(p, p0, s0, run, float(turns0[run].max()), zone, limit, defaults)
    p = p.copy()
    p[0], p[-1] = p0[0], p0[-1]  # exactly (the reflected average keeps them to a few micrometres)
    out[:, :3] = p
    return out


# -- pattern ------------------------------------------------------------------------------------------
def pattern_amplitude(rec: Any, defaults: EditDefaults) -> float:
    if rec.amplitude is not None:
        return float(rec.amplitude)
    return defaults.pattern_amplitude_m * float(rec.intensity)


def pattern_periods(rec: Any, positions: ArrayLike, defaults: EditDefaults) -> float:
    if rec.periods is not None:
        return float(rec.periods)
    length = thinned_length(np.asarray(positions, dtype=np.float64)[:, :3])
    return max(defaults.pattern_min_periods, length / defaults.pattern_period_m)


def pattern_wave(kind: str, phase: Array) -> Array:
    """The unit wave of a pattern: ``sin`` or the triangle wave through the same zeros and peaks."""
    if kind == "sine":
        return np.sin(phase)
    return (2.0 / np.pi) * np.arcsin(np.clip(np.sin(phase), -1.0, 1.0))


def pattern_offsets(
    positions: ArrayLike,
    rec: Any,
    axes: Any,
    defaults: EditDefaults,
    arc: Array | None = None,
    periods: float | None = None,
) -> tuple[Array, Array]:
    """``(offset (N,), across (N, 3))``: the signed lateral offset a pattern asks of each waypoint of the
    path ``positions`` and the horizontal direction across the motion it is taken along; ``arc`` the
    waypoints' arc lengths (their own polyline's when None), ``periods`` the pattern's (its record's or
    the default when None)."""
    p = np.asarray(positions, dtype=np.float64)[:, :3]
    s = where.arc_length(p) if arc is None else np.asarray(arc, dtype=np.float64)
    across = lateral_directions(p, axes.up, axes.right)
    length = float(s[-1])
    if length <= 0.0:
        return np.zeros(len(p)), across
    a = pattern_amplitude(rec, defaults)
    periods = pattern_periods(rec, p, defaults) if periods is None else periods
    blend_m = defaults.pattern_blend_fraction * length
    blend = smoothstep(s / blend_m) * smoothstep((length - s) / blend_m) if blend_m > 0 else np.ones(len(s))
    phase = 2.0 * np.pi * periods * s / length
    wave = pattern_wave(rec.kind, phase)
    # the path is the polyline through the waypoints: a half wave's peak is its largest waypoint, which
    # on a coarse path misses the wave's (a zigzag sampled 5 times a half wave reads 0.8 of it). Each
    # half wave is scaled so that its largest waypoint reaches the amplitude (at most by 1 / 0.6); the
    # scale changes only where the wave is 0, so the offset stays continuous
    half = np.floor(phase / np.pi).astype(np.int64)
    peak = np.zeros(int(half.max()) + 1)
    np.maximum.at(peak, half, np.abs(wave))
    wave = wave / np.maximum(peak, 0.6)[half]
    return a * wave * blend, across


def pattern_path(w: Array, rec: Any, scene: Any, defaults: EditDefaults) -> Array:
    """The waypoints ``w (N, 4)`` with the pattern's lateral offset added (see the module)."""
    out = np.array(w, dtype=np.float64)
    offset, across = pattern_offsets(out[:, :3], rec, scene.axes, defaults)
    out[:, :3] += offset[:, None] * across
    return out


# -- the shape edits together ----------------------------------------------------------------------
_SHAPE_FUNCTIONS = {
    "stop": stop_path,
    "extend": extend_path,
    "smooth_corners": lambda w, rec, scene, d: smooth_corners_path(w, rec, d),
    "pattern": pattern_path,
}


def _shape_records(records: Iterable[tuple[int, Any]]) -> list[tuple[int, Any]]:
    """The shape edits among ``(index, record)``, in the order they apply (ties: constraint order);
    one at intensity 0 (a hold: it pushes nothing) does nothing."""
    mine = [(i, r) for i, r in records if getattr(r, "type", None) in SHAPE_ORDER and float(r.intensity) > 0]
    return sorted(mine, key=lambda ir: (SHAPE_ORDER.index(ir[1].type), ir[0]))


def shape_stages(
    waypoints: ArrayLike, records: Sequence[Any], scene: Any, defaults: EditDefaults
) -> list[tuple[int, Any, Array]]:
    """``[(index, record, path after it), ...]``: the shape edits of ``records`` applied one after the
    other to ``waypoints (N, 4)`` in :data:`SHAPE_ORDER` (what :func:`apply_shape_edits` does)."""
    w = np.array(waypoints, dtype=np.float64)
    stages = []
    for i, rec in _shape_records(enumerate(records)):
        w = _SHAPE_FUNCTIONS[rec.type](w, rec, scene, defaults)
        stages.append((i, rec, w))
    return stages


def apply_shape_edits(w0: Array, fields: Any, config: Any) -> Array:
    """``(N, 4)`` the path a solve starts its iterations from: ``w0`` after the shape edits of
    ``fields`` (``w0`` itself when there are none)."""
    recs = [(f.index, f.constraint) for f in fields.fields if f.kind in SHAPE_ORDER]
    if not recs:
        return w0
    defaults = EditDefaults.of(config)
    w = np.array(w0, dtype=np.float64)
    for _, rec in _shape_records(recs):
        w = _SHAPE_FUNCTIONS[rec.type](w, rec, fields.scene, defaults)
    return np.ascontiguousarray(w)


def places_goal(fields: Any) -> bool:
    """Whether a shape edit of ``fields`` places the goal (stop, extend): the iterations then hold it."""
    return any(f.kind in RESAMPLING_TYPES for f in fields.fields)


# -- bound ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class HalfSpace:
    """``normal . p <= offset``; ``words`` says it as the record does ("z <= 0.96")."""

    normal: Array
    offset: float
    words: str

    def excess(self, points: ArrayLike) -> Array:
        """``(K,)`` how far each point lies beyond the plane (m; <= 0 inside)."""
        return np.asarray(points, dtype=np.float64)[..., :3] @ self.normal - self.offset


_AXIS_NAMES = {"right": "the 'right' coordinate", "front": "the 'front' coordinate", "up": "the height"}


def bound_halfspaces(rec: Any, axes: Any) -> list[HalfSpace]:
    """The half-spaces of a bound record: one for a direction word and a limit (read as a scene
    coordinate along the word's axis: ``up`` 1.25 is ``z <= 1.25``, ``down`` 0.8 is ``z >= 0.8``), one or
    two for an axis with ``min`` / ``max``."""
    if rec.direction is not None:
        base, sign = DIRECTION_WORDS[rec.direction]
        b = np.asarray(getattr(axes, base), dtype=np.float64)
        what = {"right": "x", "front": "y", "up": "z"}[base] if axes.is_default() else _AXIS_NAMES[base]
        op = "<=" if sign > 0 else ">="
        return [HalfSpace(sign * b, sign * float(rec.limit), f"{what} {op} {float(rec.limit):g}")]
    e = np.zeros(3)
    e["xyz".index(rec.axis)] = 1.0
    out = []
    if rec.min is not None:
        out.append(HalfSpace(-e, -float(rec.min), f"{rec.axis} >= {float(rec.min):g}"))
    if rec.max is not None:
        out.append(HalfSpace(e, float(rec.max), f"{rec.axis} <= {float(rec.max):g}"))
    return out


def project_halfspaces(positions: Array, spaces: Sequence[HalfSpace], movable: Mask) -> Array:
    """``positions (N, 3)`` with every movable waypoint outside a half-space projected onto its plane
    (the bounds' normals are the scene's axes: orthogonal or opposite, so two passes reach the
    intersection)."""
    p = np.array(positions, dtype=np.float64)
    for _ in range(2):
        for h in spaces:
            excess = p @ h.normal - h.offset
            out = (excess > 0.0) & movable
            p[out] -= excess[out, None] * h.normal
    return p


def scene_extent(scene: Any, normal: ArrayLike) -> tuple[float, float] | None:
    """``(lo, hi)``: the extent of the scene's finite objects along ``normal`` (their bounding spheres),
    metres; None without finite objects."""
    n = np.asarray(normal, dtype=np.float64)
    lo, hi = np.inf, -np.inf
    for o in scene.objects:
        r = o.primitive.bounding_radius()
        if not np.isfinite(r):
            continue
        c = float(o.primitive.pose.position @ n)
        lo, hi = min(lo, c - r), max(hi, c + r)
    return (lo, hi) if np.isfinite(lo) else None


def bound_extent_problem(rec: Any, scene: Any, reach_m: float = BOUND_EXTENT_M) -> str | None:
    """Why a bound is bad input — a limit more than ``reach_m`` outside the box around the scene's
    objects ("never higher than 30 m" is a typo, not a bound) — or None."""
    for h in bound_halfspaces(rec, scene.axes):
        extent = scene_extent(scene, h.normal)
        if extent is None:
            continue
        lo, hi = extent
        if h.offset > hi + reach_m or h.offset < lo - reach_m:
            sign = 1.0 if h.normal.sum() >= 0 else -1.0  # the extent along the positive axis
            a, b = sorted((sign * lo, sign * hi))
            return (
                f"the bound {h.words} lies more than {reach_m:g} m outside the scene, whose objects span "
                f"{a:.3g} to {b:.3g} m along that axis (a typo? the limits are metres)"
            )
    return None


def check_bound_extents(records: Iterable[Any], scene: Any) -> None:
    """Raise :class:`~gelato.errors.ConstraintError` for the first bound of ``records`` that lies too far
    outside the scene (:func:`bound_extent_problem`)."""
    for i, rec in enumerate(records):
        if getattr(rec, "type", None) == "bound":
            problem = bound_extent_problem(rec, scene)
            if problem is not None:
                raise ConstraintError(f"constraint {i}: {problem}")


# -- not over: the footprint --------------------------------------------------------------------------
def _support(prim: Primitive, dirs: Array) -> Array:
    """``(K,)`` the support function ``max_{x in prim} x . d`` at unit directions ``dirs (K, 3)``."""
    c = prim.pose.position
    rot = prim.pose.R_world_local
    base = dirs @ c
    if isinstance(prim, Sphere):
        return base + prim.radius
    if isinstance(prim, Cuboid):
        half = 0.5 * np.asarray(prim.size)
        return base + np.abs(dirs @ rot) @ half
    if isinstance(prim, Plane) and prim.size is not None:
        half = 0.5 * np.asarray(prim.size)
        return base + np.abs(dirs @ rot[:, :2]) @ half
    if isinstance(prim, Cylinder | Cone | Capsule):
        axis = rot[:, 2]
        h = 0.5 * prim.height
        along = dirs @ axis
        across = np.sqrt(np.clip(1.0 - along**2, 0.0, None))
        if isinstance(prim, Cylinder):
            return base + h * np.abs(along) + prim.radius * across
        if isinstance(prim, Capsule):
            return base + h * np.abs(along) + prim.radius
        return np.maximum(base + h * along, base - h * along + prim.radius * across)
    raise TypeError(f"no footprint for {type(prim).__name__}")


def _support_point(prim: Primitive, d: Array) -> Array:
    """A point of ``prim`` maximising ``x . d`` (``d (3,)`` need not be a unit vector)."""
    c = prim.pose.position
    rot = prim.pose.R_world_local
    du = d / np.linalg.norm(d)
    if isinstance(prim, Sphere):
        return c + prim.radius * du
    if isinstance(prim, Cuboid):
        return c + rot @ (0.5 * np.asarray(prim.size) * np.sign(rot.T @ d))
    if isinstance(prim, Plane) and prim.size is not None:
        local = rot.T @ d
        return c + rot[:, :2] @ (0.5 * np.asarray(prim.size) * np.sign(local[:2]))
    if isinstance(prim, Cylinder | Cone | Capsule):
        axis = rot[:, 2]
        h = 0.5 * prim.height
        perp = d - (d @ axis) * axis
        size = np.linalg.norm(perp)
        rim = prim.radius * perp / size if size > 1e-12 else np.zeros(3)
        if isinstance(prim, Capsule):
            return c + h * np.sign(d @ axis) * axis + prim.radius * du
        if isinstance(prim, Cylinder):
            return c + h * np.sign(d @ axis) * axis + rim
        apex, rim_point = c + h * axis, c - h * axis + rim
        return apex if apex @ d >= rim_point @ d else rim_point
    raise TypeError(f"no support point for {type(prim).__name__}")


@dataclass(frozen=True)
class Footprint:
    """The footprint of a solid seen along ``up``: the horizontal positions whose vertical line meets it,
    as the polygon its support function circumscribes at :data:`FOOTPRINT_DIRECTIONS` horizontal
    directions (within 0.06 % of its size of the true footprint, and never inside it).

    ``everywhere``: an infinite plane that is not vertical covers every horizontal position.
    """

    up: Array
    dirs: Array  #: ``(K, 3)`` horizontal unit directions
    support: Array  #: ``(K,)`` the support function at them, metres
    centre: Array  #: ``(3,)`` the solid's position
    everywhere: bool = False

    @property
    def radii(self) -> tuple[float, float]:
        """``(inner, outer)``: the least and the largest support about the centre (m): the footprint
        contains the disc of the first and lies in the disc of the second."""
        rel = self.support - self.dirs @ self.centre
        return float(rel.min()), float(rel.max())

    def gap(self, points: ArrayLike, below: float | None = None) -> Array:
        """``(K,)`` the horizontal distance of each point from the footprint (m; negative over it: minus the
        distance to its edge). ``-inf`` everywhere for an infinite floor.

        Exact where it could be below ``below`` or could be the smallest; elsewhere the lower bound
        ``distance to the centre - outer radius`` (cheap; also exact for a round footprint)."""
        q = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        if self.everywhere:
            return np.full(len(q), -np.inf)
        if len(self.dirs) < 8:
            return np.max(q @ self.dirs.T - self.support, axis=1)
        inner, outer = self.radii
        rel = q - self.centre
        dist = np.linalg.norm(rel - np.outer(rel @ self.up, self.up), axis=1)
        out = dist - outer
        need = out <= float(dist.min()) - inner if len(q) else out > 0
        if below is not None:
            need |= out < below
        idx = np.flatnonzero(need)
        out[idx] = np.max(q[idx] @ self.dirs.T - self.support, axis=1)
        return out

    def lateral_bounds(self, points: ArrayLike, across: ArrayLike, widen: float) -> tuple[Array, Array]:
        """``(lo, hi)`` each ``(K,)``: the line ``q + a across`` (``across`` horizontal, per point ``(K, 3)``
        or one ``(3,)``) runs over the footprint widened by ``widen`` for ``lo <= a <= hi`` (``lo > hi``:
        it misses it). The least shifts that clear a point are ``hi`` one way and ``-lo`` the other."""
        q = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        if self.everywhere:
            return np.full(len(q), -np.inf), np.full(len(q), np.inf)
        e = np.broadcast_to(np.asarray(across, dtype=np.float64), q.shape)
        pe = e @ self.dirs.T  # (K, D)
        room = self.support[None, :] + widen - q @ self.dirs.T
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = room / pe
        hi = np.where(pe > 1e-12, ratio, np.inf).min(axis=1)
        lo = np.where(pe < -1e-12, ratio, -np.inf).max(axis=1)
        parallel = np.where(np.abs(pe) <= 1e-12, room, np.inf).min(axis=1) < 0.0
        hi = np.where(parallel, -np.inf, hi)  # a half-plane the line runs beside: never over it
        lo = np.where(parallel, np.inf, lo)
        return lo, hi


def _plane_basis(up: Array) -> tuple[Array, Array]:
    e1 = np.cross(up, [1.0, 0.0, 0.0])
    if np.linalg.norm(e1) < 1e-6:
        e1 = np.cross(up, [0.0, 1.0, 0.0])
    e1 = e1 / np.linalg.norm(e1)
    return e1, np.cross(up, e1)


def footprint(prim: Primitive, up: ArrayLike, directions: int = FOOTPRINT_DIRECTIONS) -> Footprint:
    """The :class:`Footprint` of ``prim`` seen along ``up``."""
    u = np.asarray(up, dtype=np.float64)
    u = u / np.linalg.norm(u)
    centre = prim.pose.position
    if isinstance(prim, Plane) and prim.size is None:
        normal = prim.pose.R_world_local[:, 2]
        if abs(float(normal @ u)) > 1e-9:
            return Footprint(u, np.zeros((0, 3)), np.zeros(0), centre, everywhere=True)
        # a vertical wall bounds the solid half-space behind it: a half-plane of positions
        return Footprint(u, normal[None, :], np.array([float(normal @ centre)]), centre)
    e1, e2 = _plane_basis(u)
    theta = np.linspace(0.0, 2.0 * np.pi, directions, endpoint=False)
    dirs = np.cos(theta)[:, None] * e1 + np.sin(theta)[:, None] * e2
    return Footprint(u, dirs, _support(prim, dirs), centre)


def lowest_side(prim: Primitive, side: ArrayLike, directions: int = 360) -> float:
    """``min`` over the footprint (seen along ``side``) of the height along ``side`` of the solid's far
    surface over it: the lowest top (``side = up``) or, with ``side = -up``, minus the highest bottom.

    The far surface is concave over the footprint, so its minimum lies at the footprint's extreme
    points, each the projection of the support point of a horizontal direction (ties broken towards
    ``side``); sampled at ``directions`` of them (an estimate from above by about ``2 pi r /
    directions``, r the solid's size)."""
    u = np.asarray(side, dtype=np.float64)
    u = u / np.linalg.norm(u)
    e1, e2 = _plane_basis(u)
    best = np.inf
    for a in np.linspace(0.0, 2.0 * np.pi, directions, endpoint=False):
        d = np.cos(a) * e1 + np.sin(a) * e2 + 1e-7 * u
        best = min(best, float(_support_point(prim, d) @ u))
    return best


def _segment_samples(p: Array, spacing: float) -> tuple[Array, NDArray[np.int64], Array]:
    """Points strictly inside each segment at most ``spacing`` apart: ``(S, 3)``, their segment, their
    fraction along it. ``p`` is a path ``(N, 3)`` (segments between consecutive waypoints) or a list of
    segments ``(S, 2, 3)``."""
    start, seg = (p[:, 0], p[:, 1] - p[:, 0]) if p.ndim == 3 else (p[:-1], np.diff(p, axis=0))
    counts = np.maximum(np.ceil(np.linalg.norm(seg, axis=1) / spacing).astype(np.int64) - 1, 0)
    segment = np.repeat(np.arange(len(seg), dtype=np.int64), counts)
    if not len(segment):
        return np.zeros((0, 3)), segment, np.zeros(0)
    first = np.cumsum(counts) - counts
    k = np.arange(len(segment)) - np.repeat(first, counts)
    frac = (k + 1) / (counts[segment] + 1)
    return start[segment] + frac[:, None] * seg[segment], segment, frac


def over_footprint(p: Array, fp: Footprint, widen: float, spacing: float) -> Mask:
    """``(N,)`` the waypoints over the widened footprint, or at either end of a segment a sample of which
    is."""
    g = fp.gap(p, widen)
    bad = g < widen
    # the gap is 1-Lipschitz: only a segment whose nearer end is within half its length can dip over
    length = np.linalg.norm(np.diff(p, axis=0), axis=1)
    near = np.flatnonzero(np.minimum(g[:-1], g[1:]) - 0.5 * length < widen)
    if len(near):
        samples, segment, _ = _segment_samples(np.stack([p[near], p[near + 1]], axis=1), spacing)
        if len(samples):
            hit = near[segment[fp.gap(samples, widen) < widen]]
            bad[hit] = True
            bad[hit + 1] = True
    return bad


def _stretch_across(p: Array, run: NDArray[np.int64], fp: Footprint) -> Array:
    """The horizontal unit vector across a stretch: ``up x`` its chord (from the waypoint before it to
    the one after); for a vertical stretch, away from the footprint's centre."""
    n = len(p)
    up = fp.up
    chord = p[min(int(run[-1]) + 1, n - 1)] - p[max(int(run[0]) - 1, 0)]
    h = chord - (chord @ up) * up
    if np.linalg.norm(h) > 1e-9:
        e = np.cross(up, h)
        return e / np.linalg.norm(e)
    away = p[run].mean(axis=0) - fp.centre
    away = away - (away @ up) * up
    if np.linalg.norm(away) > 1e-9:
        return away / np.linalg.norm(away)
    return _plane_basis(up)[0]


def lateral_need(
    p: Array, run: NDArray[np.int64], fp: Footprint, widen: float, spacing: float
) -> tuple[Array, Array, Array]:
    """What a stretch over the footprint needs: ``(across (3,), plus (N,), minus (N,))``, the least shift
    of each waypoint along ``+across`` / ``-across`` that clears it and the samples of its segments (0
    away from the stretch)."""
    n = len(p)
    e = _stretch_across(p, run, fp)
    lo_i, hi_i = max(int(run[0]) - 1, 0), min(int(run[-1]) + 1, n - 1)
    idx = np.arange(lo_i, hi_i + 1)
    samples, segment, _ = _segment_samples(p[lo_i : hi_i + 1], spacing)
    lo, hi = fp.lateral_bounds(np.vstack([p[idx], samples]), e, widen)  # one call for both
    over = (lo < 0.0) & (hi > 0.0)
    need_plus, need_minus = np.where(over, hi, 0.0), np.where(over, -lo, 0.0)
    plus, minus = np.zeros(n), np.zeros(n)
    k = len(idx)
    plus[idx], minus[idx] = need_plus[:k], need_minus[:k]
    for arr, need in ((plus, need_plus[k:]), (minus, need_minus[k:])):
        np.maximum.at(arr, lo_i + segment, need)
        np.maximum.at(arr, lo_i + segment + 1, need)
    return e, plus, minus


def clear_footprint(
    positions: Array, fp: Footprint, widen: float, movable: Mask, spacing: float, rounds: int = 4
) -> Array:
    """``positions (N, 3)`` moved laterally off the footprint widened by ``widen`` (see the module)."""
    p = np.array(positions, dtype=np.float64)
    if fp.everywhere:
        return p
    for _ in range(rounds):
        # the needs are met at the samples of this round; a later round's samples fall elsewhere on the
        # segments, where a corner of the footprint may read a little more: half the buffer is slack
        bad = over_footprint(p, fp, widen - 0.5 * PROJECTION_BUFFER_M, spacing)
        if not bad.any():
            break
        s = where.arc_length(p)
        for run in _index_runs(bad):
            e, plus, minus = lateral_need(p, run, fp, widen, spacing)
            side, need = (1.0, plus) if plus.max() <= minus.max() else (-1.0, minus)
            need = need * movable
            if need.max() <= 0.0:
                continue
            reach = max(0.05, 1.5 * float(need.max()))
            j = np.flatnonzero(need > 0.0)
            bumps = need[j][None, :] * (1.0 - smoothstep(np.abs(s[:, None] - s[j][None, :]) / reach))
            shift = np.where(movable, bumps.max(axis=1), 0.0)
            p += (side * shift)[:, None] * e
        # a stretch that only ran beside segments is marked at both ends: the loop catches what is left
    return p


# -- after the iterations ---------------------------------------------------------------------------
def _projection_fields(fields: Any) -> list[Any]:
    return [f for f in fields.fields if f.kind in PROJECTION_TYPES]


def projects(fields: Any) -> bool:
    """Whether ``fields`` hold a projection (bound, not_over) to enforce after the iterations."""
    return bool(_projection_fields(fields))


def project(positions: Array, fields: Any, config: Any, movable: Mask) -> Array:
    """``positions (N, 3)`` after every projection of ``fields``: the footprints cleared, then the bounds
    (the bounds last: a limit the user gave holds exactly)."""
    scene = fields.scene
    p = np.array(positions, dtype=np.float64)
    spaces = [
        h
        for f in _projection_fields(fields)
        if f.kind == "bound"
        for h in bound_halfspaces(f.constraint, scene.axes)
    ]
    widen = float(config.margin_m) + PROJECTION_BUFFER_M
    for f in _projection_fields(fields):
        if f.kind == "not_over":
            fp = footprint(scene.objects[f.target_index].primitive, scene.axes.up)
            p = clear_footprint(p, fp, widen, movable, float(config.sample_spacing_m))
    if spaces:
        p = project_halfspaces(p, spaces, movable)
    return p


def enforce_projections(w: Array, fields: Any, config: Any, fixed: Mask, exempt: Mask) -> int:
    """Enforce the projections of ``fields`` on ``w (N, 4)`` in place, alternating with the safety repair
    (see the module); returns the repair passes run. The start never moves, nor a goal fixed by
    ``config.goal``; the repair moves what the solve lets it (``~fixed``)."""
    from gelato.engine import safety

    movable = np.ones(len(w), dtype=bool)
    movable[0] = False
    if getattr(config, "goal", "free") == "fixed":
        movable[-1] = False
    passes = 0
    p = np.ascontiguousarray(project(w[:, :3], fields, config, movable))
    if not fields.point_based and config.repair:
        for _ in range(ENFORCE_ROUNDS):
            _, _, violations = safety.clearance_scan(
                p, fields.safety_geometry, config.margin_m, config.sample_spacing_m, exempt
            )
            if violations == 0:
                break
            done, _ = safety.repair(
                p,
                ~fixed,
                exempt,
                fields.safety_geometry,
                config.margin_m,
                config.sample_spacing_m,
                config.repair_rounds,
            )
            passes += int(done)
            p = np.ascontiguousarray(project(p, fields, config, movable))
    w[:, :3] = p
    return passes


# -- the field ----------------------------------------------------------------------------------------
def build_position_edit(rec: Any, index: int, scene: Any, cfg: Any, w: float, rs: float) -> Any:
    """The :class:`~gelato.engine.fields.Field` of a position edit (not compiled: applied before or after
    the iterations). A bound too far outside the scene is refused (:func:`check_bound_extents`)."""
    from gelato.engine.fields import Field

    if rec.type == "bound":
        problem = bound_extent_problem(rec, scene)
        if problem is not None:
            raise ConstraintError(f"constraint {index}: {problem}")
    target = scene.index(rec.target) if getattr(rec, "target", None) else -1
    direction = (0.0, 0.0, 0.0)
    if rec.type == "extend" and rec.direction:
        direction = tuple(float(c) for c in scene.axes.direction(rec.direction))  # type: ignore[assignment]
    amount = extend_amount(rec, EditDefaults.of(cfg)) if rec.type == "extend" else 0.0
    return Field(index, rec, rec.type, target, w, direction=direction, amount_m=amount)
