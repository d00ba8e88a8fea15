"""Safety and sanity: clearance from every object, smoothness, and nothing changed that was not asked.

These hold for every command, whatever its constraints:

- **clearance** — every waypoint, and points sampled every ``segment_spacing_m`` between waypoints,
  at least ``margin_m`` from every object's surface (signed distance, negative inside);
- **smoothness** — the bending energy ``E = sum_i theta_i^2 / l_i`` (turning angle ``theta_i`` at
  waypoint i, ``l_i`` the mean length of its two segments; the discrete integral of squared curvature,
  1/m) at most ``ratio * E_original + allowance``;
- **fixed start** — the first waypoint stays where the robot is;
- **unasked changes** — with no geometric constraint the positions stay put; with no speed constraint
  the speeds do.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.agents.verdict import Check, ObserverConfig, Safety
from gelato.errors import ValidationError
from gelato.scene import Scene
from gelato.trajectory import validate_waypoints
from gelato.trajectory.spacing import (
    COURSE_SPACING_M,
    course_points,
    local_spacing,
    measured_course,
    turning_angles,
)

__all__ = [
    "COURSE_SPACING_M",
    "bending_energy",
    "compute_safety",
    "course_points",
    "measured_course",
    "object_clearances",
    "safety_report",
    "sample_segments",
    "sanity_checks",
    "turning_angles",
]

Array = NDArray[np.float64]


#: points the safety check samples along a path at most (5 km at the default 5 mm spacing)
MAX_SEGMENT_SAMPLES = 1_000_000


def sample_segments(positions: Array, spacing_m: float) -> tuple[Array, NDArray[np.int64]]:
    """Points strictly between consecutive waypoints, at most ``spacing_m`` apart.

    Args:
        positions: ``(N, 3)`` waypoints, metres.
        spacing_m: largest gap between samples along a segment.

    Returns:
        ``(S, 3)`` sampled points and ``(S,)`` the index of the segment (its first waypoint) of each.
    """
    seg = np.diff(positions, axis=0)
    length = float(np.linalg.norm(seg, axis=1).sum())
    if length / spacing_m > MAX_SEGMENT_SAMPLES:
        raise ValidationError(
            f"the path is {length:.4g} m long: checking its clearance every {spacing_m * 1e3:g} mm would "
            f"take more than {MAX_SEGMENT_SAMPLES:,} points (are the waypoints in metres?)"
        )
    counts = np.ceil(np.linalg.norm(seg, axis=1) / spacing_m).astype(np.int64) - 1  # interior samples
    counts = np.maximum(counts, 0)
    segment = np.repeat(np.arange(len(seg), dtype=np.int64), counts)
    if segment.size == 0:
        return np.zeros((0, 3)), segment
    # k-th interior sample of a segment with c interior samples sits at fraction (k + 1) / (c + 1)
    first = np.cumsum(counts) - counts
    k = np.arange(segment.size) - np.repeat(first, counts)
    frac = (k + 1) / (counts[segment] + 1)
    return positions[segment] + frac[:, None] * seg[segment], segment


def _clearances(positions: Array, scene: Scene, spacing_m: float) -> tuple[Array, Array, NDArray[np.int64]]:
    """Signed distances ``(N, M)`` of the waypoints, ``(S, M)`` of the segment samples, and their segments."""
    samples, segment = sample_segments(positions, spacing_m)
    sd = scene.signed_distances(np.vstack([positions, samples]))  # one query for both
    return sd[: len(positions)], sd[len(positions) :], segment


def object_clearances(positions: Array, scene: Scene, spacing_m: float) -> Array:
    """``(M,)`` smallest signed distance (m) of the waypoints ``(N, 3)`` and their segments to each object."""
    sd_wp, sd_seg, _ = _clearances(positions, scene, spacing_m)
    return np.minimum(sd_wp.min(axis=0), sd_seg.min(axis=0) if len(sd_seg) else np.inf)


def safety_report(
    trajectory: ArrayLike,
    scene: Scene,
    margin: float = 0.01,
    *,
    original: ArrayLike | None = None,
    config: ObserverConfig | None = None,
) -> Safety:
    """Clearance of ``trajectory`` from every object of ``scene``.

    Args:
        trajectory: ``(N, 4)`` waypoints (or a :class:`~gelato.trajectory.Trajectory`), metres.
        scene: the objects.
        margin: required clearance, metres.
        original: when given (and ``config.inherit_original_violations``), an object the original
            already comes closer to than ``margin`` only needs to be kept at the original's clearance.
        config: the segment spacing and the inherit rule (defaults of :class:`ObserverConfig`).

    Returns:
        The :class:`Safety` record; ``passed`` is False when the margin is not kept.
    """
    cfg = config or ObserverConfig()
    positions = validate_waypoints(trajectory)[:, :3]
    original_clearance = None
    if original is not None and len(scene):
        p0 = validate_waypoints(original, "original trajectory")[:, :3]
        original_clearance = object_clearances(p0, scene, cfg.segment_spacing_m)
    return compute_safety(positions, scene, margin, cfg, original_clearance)


def compute_safety(
    positions: Array, scene: Scene, margin: float, cfg: ObserverConfig, original_clearance: Array | None
) -> Safety:
    """:func:`safety_report` from positions ``(N, 3)`` and the original's :func:`object_clearances`."""
    names = scene.names
    if not names:
        return Safety(float("inf"), 0, 0, "", 0, float(margin), True)
    sd_wp, sd_seg, segment = _clearances(positions, scene, cfg.segment_spacing_m)
    per_object = np.minimum(sd_wp.min(axis=0), sd_seg.min(axis=0) if len(sd_seg) else np.inf)  # (M,)
    required = np.full(len(names), float(margin))
    original_min = float("nan")
    if original_clearance is not None:
        original_min = float(original_clearance.min())
        if cfg.inherit_original_violations:
            required = np.minimum(required, original_clearance - 1e-9)
    j = int(np.argmin(per_object))
    wp_j = sd_wp[:, j].min()
    seg_j = sd_seg[:, j].min() if len(sd_seg) else np.inf
    nearest_wp = int(np.argmin(sd_wp[:, j])) if wp_j <= seg_j else int(segment[np.argmin(sd_seg[:, j])])
    inside_wp, inside_seg = sd_wp < 0.0, sd_seg < 0.0
    failing = np.flatnonzero(per_object < required)
    detail = ", ".join(f"{names[i]!r} at {per_object[i]:.4g} m (needs {required[i]:.4g})" for i in failing)
    return Safety(
        min_clearance=float(per_object[j]),
        penetrating_waypoints=int(inside_wp.any(axis=1).sum()),
        penetrating_segments=len(np.unique(segment[inside_seg.any(axis=1)])),
        nearest_object=names[j],
        nearest_waypoint=nearest_wp,
        margin=float(margin),
        passed=bool(len(failing) == 0),
        original_min_clearance=original_min,
        detail=detail,
    )


def bending_energy(positions: Array) -> float:
    """``sum_i theta_i^2 / l_i`` over interior waypoints (1/m); zero-length segments are skipped.

    For a smooth curve sampled finely this tends to the integral of squared curvature along it, so it
    hardly depends on the number of waypoints, while a kink of angle theta at spacing h costs theta^2/h.
    """
    seg = np.diff(positions, axis=0)
    length = np.linalg.norm(seg, axis=1)
    keep = length > 1e-12
    seg, length = seg[keep], length[keep]
    if len(seg) < 2:
        return 0.0
    cos = np.sum(seg[:-1] * seg[1:], axis=1) / (length[:-1] * length[1:])
    theta = np.arccos(np.clip(cos, -1.0, 1.0))
    return float(np.sum(theta**2 / (0.5 * (length[:-1] + length[1:]))))


#: the spacing (m) at which the smoothness checks see a dense path (:func:`measured_course`)
def _sharp_turns(original: Array, modified: Array, cfg: ObserverConfig) -> Check:
    """No new turn sharper than ``sharp_turn_rad``: a waypoint thrown out and back (a spike towards an
    object) turns almost 180 degrees at its tip, whatever the spacing, while its bending energy
    ``theta^2 / l`` over long segments stays small."""
    k = course_points(original[:, :3])
    a0 = turning_angles(measured_course(original[:, :3], k))
    a1 = turning_angles(measured_course(modified[:, :3], k))
    allowed = np.maximum(cfg.sharp_turn_rad, a0 + cfg.sharp_turn_slack_rad)
    excess = a1 - allowed
    i = int(np.argmax(excess))
    return Check(
        None, "sharp_turns", bool(excess[i] <= 0.0), "sharpest new turning angle (deg)",
        float(np.degrees(a0[i])), float(np.degrees(a1[i])), float(np.degrees(allowed[i])),
        "after <= threshold", f"waypoint {i}",
    )  # fmt: skip


def _kinks(original: Array, modified: Array, cfg: ObserverConfig) -> Check:
    """On a path denser than its course, no waypoint of the *change* stands farther from the midpoint of
    its neighbours' (``|Δ²(p_mod - p_orig)_i| / 2``) than ``kink_tolerance_m + kink_slope · h_i / 2``
    (``h_i`` the original's spacing there).

    The course the smoothness checks measure averages a waypoint knocked 2 cm aside at 5 mm spacing away;
    this does not. It ignores the original's own jitter (a smooth reshaping changes it by nothing), and a
    smooth change hardly registers at a fine spacing (``κ h² / 2``: 0.1 mm for a 3 mm radius at 0.8 mm).
    Per length: a corner where the change's slope turns by ``σ`` stands ``σ h / 2`` off at any spacing,
    so the allowance grows with ``h`` — a corner the same path has at 4 cm spacing (where no check sees
    inside a segment) passes at 1 cm as well, while a spike (a waypoint thrown out by ``a``: ``a`` off)
    does not.
    """
    change = modified[:, :3] - original[:, :3]
    off = 0.5 * np.linalg.norm(change[:-2] - 2.0 * change[1:-1] + change[2:], axis=1)
    allowed = cfg.kink_tolerance_m + 0.5 * cfg.kink_slope * local_spacing(original[:, :3])[1:-1]
    i = int(np.argmax(off - allowed))
    return Check(
        None, "kinks", bool(off[i] <= allowed[i]),
        "largest departure of a waypoint's change from its neighbours', over its allowance (m)",
        0.0, float(off[i]), float(allowed[i]),
        f"after <= {cfg.kink_tolerance_m:g} + {cfg.kink_slope:g} * spacing / 2", f"waypoint {i + 1}",
    )  # fmt: skip


def sanity_checks(
    original: Array,
    modified: Array,
    changes: set[str],
    config: ObserverConfig,
    original_energy: float | None = None,
    *,
    hold_start: bool = True,
    kink_reference: Array | None = None,
    turn_reference: Array | None = None,
) -> tuple[Check, ...]:
    """Smoothness, the fixed start and the unasked changes (``changes``: "positions" and/or "speeds").

    ``kink_reference``: what the ``kinks`` check measures the change from (``original`` when None) — the
    original as a bound clips it, whose flattening of a recording's jitter is asked for (issue #21);
    ``turn_reference``: what the sharp turns are allowed from (``original`` when None) — the path before
    a pattern: a zigzag of a few centimetres asks for no turn over 120 degrees, and one that turned 133
    degrees on a steep climb (its "across" flips there) was taken as asked."""
    cfg = config
    k = course_points(original[:, :3])
    e0 = bending_energy(measured_course(original[:, :3], k)) if original_energy is None else original_energy
    e1 = bending_energy(measured_course(modified[:, :3], k))
    bound = cfg.smoothness_ratio * e0 + cfg.smoothness_allowance_per_m
    checks = [
        Check(
            None,
            "smoothness",
            e1 <= bound,
            "bending energy, the sum of squared turning angles per length (1/m)",
            e0,
            e1,
            bound,
            f"after <= {cfg.smoothness_ratio:g} * before + {cfg.smoothness_allowance_per_m:g}",
        )
    ]
    if cfg.fixed_start and hold_start:  # an endpoint edit of the start checks the start itself
        moved = float(np.linalg.norm(modified[0, :3] - original[0, :3]))
        checks.append(
            Check(
                None,
                "fixed_start",
                moved <= cfg.position_tolerance_m,
                "displacement of the first waypoint (m)",
                0.0,
                moved,
                cfg.position_tolerance_m,
                "after <= threshold",
            )
        )
    if "positions" in changes:
        checks.append(_sharp_turns(original if turn_reference is None else turn_reference, modified, cfg))
        if len(original) > 3 and course_points(original[:, :3]) < len(original):
            checks.append(_kinks(original if kink_reference is None else kink_reference, modified, cfg))
    else:
        shift = np.linalg.norm(modified[:, :3] - original[:, :3], axis=1)
        i = int(np.argmax(shift))
        checks.append(
            Check(
                None,
                "positions_unchanged",
                bool(shift[i] <= cfg.position_tolerance_m),
                "largest waypoint displacement, no geometric constraint asked for one (m)",
                0.0,
                float(shift[i]),
                cfg.position_tolerance_m,
                "after <= threshold",
                f"waypoint {i}",
            )
        )
    if "speeds" not in changes:
        v0, v1 = original[:, 3], modified[:, 3]
        allowed = np.maximum(cfg.speed_tolerance_mps, cfg.speed_tolerance_fraction * v0)
        excess = np.abs(v1 - v0) - allowed
        i = int(np.argmax(excess))
        checks.append(
            Check(
                None,
                "speeds_unchanged",
                bool(excess[i] <= 0.0),
                "largest speed change, no speed constraint asked for one (m/s)",
                0.0,
                float(abs(v1[i] - v0[i])),
                float(allowed[i]),
                "after <= threshold",
                f"waypoint {i}",
            )
        )
    return tuple(checks)
