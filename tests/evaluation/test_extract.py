"""The ExTraCT-style baseline: template matching picks the asked feature; deformations are fixed and local."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.evaluation.extract import FEATURES, ExtractConfig, extract_baseline, match_feature
from gelato.scene import scene_from_dict

SCENE = scene_from_dict(
    {
        "objects": [
            {
                "name": "red bowl",
                "shape": "cylinder",
                "position": [0.0, 0.1, 0.0],
                "radius": 0.05,
                "height": 0.04,
            },
            {
                "name": "blue vase",
                "shape": "cylinder",
                "position": [0.3, -0.1, 0.0],
                "radius": 0.04,
                "height": 0.2,
            },
        ]
    }
)


def _path(n: int = 50) -> np.ndarray:
    x = np.linspace(-0.5, 0.5, n)
    return np.column_stack([x, np.zeros(n), np.full(n, 0.05), np.full(n, 0.2)])


@pytest.mark.parametrize(
    ("text", "feature", "target"),
    [
        ("move closer to the red bowl", "closer", "red bowl"),
        ("please stay away from the vase", "farther", "blue vase"),
        ("slow down when you pass the blue vase", "slower_near", "blue vase"),
        ("go a bit faster", "faster", None),
        ("move more to the left", "left", None),
        ("go higher", "up", None),
    ],
)
def test_match_feature(text: str, feature: str, target: str | None) -> None:
    got, name, description, score = match_feature(text, SCENE.names)
    assert (got, name) == (feature, target)
    assert 0.0 <= score <= 100.0 and description


def test_every_feature_is_reachable_from_its_own_description() -> None:
    for feature, (_, _, needs_object, templates) in FEATURES.items():
        text = templates[0].format(obj="red bowl")
        got, name, _, _ = match_feature(text, SCENE.names)
        assert got == feature and (name == "red bowl" if needs_object else name is None)


def test_closer_is_local_fixed_and_keeps_the_start() -> None:
    w = _path()
    cfg = ExtractConfig(distance=0.04)
    out = extract_baseline(w, SCENE, "get closer to the red bowl", cfg).trajectory
    centre = SCENE.object("red bowl").position
    d0 = np.linalg.norm(w[:, :3] - centre, axis=1)
    d1 = np.linalg.norm(out[:, :3] - centre, axis=1)
    i = int(np.argmin(d0))
    assert d0[i] - d1[i] == pytest.approx(0.04, abs=1e-9)  # the fixed magnitude at the peak
    assert np.all(d1 <= d0 + 1e-12) and np.array_equal(out[0], w[0])
    assert np.abs(out[-1, :3] - w[-1, :3]).max() < 1e-3  # far along the path the weight has vanished
    strong = extract_baseline(w, SCENE, "get much closer to the red bowl", cfg).trajectory
    np.testing.assert_allclose(strong, out)  # intensity words do not change a fixed deformation
    assert np.array_equal(out[:, 3], w[:, 3])


def test_direction_and_speed_features() -> None:
    w = _path()
    left = extract_baseline(w, SCENE, "go to the left", ExtractConfig(cartesian=0.05)).trajectory
    assert left[-1, 0] == pytest.approx(w[-1, 0] - 0.05) and left[0, 0] == w[0, 0]
    np.testing.assert_array_equal(left[:, 1:], w[:, 1:])
    slow = extract_baseline(
        w, SCENE, "slow down near the blue vase", ExtractConfig(slower_factor=0.5)
    ).trajectory
    ratio = slow[:, 3] / w[:, 3]
    i = int(np.argmin(np.linalg.norm(w[:, :3] - SCENE.object("blue vase").position, axis=1)))
    assert ratio[i] == pytest.approx(0.5, abs=0.01) and ratio[0] == 1.0 and ratio.min() >= 0.5 - 1e-12
    np.testing.assert_array_equal(slow[:, :3], w[:, :3])
