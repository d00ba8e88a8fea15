"""The D435-like depth noise: sigma ~ z^2, dropouts, quantisation, working range."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("open3d")
pytestmark = pytest.mark.perception

from gelato.perception.noise import NOISELESS, DepthNoise  # noqa: E402


def test_sigma_grows_with_distance_squared() -> None:
    noise = DepthNoise()
    assert noise.sigma_m(2.0) == pytest.approx(4 * noise.sigma_m(1.0))
    assert 0.002 < float(noise.sigma_m(1.0)) < 0.006  # a D435 at 1 m: a few millimetres


@pytest.mark.parametrize("z", [0.6, 1.5])
def test_flat_wall_noise_has_the_modelled_spread(z: float) -> None:
    noise = DepthNoise(dropout_fraction=0.0, correlation_px=0.0, subpixel_steps=0)
    depth = np.full((200, 200), z)
    out = noise.apply(depth, np.ones_like(depth), np.random.default_rng(0))
    inner = out[1:-1, 1:-1]
    assert np.all(inner > 0)
    assert np.std(inner) == pytest.approx(float(noise.sigma_m(z)), rel=0.1)
    assert abs(np.mean(inner) - z) < 0.2 * float(noise.sigma_m(z))


def test_correlated_noise_keeps_its_spread() -> None:
    noise = DepthNoise(dropout_fraction=0.0, subpixel_steps=0, correlation_px=2.0)
    depth = np.full((200, 200), 1.0)
    out = noise.apply(depth, np.ones_like(depth), np.random.default_rng(1))
    assert np.std(out[1:-1, 1:-1]) == pytest.approx(float(noise.sigma_m(1.0)), rel=0.15)
    # neighbours are correlated: their differences vary less than independent ones would
    diffs = np.diff(out, axis=1)
    assert np.std(diffs) < 0.8 * np.sqrt(2) * np.std(out)


def test_dropouts_edges_grazing_and_range() -> None:
    rng = np.random.default_rng(2)
    depth = np.full((100, 100), 1.0)
    depth[:, 50:] = 1.5  # a depth step between columns 49 and 50
    depth[0, 0] = 0.05  # closer than the sensor's minimum
    incidence = np.ones_like(depth)
    incidence[90:, :] = 0.05  # seen at grazing incidence
    noise = DepthNoise(dropout_fraction=0.1, edge_dropout_fraction=1.0)
    out = noise.apply(depth, incidence, rng)
    assert out[0, 0] == 0 and np.all(out[90:] == 0)
    assert np.all(out[:, 49:51] == 0)  # both sides of the step
    lost = np.mean(out[5:85, 5:45] == 0)
    assert 0.07 < lost < 0.13


def test_disparity_quantisation_gives_discrete_depths() -> None:
    noise = DepthNoise(disparity_sigma_px=0.0, dropout_fraction=0.0)
    depth = np.linspace(0.8, 0.9, 500).reshape(1, -1)
    out = noise.apply(depth, np.ones_like(depth), np.random.default_rng(0))
    fb = noise.focal_px * noise.baseline_m
    steps = fb / out[0, 1:-1] * noise.subpixel_steps
    np.testing.assert_allclose(steps, np.round(steps), atol=1e-6)


def test_noiseless_is_the_identity() -> None:
    depth = np.random.default_rng(3).uniform(0.2, 3.0, size=(20, 20))
    out = NOISELESS.apply(depth, np.full_like(depth, 0.01), np.random.default_rng(0))
    np.testing.assert_array_equal(out, depth)
