"""The LaTTe preset: its settings follow R, L̄ and the intensity, and it tracks LaTTe's ground truth."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import gelato
from gelato.datasets import load_dataset
from gelato.evaluation.latte_preset import (
    LATTE_VARIANTS,
    LattePreset,
    latte_engine_config,
    reshape_latte,
    to_engine_speeds,
)
from gelato.evaluation.metrics import latte_metrics
from gelato.sample import sample_from_dict
from gelato.scene import scene_from_dict


def test_engine_speeds_round_trip() -> None:
    w = np.random.default_rng(0).uniform(0.0, 0.6, size=(40, 4))
    lifted = to_engine_speeds(w, 0.3, 10.0)
    np.testing.assert_allclose(lifted[:, 3], w[:, 3] + 9.7)
    np.testing.assert_allclose(to_engine_speeds(lifted, 10.0, 0.3), w)
    np.testing.assert_array_equal(lifted[:, :3], w[:, :3])


def test_config_follows_radius_spacing_and_switches() -> None:
    cfg = latte_engine_config(0.45, 0.05, ["distance"])
    assert cfg.distance_range_m == 0.45 and cfg.blend_fraction == 0.0 and cfg.point_based
    assert np.log(cfg.default_faster_factor) == pytest.approx(10 * 0.05 / 10.0)
    speed = latte_engine_config(0.45, 0.05, ["speed"])
    assert speed.speed_range_m * (1 + speed.blend_fraction) == pytest.approx(0.45)  # fall-off ends at R
    no_r = latte_engine_config(0.45, 0.05, ["distance"], LattePreset(use_radius=False))
    assert no_r.distance_range_m == LattePreset().mean_radius
    no_l = latte_engine_config(0.45, 0.05, ["speed"], LattePreset(use_spacing=False))
    assert np.log(no_l.default_faster_factor) == pytest.approx(10 * LattePreset().typical_spacing / 10.0)


def test_speed_change_at_the_object_is_latte_s_ten_spacings_times_the_weight() -> None:
    """A path straight through a point object: the change peaks there at ≈ 10 L̄ w and vanishes beyond R."""
    n = 40
    x = np.linspace(-0.3, 0.3, n)
    w = np.column_stack([x, np.zeros(n), np.zeros(n), np.full(n, 0.3)])
    scene = scene_from_dict({"objects": [{"name": "banjo", "x": float(x[20]), "y": 0.0, "z": 0.0}]})
    spacing = float(x[1] - x[0])
    for weight in (0.7, 1.0, 1.5):
        c = [{"type": "speed", "direction": "slower", "target": "banjo", "intensity": weight}]
        out, _, _ = reshape_latte(w, scene, c, 0.2, speed_shift=0.3)
        dv = out[:, 3] - w[:, 3]
        assert dv[20] == pytest.approx(-10 * spacing * weight, rel=0.1)
        assert np.all(dv[np.abs(x - x[20]) >= 0.2] == pytest.approx(0.0, abs=1e-6))
        np.testing.assert_allclose(out[:, :3], w[:, :3])


def test_preset_beats_copying_on_generated_latte_samples(latte_dir: Path) -> None:
    manifest, samples = load_dataset(latte_dir)
    errors: dict[str, list[float]] = {name: [] for name in ("copy", *LATTE_VARIANTS)}
    for raw in samples:
        sample = sample_from_dict(raw)
        truth = np.asarray(raw["expected"]["trajectory"])
        parsed = gelato.parse_instruction(sample.instruction, sample.scene)["constraints"]
        errors["copy"].append(latte_metrics(sample.trajectory.waypoints, truth)["mse"])
        for name, preset in LATTE_VARIANTS.items():
            out, _, _ = reshape_latte(
                sample.trajectory.waypoints, sample.scene, parsed, raw["locality_radius"],
                speed_shift=manifest["speed_shift"], preset=preset,
            )  # fmt: skip
            errors[name].append(latte_metrics(out, truth)["mse"])
    mse = {k: float(np.mean(v)) for k, v in errors.items()}
    assert mse["latte"] < 0.5 * mse["copy"]
    assert mse["latte"] < mse["latte-ovita-speed"]  # the multiplicative speed on shifted speeds is far off
