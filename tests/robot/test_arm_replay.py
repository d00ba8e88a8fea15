"""The independent whole-arm oracle (benchmarks/_arm_replay.py) and the tabletop scenes (_tabletop.py).

The oracle must model the same arm as gelato (forward kinematics against gelato's Panda), read distances
the way the contract defines its shapes, and catch contacts between waypoints; the scenes must be seeded
and keep the TCP 2 cm from every object.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pybullet")

from gelato.geometry import Pose
from gelato.robot import load_robot
from gelato.sample import sample_from_dict
from gelato.scene import scene_from_dict
from tests.benchmark_modules import load_benchmark

arm_replay = load_benchmark("_arm_replay")
tabletop = load_benchmark("_tabletop")

HOME = np.array([0.0, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4])


def _random_q(rng: np.random.Generator, n: int) -> np.ndarray:
    return rng.uniform(arm_replay.Q_LOWER, arm_replay.Q_UPPER, size=(n, 7))


@pytest.mark.parametrize("model", ["pybullet_data", "example-robot-data"])
def test_pybullet_fk_agrees_with_gelato_panda(model: str) -> None:
    rng = np.random.default_rng(3)
    quat = rng.normal(size=4)
    quat /= np.linalg.norm(quat)
    base = [0.2, -0.3, 0.75]
    robot = load_robot("panda", Pose(position=base, quaternion_xyzw=quat))
    q = _random_q(rng, 40)
    p_gelato, r_gelato = robot.fk(q)
    with arm_replay.PandaReplayer([], base, quat.tolist(), model=model) as arm:
        for qi, pg, rg in zip(q, p_gelato, r_gelato, strict=True):
            p, r = arm.tcp_pose(qi)
            assert np.linalg.norm(p - pg) < 1e-3
            assert np.abs(r - rg).max() < 1e-4
            hand = arm.link_frames(qi)["panda_hand"]  # the TCP is 0.1034 m along the hand's z
            assert np.linalg.norm(hand[0] + 0.1034 * hand[1][:, 2] - pg) < 1e-3
        assert np.linalg.norm(arm.link_frames(q[0])["panda_link0"][0] - base) < 1e-6


def test_links_are_the_arm_the_hand_and_both_fingers() -> None:
    for model in ("pybullet_data", "example-robot-data"):
        with arm_replay.PandaReplayer([], model=model) as arm:
            assert arm.links == (
                *(f"panda_link{i}" for i in range(8)),
                "panda_hand",
                "panda_leftfinger",
                "panda_rightfinger",
            )


def _at_hand(q: np.ndarray, offset_hand: list[float]) -> list[float]:
    with arm_replay.PandaReplayer([]) as arm:
        pos, rot = arm.link_frames(q)["panda_hand"]
    return (pos + rot @ np.asarray(offset_hand)).tolist()


def test_a_box_through_the_hand_is_inside_and_a_far_box_is_clear() -> None:
    centre = _at_hand(HOME, [0.0, 0.0, 0.03])
    inside = {"name": "box", "shape": "cuboid", "position": centre, "size": [0.05, 0.05, 0.05]}
    r = arm_replay.replay([inside], [0, 0, 0], [0, 0, 0, 1], HOME[None])
    assert r.pairs[("panda_hand", "box")].min_distance_m < -0.01
    assert not r.clear and r.min_pair[1] == "box"
    assert r.contacts()[0]["waypoints"] == [0]
    tip = _at_hand(HOME, [0.0, 0.0, 0.1034])  # the TCP, between the open fingers' tips
    finger_box = {"name": "box", "shape": "cuboid", "position": tip, "size": [0.02, 0.2, 0.02]}
    r = arm_replay.replay([finger_box], [0, 0, 0], [0, 0, 0, 1], HOME[None])
    assert r.pairs[("panda_leftfinger", "box")].min_distance_m < 0
    assert r.pairs[("panda_rightfinger", "box")].min_distance_m < 0
    far = {"name": "far", "shape": "cuboid", "position": [2.0, 2.0, 0.0], "size": [0.1, 0.1, 0.1]}
    r = arm_replay.replay([far], [0, 0, 0], [0, 0, 0, 1], _random_q(np.random.default_rng(0), 5))
    assert r.clear and r.min_distance_m > 0.3 and not r.contacts()


# link0's flat underside is the plane z = 0 of the base frame: each shape's top a known distance below it
@pytest.mark.parametrize(
    ("obj", "expected"),
    [
        ({"shape": "plane", "position": [0, 0, -0.05]}, 0.05),
        ({"shape": "plane", "position": [0, 0, 0.01]}, -0.01),
        ({"shape": "plane", "position": [0, 0, -0.04], "size": [0.1, 0.1]}, 0.04),
        ({"shape": "plane", "position": [0, 0, 0.05], "size": [0.1, 0.1]}, 0.0),  # no inside
        ({"shape": "sphere", "position": [0, 0, -0.1], "radius": 0.05}, 0.05),
        ({"shape": "cuboid", "position": [0, 0, -0.1], "size": [0.1, 0.1, 0.1]}, 0.05),
        ({"shape": "cylinder", "position": [0, 0, -0.1], "radius": 0.05, "height": 0.1}, 0.05),
        ({"shape": "cone", "position": [0, 0, -0.1], "radius": 0.05, "height": 0.1}, 0.05),
        (
            {
                "shape": "cone",
                "position": [0, 0, -0.1],
                "radius": 0.05,
                "height": 0.1,
                "quaternion_xyzw": [1, 0, 0, 0],
            },
            0.05,
        ),
        ({"shape": "capsule", "position": [0, 0, -0.2], "radius": 0.03, "height": 0.2}, 0.07),
        (
            {
                "shape": "capsule",
                "position": [0, 0, -0.1],
                "radius": 0.03,
                "height": 0.2,
                "quaternion_xyzw": [0.70710678, 0, 0, 0.70710678],
            },
            0.07,
        ),
    ],
)
def test_the_contract_shapes_at_known_distances(obj: dict, expected: float) -> None:
    r = arm_replay.replay([{"name": "o", **obj}], [0, 0, 0], [0, 0, 0, 1], HOME[None])
    assert r.pairs[("panda_link0", "o")].min_distance_m == pytest.approx(expected, abs=2e-4)


def test_contacts_between_waypoints_are_caught() -> None:
    # joint 1 swings the arm from -0.6 to +0.6 rad; a bottle stands where the hand passes at 0
    q = np.array([HOME, HOME])
    q[0, 0], q[1, 0] = -0.6, 0.6
    centre = _at_hand(HOME, [0.0, 0.0, 0.05])
    bottle = {"name": "bottle", "shape": "cylinder", "position": centre, "radius": 0.03, "height": 0.25}
    only_waypoints = arm_replay.replay([bottle], [0, 0, 0], [0, 0, 0, 1], q, substeps=1)
    assert only_waypoints.clear and only_waypoints.n_configs == 2
    r = arm_replay.replay([bottle], [0, 0, 0], [0, 0, 0, 1], q, max_step_rad=0.01)
    assert r.n_configs == 121  # 1.2 rad in steps of at most 0.01 rad, and the last waypoint
    assert np.abs(np.diff(r.t)).max() == pytest.approx(1 / 120)
    hand = r.pairs[("panda_hand", "bottle")]
    assert hand.min_distance_m < 0 and hand.at_t == pytest.approx(0.5, abs=0.05)
    assert hand.segments == (0,) and set(hand.waypoints) <= {0, 1}
    verdict = r.compare({"collision_free": True, "min_link_clearance_m": 0.05, "contacts": []})
    assert not verdict["agree"] and ("panda_hand", "bottle") in {m[:2] for m in verdict["missed"]}
    assert r.compare(
        {"collision_free": False, "min_link_clearance_m": r.min_distance_m, "contacts": r.contacts()}
    )["agree"]


def test_tabletop_scenes_are_seeded() -> None:
    a = tabletop.tabletop_scenes(n=6, seed=4)
    assert a == tabletop.tabletop_scenes(n=6, seed=4)
    assert a != tabletop.tabletop_scenes(n=6, seed=5)
    assert [s["kind"] for s in a] == ["low", "high"] * 3
    assert tabletop.low_only(a) == a[0::2] and tabletop.high_only(a) == a[1::2]


def test_tabletop_paths_keep_the_tcp_clear_and_in_reach() -> None:
    scenes = tabletop.tabletop_scenes(n=40, seed=0)
    assert len(tabletop.low_only(scenes)) == len(tabletop.high_only(scenes)) == 20
    templates = {t.split("{")[0] for t in tabletop.INSTRUCTIONS}
    for s in scenes:
        sample = sample_from_dict(s)
        assert sample.robot is not None and sample.robot["model"] == "panda"
        names = [o.name for o in sample.scene.objects]
        assert names[0] == "table" and 3 <= len(names) - 1 <= 6
        path = np.asarray(s["trajectory"])
        assert 30 <= len(path) <= 60
        sd = scene_from_dict(s).signed_distances(path[:, :3])
        assert sd.min() >= tabletop.TCP_CLEARANCE_M, s["id"]
        reach = np.linalg.norm(path[:, :2], axis=1)
        assert reach.min() >= 0.299 and reach.max() <= 0.751
        low, high = (0.04, 0.12) if s["kind"] == "low" else (0.25, 0.40)
        assert low <= path[:, 2].min() and path[:, 2].max() <= high
        if s["kind"] == "high":
            tops = [o["position"][2] + tabletop._half_height(o) for o in s["objects"][1:]]
            assert path[:, 2].min() >= max(tops) + 0.05
        assert any(s["instruction"].startswith(t) for t in templates)
        if s["target"] is not None:
            assert s["target"] in names and s["target"] in s["instruction"]
    # the low paths pass close to objects: a 0.2 m hand has to mind them
    low_min = [
        scene_from_dict(s).signed_distances(np.asarray(s["trajectory"])[:, :3])[:, 1:].min()
        for s in scenes[::2]
    ]
    assert np.median(low_min) < 0.08
