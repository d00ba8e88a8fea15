"""The ``latte`` evaluation preset: our learning-free engine set up to read LaTTe's commands as LaTTe does.

LaTTe's samples live in normalised units (positions in about [−0.3, 0.3], speeds a relative profile),
its objects are points, and each sample carries a locality radius ``R`` that the model takes as an
input. The ground truth is an elastic band pushed by a force field (``shared/reference/latte-dataset.md``,
:mod:`gelato.datasets.latte_band`). The preset maps each piece of that onto the engine's own terms;
nothing is fitted except ``distance_gain`` (see below):

============================  =================================================================
LaTTe                         engine setting
============================  =================================================================
objects are points            ``point_based=True`` (exact centre distances), no obstacle
                              repulsion and no safety repair (LaTTe has none)
locality radius ``R``         ``distance_range_m = R`` with a hard edge (``blend_fraction = 0``);
                              speed: a fall-off from the centre to ``R`` (``speed_range_m ≈ 0``,
                              blend ``≈ R``), the smooth stand-in for LaTTe's cone ``1 − d/R``
intensity weights 0.7/1/1.5   the parser's ``intensity`` (the same weights) scales every field
speed change ``10 L̄ s w``    speeds are lifted to ``v + c`` (``c = speed_offset``) so that the
(additive, ``L̄`` the mean    engine's multiplicative factor acts additively:
waypoint spacing)             ``c (f^{w φ} − 1) ≈ c w φ ln f`` with ``ln f = 10 L̄ / c``
cartesian push ≈ 0.07         ``default_amount_m = 0.07``, faded in over the first 20 % of the path
elastic band 0.1 : 0.5 :      ``k, k_ang, k_self = 0.4, 2.0, 0.2`` (the same ratios)
0.05 (wp : ang : self)
radial push ≈ 0.1 w           ``distance_gain = 0.05`` (chosen on the *train* split among 0.02,
                              0.05, 0.1, 0.2; the engine pulls towards a goal distance, LaTTe
                              pushes with a constant force, so no setting reproduces it exactly)
============================  =================================================================

The ablations switch one piece off: ``use_radius=False`` replaces ``R`` by its mean 0.6,
``use_intensity=False`` sets every intensity to 1, ``use_spacing=False`` replaces ``L̄`` by LaTTe's
typical 0.047, and ``speed_offset = 0.3`` feeds the engine the OVITA-shifted speeds as they are.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.engine import EngineConfig, reshape_once
from gelato.scene import Scene

__all__ = ["LATTE_VARIANTS", "LattePreset", "latte_engine_config", "reshape_latte", "to_engine_speeds"]


@dataclass(frozen=True)
class LattePreset:
    """The preset's constants (LaTTe's normalised units) and its ablation switches."""

    speed_offset: float = 10.0  #: ``c``: the engine sees speeds ``v + c`` (v unshifted)
    speed_per_spacing: float = 10.0  #: LaTTe's speed change at the object per unit intensity, / L̄
    typical_spacing: float = 0.047  #: ``L̄`` when ``use_spacing`` is off
    mean_radius: float = 0.6  #: ``R`` when ``use_radius`` is off (the mean of U[0.3, 0.9))
    distance_gain: float = 0.05
    closer_standoff: float = 0.05  #: LaTTe's force stops 0.05 from the object
    cartesian_shift: float = 0.07
    cartesian_ramp_fraction: float = 0.2
    k: float = 0.4
    k_ang: float = 2.0
    k_self: float = 0.2
    use_radius: bool = True
    use_intensity: bool = True
    use_spacing: bool = True


#: method name -> preset: the full preset and its ablations (the ``latte*`` methods of ``gelato eval``).
LATTE_VARIANTS: dict[str, LattePreset] = {
    "latte": LattePreset(),
    "latte-no-radius": LattePreset(use_radius=False),
    "latte-no-intensity": LattePreset(use_intensity=False),
    "latte-no-spacing": LattePreset(use_spacing=False),
    "latte-ovita-speed": LattePreset(speed_offset=0.3),
}


def _spacing(waypoints: NDArray[np.float64]) -> float:
    return float(np.linalg.norm(np.diff(waypoints[:, :3], axis=0), axis=1).mean())


def latte_engine_config(
    radius: float, spacing: float, types: Sequence[str], preset: LattePreset = LattePreset()
) -> EngineConfig:
    """The engine options of one LaTTe sample.

    Args:
        radius: the sample's locality radius ``R`` (normalised units).
        spacing: ``L̄``, the mean waypoint spacing of its input trajectory.
        types: the constraint types of the command (a speed command gets the cone-like fall-off).
        preset: constants and switches.
    """
    r = radius if preset.use_radius else preset.mean_radius
    spacing = spacing if preset.use_spacing else preset.typical_spacing
    log_f = preset.speed_per_spacing * spacing / preset.speed_offset  # ln f = 10 L̄ / c
    speed = "speed" in types
    return EngineConfig(
        k=preset.k,
        k_ang=preset.k_ang,
        k_self=preset.k_self,
        max_step_m=0.05,
        point_based=True,
        k_obstacle=0.0,
        repair=False,
        distance_range_m=r,
        cartesian_range_m=r,
        speed_range_m=1e-3 * r,
        # one blend for every field: a LaTTe sample has one command; a speed command's fall-off spans R
        blend_fraction=999.0 if speed else 0.0,
        distance_gain=preset.distance_gain,
        closer_standoff_m=preset.closer_standoff,
        default_amount_m=preset.cartesian_shift,
        cartesian_ramp_fraction=preset.cartesian_ramp_fraction,
        default_slower_factor=float(np.exp(-log_f)),
        default_faster_factor=float(np.exp(log_f)),
    )


def to_engine_speeds(
    waypoints: NDArray[np.float64], speed_shift: float, offset: float
) -> NDArray[np.float64]:
    """Rows with speeds ``v_data − shift + offset`` (the engine's view of LaTTe's relative profile)."""
    out = np.array(waypoints, dtype=np.float64)
    out[:, 3] += offset - speed_shift
    return out


def reshape_latte(
    trajectory: ArrayLike,
    scene: Scene,
    constraints: Sequence[Mapping[str, Any]],
    radius: float,
    *,
    speed_shift: float = 0.3,
    preset: LattePreset = LattePreset(),
    engine: EngineConfig | None = None,
) -> tuple[NDArray[np.float64], EngineConfig, list[dict[str, Any]]]:
    """One engine pass on a LaTTe sample with the preset; returns rows in the dataset's units.

    Args:
        trajectory: ``(N, 4)`` input rows, speeds shifted by ``speed_shift`` as written in the dataset.
        scene: its point objects.
        constraints: the parsed constraints.
        radius: the sample's ``R``.
        speed_shift: the manifest's ``speed_shift``.
        preset: constants and switches.
        engine: use these engine options instead of the preset's (a variant of them, say).

    Returns:
        ``(result rows (N, 4) with the dataset's speed shift, the engine options, the constraints used)``.
    """
    w = np.asarray(trajectory, dtype=np.float64)
    records = [dict(c) for c in constraints]
    if not preset.use_intensity:
        records = [dict(c, intensity=1.0) for c in records]
    cfg = engine or latte_engine_config(radius, _spacing(w), [str(c.get("type")) for c in records], preset)
    lifted = to_engine_speeds(w, speed_shift, preset.speed_offset)
    result = reshape_once(lifted, scene, records, cfg).trajectory.waypoints
    out = to_engine_speeds(result, preset.speed_offset, speed_shift)
    return out, cfg, records
