"""LaTTe's metrics, deviation and the speed-zone share on constructed cases."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.errors import ValidationError
from gelato.evaluation.metrics import LATTE_METRICS, deviation, latte_metrics, speed_zone_share
from gelato.scene import scene_from_dict


def _path(n: int = 40, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    xyz = np.cumsum(rng.normal(scale=0.02, size=(n, 3)), axis=0)
    return np.column_stack([xyz, rng.uniform(0.1, 0.5, n)])


def test_identical_paths_score_zero() -> None:
    w = _path()
    m = latte_metrics(w, w)
    assert list(m) == list(LATTE_METRICS) and all(v == 0.0 for v in m.values())


def test_speed_offset_splits_into_the_speed_channel() -> None:
    w = _path()
    shifted = w.copy()
    shifted[1:, 3] += 0.1
    shifted[0, 3] += 5.0  # waypoint 0 is not compared
    m = latte_metrics(shifted, w)
    assert m["mse_speed"] == pytest.approx(0.01) and m["mse"] == pytest.approx(0.01 / 4)
    assert m["mae"] == pytest.approx(0.1 / 4) and m["mse_xyz"] == 0.0 and m["dfd_xyz"] == 0.0
    assert m["dfd_speed"] == pytest.approx(0.1) and m["dfd"] == pytest.approx(0.1)
    assert m["dtw"] <= 39 * 0.1 + 1e-12  # the diagonal path costs exactly 39 x 0.1


def test_mse_is_the_mean_over_every_element_of_waypoints_1_on() -> None:
    rng = np.random.default_rng(3)
    a, b = _path(seed=1), _path(seed=2)
    a[0] = b[0] + rng.normal(size=4)
    m = latte_metrics(a, b)
    assert m["mse"] == pytest.approx(np.mean((a[1:] - b[1:]) ** 2))
    assert m["mae_xyz"] == pytest.approx(np.mean(np.abs(a[1:, :3] - b[1:, :3])))
    assert latte_metrics(a, b, start=0)["mse"] == pytest.approx(np.mean((a - b) ** 2))


def test_shapes_are_checked() -> None:
    with pytest.raises(ValidationError, match="same length"):
        latte_metrics(_path(40), _path(39))
    with pytest.raises(ValidationError):
        latte_metrics(np.zeros((5, 3)), np.zeros((5, 3)))


def test_deviation() -> None:
    w = _path()
    moved = w.copy()
    moved[5, :3] += [0.03, 0.04, 0.0]
    d = deviation(w, moved)
    assert d["deviation_max"] == pytest.approx(0.05)
    assert d["deviation_rms"] == pytest.approx(0.05 / np.sqrt(len(w)))
    assert d["speed_change_rms"] == 0.0


def test_speed_zone_share_measures_from_the_real_surface() -> None:
    """A long table: slowing only near its centre changes a small share of the zone along it."""
    scene = scene_from_dict(
        {"objects": [{"name": "table", "shape": "cuboid", "position": [0, 0, 0], "size": [1.0, 0.4, 0.04]}]}
    )
    x = np.linspace(-0.8, 0.8, 81)
    w = np.column_stack([x, np.zeros_like(x), np.full_like(x, 0.1), np.full_like(x, 0.2)])
    # the path runs 8 cm above the top: within 0.15 m of the surface over it and a little beyond its ends
    zone = np.hypot(np.maximum(np.abs(x) - 0.5, 0.0), 0.08) <= 0.15
    assert zone.sum() > (np.abs(x) <= 0.5).sum()
    near_centre = w.copy()
    near_centre[np.abs(x) < 0.1, 3] *= 0.5
    everywhere = w.copy()
    everywhere[zone, 3] *= 0.5
    c = {"type": "speed", "direction": "slower", "target": "table"}
    assert speed_zone_share(w, near_centre, scene, c) == pytest.approx((np.abs(x) < 0.1).sum() / zone.sum())
    assert speed_zone_share(w, everywhere, scene, c) == 1.0
    assert speed_zone_share(w, w, scene, c) == 0.0
    assert speed_zone_share(w, w, scene, {"type": "speed", "direction": "slower"}) is None
    assert speed_zone_share(w, w, scene, dict(c, within=0.01)) is None  # nothing within 1 cm
