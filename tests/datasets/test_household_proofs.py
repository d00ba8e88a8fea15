"""The conflict proofs on hand-made records: each family found, and its near misses not."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.agents import ObserverConfig
from gelato.datasets.commands import SceneContext
from gelato.datasets.household import HouseholdConfig, household_scene
from gelato.datasets.household_proofs import (
    adds_conflict,
    find_conflicts,
    pair_conflict,
    reach_bound,
    start_conflict,
)
from gelato.datasets.paths import PathConfig, initial_path, object_clearances

CFG = ObserverConfig()


@pytest.fixture(scope="module")
def ctx() -> SceneContext:
    for i in range(50):  # a scene with two tabletop objects and something overhead
        rng = np.random.default_rng([21, i])
        hs = household_scene(rng, HouseholdConfig())
        if len(hs.tabletop) >= 2 and hs.overhead:
            wp = initial_path(rng, hs, PathConfig())
            return SceneContext(hs, object_clearances(hs, wp[:, :3]), wp)
    raise AssertionError("no suitable scene")


def _shift(direction, **kw):
    return {"type": "cartesian", "direction": direction, "intensity": 1.0, **kw}


def _speed(direction, **kw):
    return {"type": "speed", "direction": direction, "intensity": 1.0, **kw}


def test_shifts_and_speeds(ctx):
    assert pair_conflict(_shift("left"), _shift("right", amount=0.05), ctx, CFG)
    assert pair_conflict(_shift("up", intensity=0.7), _shift("down"), ctx, CFG)
    assert not pair_conflict(_shift("left"), _shift("front"), ctx, CFG)
    target = ctx.household.tabletop[0]
    assert not pair_conflict(_shift("left", target=target), _shift("right"), ctx, CFG)  # only near it
    # amounts: |M - a| <= max(1 cm, 10 %) for both
    assert "within 1 cm of 5 cm" in pair_conflict(
        _shift("left", amount=0.05), _shift("left", amount=0.1), ctx, CFG
    )
    assert not pair_conflict(_shift("left", amount=0.03), _shift("left", amount=0.05), ctx, CFG)
    assert pair_conflict(_speed("slower"), _speed("faster", factor=2.0), ctx, CFG)
    assert not pair_conflict(_speed("slower"), _speed("faster", target=target), ctx, CFG)
    assert pair_conflict(_speed("slower", factor=0.25), _speed("slower", factor=0.5), ctx, CFG)
    assert not pair_conflict(_speed("slower", factor=0.7), _speed("slower", factor=0.8), ctx, CFG)


def test_above_and_below(ctx):
    x, y = ctx.household.overhead[0], ctx.household.tabletop[0]
    above = {"type": "above", "direction": "up", "target": x, "intensity": 1.0}
    assert pair_conflict(
        above, {"type": "below", "direction": "down", "target": x, "clearance": 0.03}, ctx, CFG
    )
    assert not pair_conflict(above, {"type": "below", "direction": "down", "target": y}, ctx, CFG)


def test_within_and_beyond_uses_a_true_bound(ctx):
    scene = ctx.household.scene
    a, b = ctx.household.tabletop[:2]
    reach = reach_bound(ctx, a, b)
    prim = scene.object(a).primitive
    rng = np.random.default_rng(0)
    pts = prim.position + rng.uniform(-1, 1, size=(20000, 3)) * prim.bounding_radius()
    solid = pts[prim.signed_distance(pts) <= 0]
    sampled = float(scene.object(b).primitive.signed_distance(solid).max())
    assert sampled <= reach <= sampled + prim.bounding_radius() * 2
    assert reach_bound(ctx, a, a) == 0.0
    tol = CFG.metric_tolerance_m
    near = {"type": "distance", "direction": "closer", "target": a, "intensity": 1.0, "max_distance": 0.02}
    far = {"type": "distance", "direction": "farther", "target": b, "intensity": 1.0}
    proved = pair_conflict(near, far | {"min_distance": 0.02 + reach + 2 * tol + 0.001}, ctx, CFG)
    assert proved and a in proved and b in proved
    assert not pair_conflict(near, far | {"min_distance": 0.02 + reach + 2 * tol - 0.001}, ctx, CFG)


def test_fixed_start_and_the_whole_set(ctx):
    name = ctx.household.tabletop[0]
    d0 = float(ctx.distances[0, ctx.household.scene.index(name)])
    far = {"type": "distance", "direction": "farther", "target": name, "intensity": 1.0}
    margin = CFG.position_tolerance_m + CFG.metric_tolerance_m
    assert start_conflict(far | {"min_distance": round(d0 + margin + 0.002, 4)}, ctx, CFG)
    assert not start_conflict(far | {"min_distance": round(d0 + margin - 0.002, 4)}, ctx, CFG)
    records = [_shift("left"), far | {"min_distance": d0 + 0.05}, _speed("faster"), _shift("right")]
    found = find_conflicts(records, ctx, CFG)
    assert [c["constraints"] for c in found] == [[1], [0, 3]]
    assert found[0]["with"] == "fixed_start" and "with" not in found[1]
    assert adds_conflict(_speed("slower"), records, ctx, CFG)
    assert not adds_conflict(_shift("front"), records, ctx, CFG)
