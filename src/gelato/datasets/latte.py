"""A regeneration of LaTTe's synthetic dataset (``gelato dataset generate latte``).

Each sample: an initial trajectory and 2–6 named point objects (:mod:`.latte_trajectory`), one
command of the template grammar (:mod:`.latte_templates`), a locality radius ``R ~ U[0.3, 0.9)`` and
the elastic-band ground truth (:mod:`.latte_band`). A sample whose ground truth leaves
[−0.78, 0.78] (xyz or speed) or has a NaN is dropped and the next one drawn, until ``n`` are kept.

Speeds are written shifted by +0.3 (as OVITA does, so they are non-negative on input; the manifest
records ``speed_shift``). ``mode="faithful"`` keeps the reference generator's three defects, which
``mode="fixed"`` corrects:

* ``global_speed_no_change``: a global speed command whose template has an intensity slot ("walk a bit
  faster ", also "walk faster ") changes nothing (fixed: the whole path changes by ``s·w``);
* ``global_increase_slows``: "increase the speed " without an object slows down like "reduce the
  speed " (fixed: it speeds up);
* ``no_force_within_r_min``: waypoints nearer than 0.05 to the object get no distance force (fixed:
  they are pushed like the others).

The expected constraints say what the text asks for, whatever the mode.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.constraints import parse_constraints
from gelato.datasets import latte_band as band
from gelato.datasets.latte_templates import LatteCommand, draw_command
from gelato.datasets.latte_trajectory import LatteShapeConfig, initial_trajectory, point_objects
from gelato.datasets.vocabulary import object_vocabulary
from gelato.errors import ValidationError

__all__ = ["LATTE_MODES", "LatteConfig", "LatteGenerator", "expected_constraint"]

LATTE_MODES = ("faithful", "fixed")
_STREAM = 4  # this kind's key in the per-sample seed sequence [seed, key, index]


@dataclass(frozen=True)
class LatteConfig:
    """Options of the LaTTe generator (normalised units)."""

    mode: str = "faithful"  #: "faithful" keeps the reference's three defects, "fixed" corrects them
    speed_shift: float = 0.3  #: added to every written speed (input and ground truth)
    filter_bound: float = 0.78  #: a ground truth outside [−bound, bound] drops the sample
    radius_range: tuple[float, float] = (0.3, 0.9)  #: R ~ U[0.3, 0.9)
    decimals: int = 6  #: written precision
    shape: LatteShapeConfig = field(default_factory=LatteShapeConfig)
    band: band.BandConstants = field(default_factory=band.BandConstants)

    def __post_init__(self) -> None:
        if self.mode not in LATTE_MODES:
            raise ValidationError(f"unknown LaTTe mode {self.mode!r}; modes: {', '.join(LATTE_MODES)}")

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def expected_constraint(command: LatteCommand, names: list[str]) -> dict[str, Any]:
    """The gelato constraint record a command asks for (its intended meaning, defects aside)."""
    text = command.text.strip()
    if command.change_type == "cartesian":
        return {"type": "cartesian", "direction": command.direction, "intensity": 1.0, "text": text}
    record: dict[str, Any] = {"type": "distance" if command.change_type == "dist" else "speed"}
    if command.change_type == "dist":
        record["direction"] = "closer" if command.sign < 0 else "farther"
    else:
        record["direction"] = "slower" if command.sign < 0 else "faster"
    if command.target is not None:
        record["target"] = names[command.target]
    record["intensity"] = command.weight
    record["text"] = text
    return record


def _force(
    command: LatteCommand, rows: NDArray[np.float64], objects: NDArray[np.float64], mode: str, r_min: float
) -> tuple[int, float, float, list[str]]:
    """(force kind, sign, weight, defects that apply) of a command in a mode."""
    defects: list[str] = []
    sign, weight = command.sign, command.weight
    if command.change_type == "dist":
        d = np.linalg.norm(rows[1:, :3] - objects[command.target], axis=1)
        if mode == "faithful" and bool((d <= r_min).any()):
            defects.append("no_force_within_r_min")
        return band.FORCE_DISTANCE, sign, weight, defects
    if command.change_type == "cartesian":
        return band.FORCE_CARTESIAN, 1.0, 1.0, defects
    if command.target is not None:
        return band.FORCE_SPEED, sign, weight, defects
    if mode == "fixed":
        return band.FORCE_SPEED_GLOBAL, sign, weight, defects
    if command.has_intensity_slot:
        return band.FORCE_NONE, sign, weight, ["global_speed_no_change"]
    if sign > 0:
        defects.append("global_increase_slows")
    return band.FORCE_SPEED_GLOBAL, -1.0, 1.0, defects


class LatteGenerator:
    """Draws LaTTe samples: attempt ``a`` of a seed draws from ``default_rng([seed, 4, a])``."""

    kind = "latte"
    may_drop = True

    def __init__(self, config: LatteConfig | None = None) -> None:
        self.config = config or LatteConfig()

    def options(self) -> dict[str, Any]:
        return self.config.to_dict()

    def manifest_extra(self) -> dict[str, Any]:
        return {"speed_shift": self.config.speed_shift, "mode": self.config.mode}

    def draw(self, seed: int, attempt: int) -> dict[str, Any] | None:
        """One sample (without ``id`` and ``split``), or None when the ±0.78 filter drops it."""
        cfg = self.config
        rng = np.random.default_rng([seed, _STREAM, attempt])
        rows = initial_trajectory(rng, cfg.shape)
        objects = point_objects(rng, cfg.shape)
        names = object_vocabulary().sample_names(rng, len(objects))
        radius = float(rng.uniform(*cfg.radius_range))
        command = draw_command(rng, names)
        kind, sign, weight, defects = _force(command, rows, objects, cfg.mode, cfg.band.r_min)
        constants = cfg.band if cfg.mode == "faithful" else replace(cfg.band, r_min=0.0)
        truth = band.relax_band(
            rows,
            kind,
            obj=None if command.target is None else objects[command.target],
            sign=sign,
            weight=weight,
            radius=radius,
            direction=None if command.push is None else np.asarray(command.push),
            constants=constants,
        )
        if not np.all(np.isfinite(truth)) or float(np.abs(truth).max()) > cfg.filter_bound:
            return None
        shift = np.array([0.0, 0.0, 0.0, cfg.speed_shift])
        record = expected_constraint(command, names)
        parse_constraints([record], target_names=names)
        d = cfg.decimals
        return {
            "objects": [
                {"name": name, "x": round(float(x), d), "y": round(float(y), d), "z": round(float(z), d)}
                for name, (x, y, z) in zip(names, objects, strict=True)
            ],
            "trajectory": np.round(rows + shift, d).tolist(),
            "instruction": command.text,
            "locality_radius": round(radius, d),
            "expected": {
                "constraints": [record],
                "trajectory": np.round(truth + shift, d).tolist(),
                "locality_radius": round(radius, d),
            },
            "meta": {
                "change_type": command.change_type,
                "intensity_word": command.intensity_word,
                "global": command.change_type == "speed" and command.target is None,
                "defects": defects,
            },
        }
