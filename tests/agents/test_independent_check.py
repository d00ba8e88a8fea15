"""No false success (issue #10): whenever ``gelato.reshape`` says ``success``, an independent checker agrees.

The checker (``tests/agents/independent.py``) shares no code with the observer: it reads the scene from
the sample's JSON, measures distances to dense surface samples, casts vertical lines through the solids
with its own membership tests and restates the documented thresholds of ``docs/observer.md``. Fresh
DS.1 / DS.2 samples are reshaped from their expected constraints (no parsing involved) and every success
is re-judged; the hand-made cases below show that each rule of the checker can fail (with the rules of
issue #19: the share moved by a Cartesian shift and its amount, "local", an empty `within` zone,
specific beats general), and the calibration tests that its sampling error stays inside the bound its
tolerances are built on. ``benchmarks/loopholes.py`` runs the same re-judging on parsed instructions.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import gelato
from gelato.datasets import generate_dataset

from .independent import (
    R_COV,
    Checker,
    IndependentScene,
    Solid,
    check,
    distance_error,
    failures,
)

SEED = 123


# -- the system against the independent checker ----------------------------------------------------
def _samples(kind: str, n: int, seed: int, root: Path) -> list[dict[str, Any]]:
    generate_dataset(kind, n, seed, root / kind)
    lines = (root / kind / "samples.jsonl").read_text(encoding="utf-8").splitlines()
    return [json.loads(line) for line in lines if line.strip()]


def _judge(kind: str, n: int, seed: int, root: Path) -> tuple[int, int, list[str], list[str]]:
    """Reshape every sample; return (successes checked, infeasible skipped, disagreements, notes)."""
    checked, infeasible, problems, notes = 0, 0, [], []
    for sample in _samples(kind, n, seed, root):
        sid = sample["id"]
        constraints = sample["expected"]["constraints"]
        path = root / f"{sid}.json"
        path.write_text(json.dumps(sample), encoding="utf-8")
        original = np.asarray(sample["trajectory"], dtype=float)
        result = gelato.reshape(original, gelato.load_scene(path), constraints, concurrent=False)
        feasible = sample["expected"].get("feasible", True) is not False
        if not feasible:
            infeasible += 1
            if result.success:
                problems.append(
                    f"{sid}: success on a sample built to be infeasible (expected.feasible false)"
                )
            continue
        if not result.success:
            continue
        checked += 1
        checker = Checker(IndependentScene(sample), original, np.asarray(result.trajectory), constraints)
        bad = failures(checker.run())
        if checker.unchecked:
            notes.append(
                f"{sid}: constraint types not judged independently: {sorted(set(checker.unchecked))}"
            )
        for finding in bad:
            text = ""
            if finding.constraint is not None:
                c = constraints[finding.constraint]
                text = " " + json.dumps({k: v for k, v in c.items() if k != "text"}, sort_keys=True)
            problems.append(f"{sid}: {finding}{text}")
    return checked, infeasible, problems, notes


def _assert_no_false_success(kind: str, n: int, seed: int, root: Path) -> None:
    checked, infeasible, problems, notes = _judge(kind, n, seed, root)
    summary = (
        f"{kind} n={n} seed={seed}: {checked} successes checked, {infeasible} infeasible samples skipped"
    )
    print(summary, *notes, sep="\n")
    assert checked > 0, summary + ": no success to check"
    assert not problems, (
        summary
        + f"; {len(problems)} disagreements (success claimed, independent measure says no):\n"
        + "\n".join(problems)
    )


@pytest.mark.parametrize(("kind", "n"), [("ds1", 40), ("ds2", 30)])
def test_no_false_success(kind: str, n: int, tmp_path: Path) -> None:
    _assert_no_false_success(kind, n, SEED, tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize(("kind", "n", "seed"), [("ds1", 200, 2024), ("ds2", 150, 2024)])
def test_no_false_success_more_samples(kind: str, n: int, seed: int, tmp_path: Path) -> None:
    _assert_no_false_success(kind, n, seed, tmp_path)


# -- calibration: the sampled distances stay within the error bound of the tolerances --------------
def _exact_local(shape: str, p: dict[str, Any], q: np.ndarray) -> np.ndarray:
    """Exact signed distances in the local frame, written here for calibration only."""
    if shape == "sphere":
        return np.linalg.norm(q, axis=1) - p["radius"]
    if shape == "cuboid":
        e = np.abs(q) - 0.5 * np.asarray(p["size"])
        return np.linalg.norm(np.maximum(e, 0.0), axis=1) + np.minimum(e.max(axis=1), 0.0)
    if shape == "capsule":
        zc = np.clip(q[:, 2], -0.5 * p["height"], 0.5 * p["height"])
        return np.linalg.norm(q - np.column_stack([0 * zc, 0 * zc, zc]), axis=1) - p["radius"]
    rho, z = np.hypot(q[:, 0], q[:, 1]), q[:, 2]
    r, h = p["radius"], p["height"]
    if shape == "cylinder":
        e = np.column_stack([rho - r, np.abs(z) - 0.5 * h])
        return np.linalg.norm(np.maximum(e, 0.0), axis=1) + np.minimum(e.max(axis=1), 0.0)
    assert shape == "cone"  # the (rho, z) half-section is the triangle base (0..r, -h/2), apex (0, h/2)
    pts = np.column_stack([rho, z])

    def seg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        t = np.clip((pts - a) @ (b - a) / ((b - a) @ (b - a)), 0.0, 1.0)
        return np.linalg.norm(pts - (a + t[:, None] * (b - a)), axis=1)

    base0, base1, apex = np.array([0.0, -0.5 * h]), np.array([r, -0.5 * h]), np.array([0.0, 0.5 * h])
    d = np.minimum(seg(base0, base1), seg(base1, apex))
    inside = (np.abs(z) <= 0.5 * h) & (rho <= r * (0.5 * h - z) / h)
    return np.where(inside, -d, d)


CALIBRATION_SHAPES = [
    {"shape": "sphere", "radius": 0.04},
    {"shape": "cuboid", "size": [0.5, 0.3, 0.03]},
    {"shape": "cuboid", "size": [0.05, 0.05, 0.05]},
    {"shape": "cylinder", "radius": 0.035, "height": 0.1},
    {"shape": "cylinder", "radius": 0.12, "height": 0.02},
    {"shape": "cone", "radius": 0.06, "height": 0.15},
    {"shape": "capsule", "radius": 0.03, "height": 0.12},
]


@pytest.mark.parametrize("spec", CALIBRATION_SHAPES, ids=lambda s: s["shape"])
def test_sampled_distance_within_its_error_bound(spec: dict[str, Any]) -> None:
    rng = np.random.default_rng(7)
    quat = Rotation.from_euler("xyz", rng.uniform(-1, 1, 3)).as_quat()  # [x, y, z, w]
    obj = Solid.from_json({"name": "o", "position": [0.1, -0.2, 0.8], "quaternion_xyzw": quat, **spec})
    # points from on the surface to 30 cm away, in and out
    radius = obj.bounding_radius()
    directions = rng.normal(size=(3000, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    scale = np.concatenate([rng.uniform(0.0, 1.2, 2000), rng.uniform(1.0, 1.0 + 0.3 / radius, 1000)])
    points = obj.position + radius * scale[:, None] * directions
    exact = _exact_local(obj.shape, obj.params, obj.local(points))
    sampled = obj.signed_distance(points)
    err = np.abs(sampled - exact)
    bound = distance_error(sampled)
    worst = int(np.argmax(err - bound))
    assert np.all(err <= bound + 1e-12), (
        f"{spec}: error {err[worst]:.3g} m over the bound {bound[worst]:.3g} at distance {exact[worst]:.4f}"
    )
    assert err.max() <= R_COV + 1e-12
    # the sign comes from the membership test: exact wherever the point is not on the surface
    clear = np.abs(exact) > 1e-9
    assert np.all(np.sign(sampled[clear]) == np.sign(exact[clear]))


def test_restricted_face_samples_equal_the_full_grid() -> None:
    """Flat faces keep only the fine samples that can be nearest: the distances equal the full grid's."""
    rng = np.random.default_rng(3)
    obj = Solid.from_json(
        {"name": "t", "shape": "cuboid", "position": [0, 0.2, 0.7], "size": [0.4, 0.3, 0.04],
         "quaternion_xyzw": Rotation.from_euler("z", 0.3).as_quat()}
    )  # fmt: skip
    points = obj.position + rng.uniform(-0.4, 0.4, size=(800, 3))
    from scipy.spatial import cKDTree

    full, _ = cKDTree(obj.surface_samples()).query(points)
    full = np.where(obj.contains(points), -full, full)
    np.testing.assert_allclose(obj.signed_distance(points), full, atol=1e-12)


def test_vertical_line_meets_the_top_exactly() -> None:
    cup = Solid.from_json({"name": "cup", "shape": "cylinder", "position": [0.3, 0, 0.77], "radius": 0.04,
                           "height": 0.1})  # fmt: skip
    cone = Solid.from_json({"name": "cone", "shape": "cone", "position": [0, 0, 0.8], "radius": 0.05,
                            "height": 0.1})  # fmt: skip
    up = np.array([0.0, 0.0, 1.0])
    hit, t_in, t_out = cup.vertical_interval(np.array([[0.31, 0.0, 0.9], [0.3, 0.05, 0.9]]), up)
    assert hit.tolist() == [True, False]
    assert -t_out[0] == pytest.approx(0.9 - 0.82, abs=1e-6)
    assert -t_in[0] == pytest.approx(0.9 - 0.72, abs=1e-6)
    # on the cone's wall, half-way out, the top is half-way down: z = 0.8 + 0.05 - 0.05 = 0.80
    hit, _, t_out = cone.vertical_interval(np.array([[0.025, 0.0, 1.0]]), up)
    assert hit[0] and -t_out[0] == pytest.approx(1.0 - 0.80, abs=1e-6)


def test_a_line_grazing_a_cone_rim_is_judged() -> None:
    """A waypoint 0.1 mm inside the rim of a lamp's base: its chord (0.16 mm) is shorter than the march's
    step, so the march misses it; the grazing lines are judged instead (DS.1 seed 4051, ds1-000000)."""
    scene = {"objects": [{"name": "lamp", "shape": "cone", "position": [0.0, 0.0, 1.2], "radius": 0.08,
                          "height": 0.14}]}  # fmt: skip
    below = [{"type": "below", "direction": "down", "target": "lamp", "intensity": 1.0, "clearance": 0.03}]
    n = 21
    x = np.linspace(-0.3, 0.3, n)
    x[10] = 0.0799  # x = 0: over the apex; 0.0799: just inside the rim (waypoint 10)
    original = np.column_stack([x, np.full(n, 0.3), np.full(n, 1.0), np.full(n, 0.1)])
    for depth, ok in ((0.07, True), (0.015, False)):  # 7 cm / 1.5 cm below the base at z = 1.13
        path = original.copy()
        path[10, 1:3] = [0.0, 1.13 - depth]
        path[9, 1] = path[11, 1] = 0.15
        found = [f for f in check(scene, original, path, below) if f.constraint == 0]
        assert [f.passed for f in found] == [ok], found
        assert "grazing" in found[0].rule


# -- hand-made cases: every rule of the checker can fail ---------------------------------------------
SCENE: dict[str, Any] = {
    "objects": [
        {"name": "table", "shape": "cuboid", "position": [0.0, 0.0, 0.70], "size": [1.2, 0.8, 0.04]},
        {"name": "ball", "shape": "sphere", "position": [0.0, 0.0, 0.77], "radius": 0.05},
        {"name": "cup", "shape": "cylinder", "position": [0.3, 0.0, 0.77], "radius": 0.04, "height": 0.1},
        {"name": "cone", "shape": "cone", "position": [-0.3, 0.0, 0.78], "radius": 0.05, "height": 0.12,
         "quaternion_xyzw": [0.0, 0.0, 0.3826834, 0.9238795]},
        {"name": "shelf", "shape": "cuboid", "position": [0.3, 0.0, 1.25], "size": [0.3, 0.3, 0.02]},
        # 20 cm behind the path (y = 0.4 - 0.05 - 0.15): "within 5 cm of the vase" has an empty zone
        {"name": "vase", "shape": "sphere", "position": [0.0, 0.40, 0.90], "radius": 0.05},
    ]
}  # fmt: skip
N = 61
X = np.linspace(-0.5, 0.5, N)
# 15 cm beside the objects (y = 0.15), 13 cm above the ball's centre; speed ramps up then stays
PATH = np.column_stack([X, np.full(N, 0.15), np.full(N, 0.9), np.minimum(0.05 + X + 0.5, 0.2)])
BALL_X, CUP_X = 0.0, 0.3


def bump(at_x: float, offset: list[float], sigma: float = 0.08) -> np.ndarray:
    """The path displaced by ``offset`` (m) with a Gaussian profile around ``x = at_x``."""
    out = PATH.copy()
    out[:, :3] += np.exp(-0.5 * ((X - at_x) / sigma) ** 2)[:, None] * np.asarray(offset)
    out[0] = PATH[0]
    return out


def shift(offset: list[float], ramp: float = 0.1) -> np.ndarray:
    """The whole path displaced by ``offset`` (m), ramping in (cosine) over the first ``ramp`` metres of x."""
    t = np.clip((X - X[0]) / ramp, 0.0, 1.0)
    out = PATH.copy()
    out[:, :3] += (0.5 - 0.5 * np.cos(np.pi * t))[:, None] * np.asarray(offset)
    return out


def plateau(at_x: float, offset: list[float], half: float = 0.1, ramp: float = 0.1) -> np.ndarray:
    """The path displaced by ``offset`` (m) within ``half`` of ``x = at_x``, fading out over ``ramp``."""
    t = np.clip((np.abs(X - at_x) - half) / ramp, 0.0, 1.0)
    out = PATH.copy()
    out[:, :3] += (0.5 + 0.5 * np.cos(np.pi * t))[:, None] * np.asarray(offset)
    out[0] = PATH[0]
    return out


def dip(count: int, offset: list[float], rest: list[float]) -> np.ndarray:
    """Waypoints 1..count displaced by ``offset``, the rest of the path (not the start) by ``rest``."""
    out = PATH.copy()
    out[1 : count + 1, :3] += np.asarray(offset)
    out[count + 1 :, :3] += np.asarray(rest)
    return out


def speeds(scale: Any) -> np.ndarray:
    out = PATH.copy()
    out[:, 3] *= scale
    return out


def _failed_rules(modified: np.ndarray, constraints: list[dict[str, Any]]) -> set[str]:
    return {f.rule.split(":")[0] for f in failures(check(SCENE, PATH, modified, constraints))}


def _near(target: str, radius: float) -> np.ndarray:
    d = Solid.from_json(next(o for o in SCENE["objects"] if o["name"] == target)).signed_distance(PATH[:, :3])
    return d <= radius


# The distance and speed rules judge the waypoints nearest a target that stand for 20 cm of the original
# path, at least 3 (issue #20, per length). PATH is sampled every 1/60 m: ceil(0.2 m / spacing) = 12.
NEAREST = max(3, math.ceil(0.2 / (X[1] - X[0]) - 1e-9))


def _nearest(target: str) -> np.ndarray:
    """``(N,)`` the NEAREST waypoints of PATH nearest ``target`` (ties broken by the sampled distances)."""
    d = Solid.from_json(next(o for o in SCENE["objects"] if o["name"] == target)).signed_distance(PATH[:, :3])
    mask = np.zeros(N, dtype=bool)
    mask[np.argsort(d, kind="stable")[:NEAREST]] = True
    return mask


CLOSER = {"type": "distance", "direction": "closer", "target": "ball", "intensity": 1.0}
FARTHER = {"type": "distance", "direction": "farther", "target": "ball", "intensity": 1.0}
ABOVE_CUP = {"type": "above", "direction": "up", "target": "cup", "intensity": 1.0}
LEFT_CUP = {"type": "cartesian", "direction": "left", "target": "cup", "intensity": 1.0, "amount": 0.1}
UP_CUP = {**LEFT_CUP, "direction": "up"}  # across the path's course (x): a far move leaves the path
SLOWER = {"type": "speed", "direction": "slower", "intensity": 1.0}
BALL_80 = {"type": "speed", "direction": "slower", "target": "ball", "factor": 0.8, "intensity": 1.0}
FASTER_NEAR_VASE = {
    "type": "speed",
    "direction": "faster",
    "target": "vase",
    "within": 0.05,
    "intensity": 1.0,
}
DOWN_20 = {"type": "cartesian", "direction": "down", "intensity": 1.0, "amount": 0.2}

GOOD: list[tuple[str, np.ndarray, list[dict[str, Any]]]] = [
    ("closer", bump(BALL_X, [0, -0.06, -0.02]), [CLOSER]),
    ("farther", bump(BALL_X, [0, 0.05, 0.03]), [FARTHER]),
    ("min_distance", bump(BALL_X, [0, 0.07, 0.04], 0.12), [{**FARTHER, "min_distance": 0.2}]),
    # the bound holds at each of the nearest 20 cm of the path (x within 10 cm of the ball): they all come in
    ("max_distance", plateau(BALL_X, [0, -0.1, -0.08]), [{**CLOSER, "max_distance": 0.08}]),
    ("left", bump(0.0, [-0.04, 0, 0], 0.3), [{"type": "cartesian", "direction": "left", "intensity": 1.0}]),
    # issue #19: an amount moves the part it names (at least half of it by arc length), not one peak
    ("amount", shift([0, 0, 0.05]),
     [{"type": "cartesian", "direction": "up", "intensity": 1.0, "amount": 0.05}]),
    ("amount near the cup, local", plateau(CUP_X, [0, 0, 0.1]), [UP_CUP]),
    # the path runs along x: "left" slides its far waypoints along their own course, not off the path
    ("left near the cup, the far part slides along the path", shift([-0.1, 0, 0], 0.2), [LEFT_CUP]),
    ("amount beside a global change", shift([0, 0.03, 0]) + plateau(CUP_X, [0, 0, 0.1]) - PATH,
     [UP_CUP, {"type": "cartesian", "direction": "front", "intensity": 1.0}]),
    ("slower", speeds(0.7), [{"type": "speed", "direction": "slower", "intensity": 1.0}]),
    ("factor", speeds(0.5), [{"type": "speed", "direction": "slower", "intensity": 1.0, "factor": 0.5}]),
    ("within", speeds(np.where(_near("cup", 0.2), 1.4, 1.0)),
     [{"type": "speed", "direction": "faster", "target": "cup", "within": 0.15, "intensity": 1.0}]),
    # issue #19, specific beats general: the ball's 80 % holds there (its nearest 20 cm), the global change
    # elsewhere
    ("80 % near the ball + slower", speeds(np.where(_nearest("ball"), 0.8, 0.62)), [BALL_80, SLOWER]),
    ("80 % near the ball + 60 % elsewhere", speeds(np.where(_nearest("ball"), 0.8, 0.6)),
     [BALL_80, {**SLOWER, "factor": 0.6}]),
    ("above", bump(CUP_X, [0, -0.15, 0], 0.06), [ABOVE_CUP]),
    ("below", bump(CUP_X, [0, -0.15, 0.15], 0.06),
     [{"type": "below", "target": "shelf", "intensity": 1.0, "clearance": 0.1}]),
]  # fmt: skip

# (case, trajectory, constraints, the rule that must fail)
BAD: list[tuple[str, np.ndarray, list[dict[str, Any]], str]] = [
    ("closer, unchanged", PATH.copy(), [CLOSER], "distance closer"),
    ("closer, only 5 mm", bump(BALL_X, [0, -0.005, 0]), [CLOSER], "distance closer"),
    ("farther, moved closer", bump(BALL_X, [0, -0.05, -0.03]), [FARTHER], "distance farther"),
    ("min_distance broken", bump(BALL_X, [0, -0.05, -0.03]), [{**CLOSER, "min_distance": 0.1}],
     "min_distance"),
    ("max_distance broken", bump(BALL_X, [0, -0.03, 0]), [{**CLOSER, "max_distance": 0.05}], "max_distance"),
    ("left, went right", bump(0.0, [0.04, 0, 0], 0.3),
     [{"type": "cartesian", "direction": "left", "intensity": 1.0}], "cartesian left"),
    ("left near the cone, moved elsewhere", bump(0.4, [-0.05, 0, 0], 0.04),
     [{"type": "cartesian", "direction": "left", "target": "cone", "intensity": 1.0}], "cartesian left"),
    ("amount 5 cm, moved 10 cm", bump(0.0, [0, 0, 0.10], 0.3),
     [{"type": "cartesian", "direction": "up", "intensity": 1.0, "amount": 0.05}], "amount"),
    ("slower, unchanged", PATH.copy(), [{"type": "speed", "direction": "slower", "intensity": 1.0}],
     "speed slower"),
    ("faster near the cup, slowed", speeds(np.where(_near("cup", 0.2), 0.7, 1.0)),
     [{"type": "speed", "direction": "faster", "target": "cup", "intensity": 1.0}], "speed faster"),
    ("factor 0.5, got 0.75", speeds(0.75),
     [{"type": "speed", "direction": "slower", "intensity": 1.0, "factor": 0.5}], "factor"),
    ("within, sped up everywhere", speeds(1.4),
     [{"type": "speed", "direction": "faster", "target": "cup", "within": 0.15, "intensity": 1.0}], "within"),
    ("speed-only, positions moved", bump(0.0, [0, 0, 0.03], 0.2) * [1, 1, 1, 0.7],
     [{"type": "speed", "direction": "slower", "intensity": 1.0}], "speed-only command"),
    ("geometric-only, speeds changed", bump(CUP_X, [0, -0.15, 0], 0.06) * [1, 1, 1, 0.8], [ABOVE_CUP],
     "geometric-only command"),
    ("above, passes beside", PATH.copy(), [ABOVE_CUP], "above"),
    ("above, 1 cm over the top", bump(CUP_X, [0, -0.15, -0.07], 0.06), [ABOVE_CUP], "above"),
    ("above with clearance, 4 cm short", bump(CUP_X, [0, -0.15, 0], 0.06),
     [{**ABOVE_CUP, "clearance": 0.12}], "above"),
    ("below, passes over the shelf", bump(CUP_X, [0, -0.15, 0.45], 0.06),
     [{"type": "below", "target": "shelf", "intensity": 1.0}], "below"),
    ("through the ball", bump(BALL_X, [0, -0.15, -0.13], 0.06), [CLOSER], "no penetration of 'ball'"),
    ("5 mm from the ball", bump(BALL_X, [0, -0.15 + 0.055, -0.13], 0.03), [CLOSER], "clearance to 'ball'"),
    ("first waypoint moved", PATH + np.array([0, 0.02, 0, 0]), [FARTHER], "first waypoint unchanged"),
    # issue #19: "shift the path 20 cm down" answered by 6 waypoints dipping 20 cm, the rest 3 mm (the
    # mean, 2.3 cm, passes: the share moved does not); the dip also goes into the table, not the point here
    ("20 cm down, a dip of 6 waypoints", dip(6, [0, 0, -0.2], [0, 0, -0.003]), [DOWN_20], "amount"),
    ("20 cm down, a dip of 6 waypoints (direction)", dip(6, [0, 0, -0.2], [0, 0, -0.003]),
     [{**DOWN_20, "amount": None}], "cartesian down"),
    ("20 cm down, the rest overshoots", shift([0, 0, -0.2]) + dip(4, [0, 0, -0.1], [0, 0, 0]) - PATH,
     [DOWN_20], "amount"),
    # "10 cm to the left near the mug" answered by shifting the whole path (here: up, across its course)
    ("10 cm up near the cup, whole path", shift([0, 0, 0.1]), [UP_CUP], "local"),
    ("up near the cup (no amount), whole path", shift([0, 0, 0.05]), [{**UP_CUP, "amount": None}], "local"),
    # a spike: one waypoint thrown 13 cm towards the ball and back; its tip turns 165 degrees (the 5
    # nearest of old came 2.5 cm closer on the mean and passed "closer"; the nearest 20 cm come 1 cm)
    ("a spike towards the ball", PATH + np.where(np.arange(N)[:, None] == 30, [0, -0.1, -0.08, 0], 0.0),
     [CLOSER], "sharp turns"),
    # "go faster within 5 cm of the vase" where the path stays 20 cm away: no zone, never a success
    ("faster within 5 cm of a vase 20 cm away", speeds(np.where(_near("vase", 0.3), 1.5, 1.0)),
     [FASTER_NEAR_VASE], "speed faster"),
    ("factor within 5 cm of a vase 20 cm away", speeds(np.where(_near("vase", 0.3), 1.5, 1.0)),
     [{**FASTER_NEAR_VASE, "factor": 1.5}], "factor"),
    # "80 % of the speed when passing the ball" with "move more slowly": 0.62x at the ball
    ("80 % near the ball + slower, 0.62x there", speeds(0.62), [BALL_80, SLOWER], "factor"),
    ("80 % near the ball + slower, global not slowed", speeds(np.where(_nearest("ball"), 0.8, 1.0)),
     [BALL_80, SLOWER], "speed slower"),
]  # fmt: skip


@pytest.mark.parametrize(("case", "modified", "constraints"), GOOD, ids=[g[0] for g in GOOD])
def test_checker_accepts_a_correct_reshaping(case: str, modified: np.ndarray, constraints: list) -> None:
    bad = failures(check(SCENE, PATH, modified, constraints))
    assert not bad, f"{case}: " + "; ".join(map(str, bad))


@pytest.mark.parametrize(
    ("case", "modified", "constraints", "rule"), BAD, ids=[b[0] for b in BAD]
)  # fmt: skip
def test_checker_rejects_a_broken_rule(case: str, modified: np.ndarray, constraints: list, rule: str) -> None:
    failed = _failed_rules(modified, constraints)
    assert rule in failed, f"{case}: expected {rule!r} to fail, failed: {sorted(failed)}"


def test_segment_between_waypoints_is_checked() -> None:
    """Two waypoints either side of a thin wall: no waypoint is near it, the segment goes through."""
    scene = {
        "objects": [{"name": "wall", "shape": "cuboid", "position": [0.0, 0.0, 1.0], "size": [0.004, 0.4, 1]}]
    }
    original = np.array([[-0.3, 0.3, 1.0, 0.1], [-0.2, 0.3, 1.0, 0.1], [0.2, 0.3, 1.0, 0.1]])
    through = np.array([[-0.3, 0.3, 1.0, 0.1], [-0.2, 0.0, 1.0, 0.1], [0.2, 0.0, 1.0, 0.1]])
    rules = {f.rule for f in failures(check(scene, original, through, []))}
    assert "no penetration of 'wall'" in rules
    assert math.isclose(
        min(f.measured for f in check(scene, original, through, []) if f.rule.startswith("clearance")),
        -0.002,
        abs_tol=2 * R_COV,
    )


def test_checker_is_independent_of_gelato() -> None:
    """The checker's module imports no part of gelato (observer, checks, footprint, geometry kernels)."""
    source = (Path(__file__).parent / "independent.py").read_text(encoding="utf-8")
    assert "import gelato" not in source and "from gelato" not in source


WHOLE_PATH_SCENE: dict[str, Any] = {
    "objects": [
        {"name": "table", "shape": "cuboid", "position": [0.0, 0.2, 0.7], "size": [1.4, 0.8, 0.04]},
        {"name": "mug", "shape": "cylinder", "position": [0.3, 0.3, 0.77], "radius": 0.04, "height": 0.1},
    ]
}


@pytest.mark.parametrize(
    "constraints",
    [
        [{"type": "endpoint", "end": "goal", "direction": "left", "amount": 0.1}],
        [{"type": "endpoint", "end": "start", "direction": "up", "amount": 0.08}],
        [{"type": "endpoint", "end": "goal", "target": "mug", "relation": "next_to"}],
        [{"type": "profile", "kind": "constant", "speed": 0.15}],
        [{"type": "profile", "kind": "decelerate", "stop": True}],
        [{"type": "profile", "kind": "start_slow"}, {"type": "cartesian", "direction": "up"}],
        [
            {"type": "profile", "kind": "accelerate"},
            {"type": "endpoint", "end": "goal", "direction": "front"},
        ],
    ],
)
def test_whole_path_edits_are_confirmed_independently(constraints: list[dict[str, Any]]) -> None:
    n = 50
    s = np.linspace(0.0, 1.0, n)
    original = np.column_stack([-0.5 + s, np.zeros(n), np.full(n, 0.95), 0.05 + 0.2 * np.sin(np.pi * s)])
    scene = gelato.scene.scene_from_dict(WHOLE_PATH_SCENE)
    result = gelato.reshape(original, scene, constraints, concurrent=False)
    assert result.success, result.failures()
    found = check(WHOLE_PATH_SCENE, original, result.trajectory, constraints)
    assert not failures(found), "\n".join(str(f) for f in failures(found))
    # and the checker can fail: the input path does not do what was asked
    assert failures(check(WHOLE_PATH_SCENE, original, original, constraints))
