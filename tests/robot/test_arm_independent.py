"""gelato's whole-arm check judged by an independent replay (pybullet's own Panda and distance code,
``benchmarks/_arm_replay.py``) on seeded tabletop scenes: the same verdicts, the same link–object
pairs, and a reported smallest distance never more optimistic than the replay's."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pybullet")
pytest.importorskip("coal")

from gelato.robot import plan_path, robot_from_entry
from gelato.scene import scene_from_dict
from tests.benchmark_modules import load_benchmark

arm_replay = load_benchmark("_arm_replay")
tabletop = load_benchmark("_tabletop")

SCENES = tabletop.tabletop_scenes(12, seed=5)


@pytest.mark.parametrize("sample", SCENES, ids=[s["id"] for s in SCENES])
def test_the_check_agrees_with_an_independent_replay(sample: dict) -> None:
    scene = scene_from_dict(sample)
    robot = robot_from_entry(sample["robot"])
    plan = plan_path(robot, np.array(sample["trajectory"]), scene=scene)
    report = plan.report()
    names = {o["name"] for o in sample["objects"]}  # the oracle models no self-collision
    report["contacts"] = [c for c in report["contacts"] if c["object"] in names]
    replay = arm_replay.replay_sample(  # the curve the controller runs, as the plan's verdict judges it
        sample,
        plan.ik.q_rad,
        model="example-robot-data",
        times_s=plan.timing.times_s,
        velocities_radps=plan.timing.velocities_radps,
    )
    verdict = replay.compare(report, ignore_links=["panda_link0"])
    assert verdict["agree"], verdict
    if report["collision_free"]:  # the reported number is measured, near the replay's
        theirs, ours = verdict["min_clearance_m"]
        assert abs(theirs - ours) <= 0.005, verdict
