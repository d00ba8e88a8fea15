"""DS.2/3 command sets: the infeasible share, every proof re-checked from the written sample alone, and
the witnesses of the feasible interactions passed by the real observer."""

from __future__ import annotations

import re
from collections import Counter

import numpy as np
import pytest

from gelato.agents import ObserverConfig, observe
from gelato.agents.footprint import line_interval
from gelato.datasets.household_dataset import HouseholdGenerator
from gelato.datasets.household_sets import INFEASIBLE, INTERACTIONS
from gelato.scene import scene_from_dict

CFG = ObserverConfig()
_UNIT = {
    "left": (-1, 0, 0), "right": (1, 0, 0), "front": (0, 1, 0), "back": (0, -1, 0), "up": (0, 0, 1),
    "down": (0, 0, -1),
}  # fmt: skip


@pytest.fixture(scope="module")
def samples() -> list[dict]:
    generator = HouseholdGenerator("ds2")
    return [generator.draw(0, i) for i in range(200)]


def _kind(sample: dict) -> str | None:
    items = sample["meta"]["interactions"]
    return items[0]["kind"] if items else None


def test_share_flags_and_families(samples):
    infeasible = [s for s in samples if not s["expected"]["feasible"]]
    assert all(isinstance(s["expected"]["feasible"], bool) for s in samples)
    assert 0.10 <= len(infeasible) / len(samples) <= 0.20
    assert {_kind(s) for s in infeasible} == set(INFEASIBLE)
    assert {_kind(s) for s in samples if s["expected"]["feasible"]} - {None} == set(INTERACTIONS)
    for s in samples:
        n = len(s["expected"]["constraints"])
        conflicts = s["expected"].get("conflicts", [])
        assert bool(conflicts) == (not s["expected"]["feasible"])
        for c in conflicts:
            assert (
                set(c) <= {"constraints", "reason", "with"} and c["reason"] and re.search(r"\d", c["reason"])
            )
            assert c["constraints"] == sorted(set(c["constraints"])) and all(
                0 <= i < n for i in c["constraints"]
            )
            assert len(c["constraints"]) == (1 if c.get("with") else 2)
        for item in s["meta"]["interactions"]:
            assert item["feasible"] == s["expected"]["feasible"]
            if not item["feasible"]:  # the family's own commands are one proved group
                assert item["constraints"] in [c["constraints"] for c in conflicts]


# -- every proof, re-derived from the sample's JSON and the observer's thresholds -------------------
def _threshold(record: dict, change: float) -> float:
    t = record.get("intensity", 1.0) * change
    for key, cap in (("amount", lambda a: 0.5 * a), ("factor", lambda f: 0.5 * abs(1 - f))):
        if record.get(key) is not None:
            t = min(t, cap(record[key]))
    return t


def _ball_radius(raw: dict) -> float:
    """Radius of a ball about ``position`` holding the object, from its JSON parameters."""
    if raw["shape"] == "cuboid":
        return 0.5 * float(np.linalg.norm(raw["size"]))
    if raw["shape"] == "sphere":
        return raw["radius"]
    return float(np.hypot(raw["radius"], 0.5 * raw["height"]))  # cylinder, cone (centred at position)


def _solid_points(prim, raw: dict, rng: np.random.Generator, k: int = 4000) -> np.ndarray:
    pts = np.asarray(raw["position"]) + rng.uniform(-1, 1, size=(k, 3)) * _ball_radius(raw)
    return pts[prim.signed_distance(pts) <= 0.0]


def _holds(conflict: dict, sample: dict) -> bool:
    """Whether the conflict is a contradiction of the observer's checks, re-derived here."""
    scene = scene_from_dict(sample)
    raw = {o["name"]: o for o in sample["objects"]}
    path = np.asarray(sample["trajectory"])
    group = [sample["expected"]["constraints"][i] for i in conflict["constraints"]]
    tol = CFG.metric_tolerance_m
    if conflict.get("with") == "fixed_start":
        (r,) = group
        d0 = float(scene.object(r["target"]).primitive.signed_distance(path[:1, :3])[0])
        return d0 + CFG.position_tolerance_m < r["min_distance"] - tol
    if conflict.get("with") == "positions":  # a speed range the path never enters
        (r,) = group
        d = scene.object(r["target"]).primitive.signed_distance(path[:, :3])
        return float(d.min()) - CFG.position_tolerance_m > r["within"] + tol
    if conflict.get("with") == "obstacles":  # a shift blocked on more than 1 - share of the path
        (r,) = group
        need = r["amount"] - max(CFG.amount_tolerance_m, CFG.amount_tolerance_fraction * r["amount"])
        ts = np.linspace(0.0, need, 200)
        seg = np.linalg.norm(np.diff(path[:, :3], axis=0), axis=1)
        weight = np.r_[0.0, seg] / 2 + np.r_[seg, 0.0] / 2
        free = 0.0
        for p, w in zip(path[1:, :3], weight[1:], strict=True):
            sweep = p[None, :] + ts[:, None] * np.asarray(_UNIT[r["direction"]], dtype=float)[None, :]
            d = np.stack([o.primitive.signed_distance(sweep) for o in scene.objects], axis=1)
            free += w * (not ((d < CFG.margin_m) & (d < d[:1] - 1e-9)).any())
        return free / weight[1:].sum() < CFG.cartesian_share
    a, b = group
    kinds = {a["type"], b["type"]}
    if kinds == {"cartesian"} and not a.get("target") and not b.get("target"):
        if np.dot(_UNIT[a["direction"]], _UNIT[b["direction"]]) < 0:
            return min(_threshold(a, CFG.cartesian_change_m), _threshold(b, CFG.cartesian_change_m)) > 0
        lo, hi = sorted((a["amount"], b["amount"]))

        def slack(x):
            return max(CFG.amount_tolerance_m, CFG.amount_tolerance_fraction * x)

        return a["direction"] == b["direction"] and lo + slack(lo) < hi - slack(hi)
    if kinds == {"speed"} and not a.get("target") and not b.get("target"):
        if a["direction"] != b["direction"]:
            return min(_threshold(a, CFG.speed_change_fraction), _threshold(b, CFG.speed_change_fraction)) > 0
        lo, hi = sorted((a["factor"], b["factor"]))
        phi = CFG.factor_tolerance_fraction
        return bool((path[:, 3] >= CFG.speed_floor_mps).any()) and lo * (1 + phi) < hi * (1 - phi)
    if kinds == {"above", "below"}:
        need = [r.get("clearance", CFG.above_clearance_m) - (tol if "clearance" in r else 0.0) for r in group]
        return a["target"] == b["target"] and sum(need) > 0
    if kinds == {"distance"}:
        near, far = (a, b) if "max_distance" in a else (b, a)
        far_prim = scene.object(far["target"]).primitive
        centre = np.asarray(raw[near["target"]]["position"], dtype=float)[None, :]
        bound = float(far_prim.signed_distance(centre)[0]) + _ball_radius(raw[near["target"]])
        # the bound really holds: no point of the solid is farther from the other surface
        solid = _solid_points(
            scene.object(near["target"]).primitive, raw[near["target"]], np.random.default_rng(0)
        )
        assert len(solid) > 100 and float(far_prim.signed_distance(solid).max()) <= bound + 1e-9
        return near["max_distance"] + tol + bound < far["min_distance"] - tol
    return False


def test_every_conflict_is_a_contradiction_of_the_observer(samples):
    seen = Counter()
    for s in samples:
        for c in s["expected"].get("conflicts", []):
            assert _holds(c, s), (c, s["expected"]["constraints"])
            seen[c.get("with", "pair")] += 1
    assert seen["fixed_start"] > 0 and seen["pair"] > 0


# -- the witnesses: the pair alone passes its two checks --------------------------------------------
def _pair(sample: dict) -> tuple[list[dict], dict]:
    item = sample["meta"]["interactions"][0]
    return [sample["expected"]["constraints"][i] for i in item["constraints"]], item


def _roles(pair: list[dict], first) -> tuple[dict, dict]:
    """The pair ordered so that the record for which ``first`` holds comes first."""
    a, b = pair
    return (a, b) if first(a) else (b, a)


def _spacing(path: np.ndarray) -> np.ndarray:
    """``(N,)`` the length of path each waypoint stands for, as the observer measures it: the chord over
    about 2 cm of waypoints over their count, never under a quarter of the mean spacing. The sets' paths
    have their waypoints 2-10 cm apart, so that window is one neighbour each side (the ends: the segment)."""
    p = path[:, :3]
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    assert seg.mean() > 0.0067, "restated for waypoints at least ~7 mm apart (a 2 cm window of ±1)"
    lo, hi = np.maximum(np.arange(len(p)) - 1, 0), np.minimum(np.arange(len(p)) + 1, len(p) - 1)
    return np.maximum(np.linalg.norm(p[hi] - p[lo], axis=1) / (hi - lo), 0.25 * seg.mean())


def _nearest(d: np.ndarray, path: np.ndarray) -> np.ndarray:
    """The waypoints of ``path`` nearest a target by ``d`` that stand for 20 cm of it (issue #20: per
    length), at least 3: the observer's stretch, restated from its definition."""
    order = np.argsort(d, kind="stable")
    covered = np.cumsum(_spacing(path)[order])
    k = int(np.argmax(covered >= 0.2 - 1e-12)) + 1 if covered[-1] >= 0.2 - 1e-12 else len(d)
    return order[: min(max(k, 3), len(d))]


def _towards(prim, points: np.ndarray, moves: np.ndarray) -> np.ndarray:
    q = prim.closest_point(points)
    unit = (q - points) / np.linalg.norm(q - points, axis=1, keepdims=True)
    return points + moves[:, None] * unit


def _away_to(prim, points: np.ndarray, goal: float) -> np.ndarray:
    q = prim.query(points)
    return np.where((q.signed_distance < goal)[:, None], q.closest_point + goal * q.normal, points)


def _closer_target(d: np.ndarray, path: np.ndarray, intensity: float) -> float:
    before = float(d[_nearest(d, path)].mean())
    return intensity * min(CFG.distance_change_m, CFG.distance_headroom_fraction * (before - CFG.margin_m))


#: interaction -> which of its two records the witness below calls ``a``
_FIRST = {
    "closer_farther_neighbours": lambda r: r["direction"] == "closer",
    "closer_and_slower": lambda r: r["type"] == "distance",
    "local_and_global_speed": lambda r: bool(r.get("target")),
    "above_and_down": lambda r: r["type"] == "above",
    "farther_and_sideways": lambda r: r["type"] == "distance",
}


def _witness(sample: dict) -> np.ndarray:
    """The modified path the witness of the sample's interaction describes (household_proofs)."""
    scene = scene_from_dict(sample)
    path = np.array(sample["trajectory"], dtype=float)
    out = path.copy()
    pair, item = _pair(sample)
    kind = item["kind"]
    a, b = _roles(pair, _FIRST[kind])
    if kind == "closer_farther_neighbours":
        near, far = (scene.object(r["target"]).primitive for r in (a, b))
        d = near.signed_distance(path[:, :3])
        idx = _nearest(d, path)
        t1 = _closer_target(d, path, a["intensity"])
        moves = (d[idx] - CFG.margin_m) * t1 / (float(d[idx].mean()) - CFG.margin_m)
        out[idx, :3] = _towards(near, path[idx, :3], moves)
        d_far = far.signed_distance(path[:, :3])
        goal = float(d_far[_nearest(d_far, path)].mean()) + b["intensity"] * CFG.distance_change_m + 1e-6
        rest = np.setdiff1d(np.arange(len(path)), idx)
        out[rest, :3] = _away_to(far, path[rest, :3], goal)
    elif kind == "closer_and_slower":
        prim = scene.object(a["target"]).primitive
        d = prim.signed_distance(path[:, :3])
        idx = _nearest(d, path)
        movable = idx[idx != 0]
        room = d[movable] - CFG.margin_m
        out[movable, :3] = _towards(
            prim, path[movable, :3], room * len(idx) * _closer_target(d, path, a["intensity"]) / room.sum()
        )
        out[:, 3] *= 1 - b["intensity"] * CFG.speed_change_fraction - 1e-3
    elif kind == "local_and_global_speed":
        idx = _nearest(scene.object(a["target"]).primitive.signed_distance(path[:, :3]), path)
        rest = np.setdiff1d(np.arange(len(path)), idx)
        t1 = a["intensity"] * CFG.speed_change_fraction + 1e-3
        out[idx, 3] *= 1 - t1 if a["direction"] == "slower" else 1 + t1
        out[rest, 3] *= 1e3 if a["direction"] == "slower" else 0.25
    elif kind == "above_and_down":
        prim = scene.object(a["target"]).primitive
        interval = line_interval(prim, path[:, :3], (0, 0, 1))
        over = np.asarray(interval.hit)
        rise = np.where(
            over, np.maximum(CFG.above_clearance_m + 1e-6 + np.nan_to_num(interval.t_exit), 0.0), 0.0
        )
        drop = np.clip(scene.signed_distances(path[:, :3]).min(axis=1) - CFG.margin_m, 0.0, 0.1)
        out[1:, 2] += np.where(over, rise, -drop)[1:]
    elif kind == "farther_and_sideways":
        prim = scene.object(a["target"]).primitive
        u = np.asarray(_UNIT[b["direction"]], dtype=float)
        d = prim.signed_distance(path[:, :3])
        goal = float(d[_nearest(d, path)].mean()) + a["intensity"] * CFG.distance_change_m + 1e-6
        t2 = b["intensity"] * CFG.cartesian_change_m
        for k in (1.0, 1.5, 2.0, 3.0):
            out[1:, :3] = _away_to(prim, path[1:, :3] + k * t2 * u, goal)
            if float(((out[1:, :3] - path[1:, :3]) @ u).mean()) >= t2:
                break
    return out


def test_every_interaction_has_a_witness_the_observer_accepts(samples):
    seen = Counter()
    for s in samples:
        if not s["expected"]["feasible"] or not s["meta"]["interactions"] or seen[_kind(s)] >= 4:
            continue
        pair, _ = _pair(s)
        verdict = observe(s["trajectory"], _witness(s), scene_from_dict(s), pair)
        assert verdict.constraint_passed(0) and verdict.constraint_passed(1), (_kind(s), verdict.failures())
        seen[_kind(s)] += 1
    assert set(seen) == set(INTERACTIONS)


def test_the_manifest_counts_feasible_and_infeasible_samples(tmp_path) -> None:  # type: ignore[no-untyped-def]
    import json

    from gelato.datasets.generate import generate_dataset

    manifest = generate_dataset("ds2", 60, 4, tmp_path / "d", workers=1)
    rows = [json.loads(line) for line in (tmp_path / "d" / "samples.jsonl").read_text().splitlines()]
    infeasible = sum(r["expected"]["feasible"] is False for r in rows)
    assert manifest["tags"]["infeasible"] == infeasible
    assert manifest["tags"]["feasible"] == len(rows) - infeasible
