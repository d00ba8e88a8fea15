"""Household scenes and the initial paths through them."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.datasets.household import COLORS, OVERHEAD, TABLETOP, HouseholdConfig, household_scene
from gelato.datasets.paths import PathConfig, initial_path, object_clearances


@pytest.fixture(scope="module")
def scenes():
    return [household_scene(np.random.default_rng([8, i]), HouseholdConfig()) for i in range(60)]


@pytest.fixture(scope="module")
def paths(scenes):
    return [initial_path(np.random.default_rng([9, i]), hs, PathConfig()) for i, hs in enumerate(scenes)]


def _surface_samples(prim, rng, k=64):
    directions = rng.normal(size=(k, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    return prim.closest_point(prim.position + directions)


def test_names_attributes_and_counts(scenes):
    for hs in scenes:
        names = hs.scene.names
        assert len(set(names)) == len(names) and names[0] == "table"
        assert 1 <= len(hs.tabletop) <= 7 and len(hs.overhead) <= 1
        for raw in hs.objects[1:]:
            category = raw["attributes"]["category"]
            table = TABLETOP.get(category) or OVERHEAD[category]
            assert raw["shape"] == table.shape and raw["attributes"]["fragile"] == table.fragile
            if category in TABLETOP:
                color = raw["attributes"]["color"]
                assert color in COLORS and raw["name"] == f"{color} {category}"


def test_tabletop_objects_rest_on_the_table_inside_its_edges(scenes):
    for hs in scenes:
        for name in hs.tabletop:
            prim = hs.scene.object(name).primitive
            lowest = prim.closest_point(prim.position - np.array([0.0, 0.0, 10.0]))
            assert abs(lowest[2] - hs.top_z) < 1e-3, name
            local = hs.table_axes @ (prim.position - hs.table_center)
            assert np.all(np.abs(local) <= np.array(hs.table_half) + 1e-9)
        for name in hs.overhead:
            assert hs.scene.object(name).position[2] > hs.top_z + 0.4


def test_objects_do_not_overlap(scenes):
    rng = np.random.default_rng(1)
    for hs in scenes:
        for name in hs.tabletop:
            surface = _surface_samples(hs.scene.object(name).primitive, rng)
            others = [j for j, n in enumerate(hs.scene.names) if n not in (name, "table")]
            assert hs.scene.signed_distances(surface)[:, others].min() > 0.0


def test_paths_keep_clear_of_every_surface_and_above_the_table(scenes, paths):
    cfg = PathConfig()
    for hs, wp in zip(scenes, paths, strict=True):
        assert cfg.waypoints[0] <= len(wp) < cfg.waypoints[1] and wp.shape[1] == 4
        assert hs.scene.signed_distances(wp[:, :3]).min() >= cfg.min_clearance_m - 1e-9
        assert wp[:, 2].min() >= hs.top_z + cfg.min_height_m - 1e-9
        assert np.all(wp[:, 3] > 0.0) and wp[:, 3].max() <= 0.25 * 1.15 + 1e-9
        steps = np.linalg.norm(np.diff(wp[:, :3], axis=0), axis=1)
        assert steps.max() < 3.0 * np.median(steps)  # evenly spaced by arc length
        for end in (wp[0, :3], wp[-1, :3]):
            local = hs.table_axes @ (end - hs.table_center)
            assert np.any(np.abs(local) > np.array(hs.table_half))  # starts / ends beyond an edge


def test_clearances_vary_and_some_objects_are_out_of_range(scenes, paths):
    nearest, tabletop = [], []
    for hs, wp in zip(scenes, paths, strict=True):
        clearance = object_clearances(hs, wp[:, :3])
        nearest.append(min(clearance[n] for n in hs.tabletop + hs.overhead))
        tabletop.extend(clearance[n] for n in hs.tabletop)
    assert min(nearest) < 0.03 and max(nearest) > 0.08
    assert np.mean(np.array(tabletop) > 0.3) > 0.05
