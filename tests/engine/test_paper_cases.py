"""The paper's two geometry cases (Fig. "geo"): geometry-aware fields vs the point-based baseline.

The table is the paper's 1.2 x 0.8 m cuboid; the path passes 0.21 m over its top, across its whole
length and beyond.
"""

from __future__ import annotations

import numpy as np

from gelato.engine import EngineConfig, reshape_once
from gelato.geometry import Cuboid
from gelato.scene import Scene, SceneObject

from .conftest import TABLE_TOP_Z, straight_pass, table_scene

GEOMETRY = EngineConfig()
POINTS = EngineConfig(point_based=True)
CLOSER = [{"type": "distance", "direction": "closer", "target": "table", "intensity": 1.0}]
SLOWER = [{"type": "speed", "direction": "slower", "target": "table", "intensity": 1.0}]


def _over_table(x: np.ndarray, inset: float = 0.0) -> np.ndarray:
    return np.abs(x) <= 0.6 - inset


def test_closer_to_the_table_lowers_the_whole_tabletop_stretch_without_touching() -> None:
    traj = straight_pass(height=0.95)
    result = reshape_once(traj, table_scene(), CLOSER, GEOMETRY)
    x, z0, z = traj.positions[:, 0], traj.positions[:, 2], result.trajectory.positions[:, 2]
    over = _over_table(x, inset=0.05)
    drop = z0[over] - z[over]
    assert drop.min() > 0.08  # every waypoint over the top comes closer ...
    assert drop.max() - drop.min() < 0.01  # ... by the same amount: the surface, not the centre, decides
    assert z[over].min() >= TABLE_TOP_Z + GEOMETRY.margin_m  # ... and never reaches it
    assert result.safe and result.penetrating_waypoints == 0


def test_closer_to_the_table_point_based_heads_for_the_centre() -> None:
    traj = straight_pass(height=0.95)
    result = reshape_once(traj, table_scene(), CLOSER, POINTS)
    p0, p = traj.positions, result.trajectory.positions
    centre = np.array([0.0, 0.2, 0.72])
    over = _over_table(p0[:, 0], inset=0.05)
    drop = p0[:, 2] - p[:, 2]
    ends = over & (np.abs(p0[:, 0]) > 0.45)
    middle = np.abs(p0[:, 0]) < 0.15
    assert drop[ends].max() < 0.3 * drop[middle].min()  # a dip near the centre, the ends barely move
    moved = p - p0
    towards = np.einsum("ij,ij->i", moved, centre - p0) / np.linalg.norm(centre - p0, axis=1)
    assert np.all(towards[np.linalg.norm(moved, axis=1) > 1e-3] > 0)  # everything moves to the centre


def test_slow_down_near_the_table_covers_the_whole_stretch_above_it() -> None:
    traj = straight_pass(height=0.95)
    geometric = reshape_once(traj, table_scene(), SLOWER, GEOMETRY).trajectory.speeds_mps
    point = reshape_once(traj, table_scene(), SLOWER, POINTS).trajectory.speeds_mps
    x, v0 = traj.positions[:, 0], traj.speeds_mps
    over = _over_table(x)
    assert np.all(geometric[over] < 0.6 * v0[over])  # the whole tabletop stretch is slow
    edges = over & (np.abs(x) > 0.45)
    assert np.allclose(point[edges], v0[edges])  # the point-based baseline leaves the ends alone ...
    centre = np.abs(x) < 0.1
    assert np.all(point[centre] < 0.6 * v0[centre])  # ... and slows only near the centre


def test_point_based_closer_penetrates_a_thick_object_that_the_geometry_avoids() -> None:
    """Fig. "geo", left: pulled towards the centre point, the baseline goes into the object."""
    crate = SceneObject("crate", Cuboid.from_center_size([0.0, 0.2, 0.8], [0.5, 0.5, 0.3]))
    scene = Scene((crate,))
    traj = straight_pass(height=1.1)
    c = [{"type": "distance", "direction": "closer", "target": "crate", "intensity": 1.5}]
    point = reshape_once(traj, scene, c, POINTS)
    geometric = reshape_once(traj, scene, c, GEOMETRY)
    assert point.penetrating_waypoints > 0 and point.min_clearance < 0.0
    assert geometric.penetrating_waypoints == 0 and geometric.safe
    before = scene.signed_distances(traj.positions).min()
    assert geometric.min_clearance < before - 0.05  # and it did come closer
