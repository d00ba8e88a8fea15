"""Closest-point markers, colours and bounds used by the figures."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.colors import to_rgba

from gelato.errors import UnknownObjectError
from gelato.scene.io import scene_from_dict
from gelato.viz import closest_markers
from gelato.viz.draw import data_bounds, object_color

SCENE = scene_from_dict(
    {
        "objects": [
            {
                "name": "red bowl",
                "shape": "cylinder",
                "position": [0.1, 0.2, 0.4],
                "radius": 0.07,
                "height": 0.06,
                "attributes": {"color": "red"},
            },
            {
                "name": "box",
                "shape": "cuboid",
                "position": [-0.2, 0.0, 0.4],
                "size": [0.1, 0.2, 0.1],
                "quaternion_xyzw": [0.0, 0.0, 0.3827, 0.9239],
                "attributes": {"color": "very shiny"},
            },
            {"name": "ground", "shape": "plane", "position": [0, 0, 0]},
        ]
    }
)


@pytest.mark.parametrize("seed", [0, 1])
def test_markers_lie_on_the_surface_for_waypoints_in_range(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = 80
    positions = np.array([0.0, 0.1, 0.45]) + rng.uniform(-0.35, 0.35, (n, 3))
    traj = np.column_stack([positions, np.full(n, 0.1)])
    range_m = 0.12
    markers = closest_markers(traj, SCENE, ["red bowl", "box", "red bowl"], range_m)
    assert [m.name for m in markers] == ["red bowl", "box"]
    for m in markers:
        prim = SCENE.object(m.name).primitive
        np.testing.assert_allclose(prim.signed_distance(m.surface), 0.0, atol=1e-9)
        np.testing.assert_array_equal(m.points, positions[m.waypoints])
        d = prim.signed_distance(positions)
        np.testing.assert_array_equal(np.sort(m.waypoints), np.flatnonzero(d <= range_m))
        # the marker is the nearest surface point: no farther than the signed distance says
        np.testing.assert_allclose(
            np.linalg.norm(m.points - m.surface, axis=1), np.abs(d[m.waypoints]), atol=1e-9
        )
    assert closest_markers(traj, SCENE, [], range_m) == []
    with pytest.raises(UnknownObjectError, match="piano"):
        closest_markers(traj, SCENE, ["piano"], range_m)


def test_colour_attribute_is_used_when_known() -> None:
    assert object_color(SCENE.objects[0], 0) == to_rgba("red")
    assert object_color(SCENE.objects[1], 1) != object_color(SCENE.objects[2], 2)  # palette for the unknown


def test_bounds_hold_paths_and_finite_objects_only() -> None:
    path = np.array([[0.0, 0.0, 1.0, 0.1], [0.5, 0.0, 1.0, 0.1]])
    lo, hi = data_bounds([path], SCENE)
    half_diagonal = (0.05 + 0.1) / np.sqrt(2.0)  # the box turned 45 degrees about z
    np.testing.assert_allclose(lo, [-0.2 - half_diagonal, -half_diagonal, 0.35], atol=1e-3)
    np.testing.assert_allclose(hi, [0.5, 0.27, 1.0], atol=1e-3)  # path end, bowl rim, path height
    assert np.all(np.isfinite([lo, hi])) and lo[2] > 0.3  # the infinite ground plane does not count
