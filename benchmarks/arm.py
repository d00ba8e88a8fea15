"""Whole-arm collision checking for the Panda: do gelato's claimed successes leave the arm clear of the scene?

On seeded tabletop scenes (``_tabletop.tabletop_scenes``: a Panda at a table's edge, bottles, cups, boxes;
every other path ``low`` among the objects, the rest ``high`` above them), each request
(``sample["instruction"]`` on ``sample["trajectory"]``) is reshaped in three configurations:

* ``TCP only``: ``gelato.reshape(..., robot=None)`` (what users got before the arm check), the result
  planned without the scene (``plan_path(robot, path)``);
* ``check only``: the robot's checks in the observer with the collision-aware IK off
  (``RobotChecks(robot, None, ik_config=IKConfig(avoid_passes=0), scene=scene)``) and no certified rows
  (the checks are wrapped in a callable without ``linear_rows``, so the certified stage does not steer),
  passed as ``ObserverConfig(extra_checks=(checks,))`` with ``robot=None``; the result planned as the
  check planned it (``plan_path(..., scene=scene, ik_config=IKConfig(avoid_passes=0))``);
* ``full``: ``gelato.reshape(..., robot=sample["robot"])``; the result planned with
  ``plan_path(robot, path, scene=scene)`` (collision-aware IK).

Each plan's joint path ``plan.ik.q_rad`` is replayed independently in pybullet (``_arm_replay``, the
oracle: its own meshes and distance code; ``panda_link0``, the fixed base, left out as its ``compare``
suggests) and judged clear or not. Reported per configuration, low and high separately: claimed
successes, the share of them whose arm the replay finds clear (goal 100 %), the share of all requests
that end clear and successful, and the median wall time per request. Every claimed success the replay
finds colliding is listed (scene, link, object, distance), as is every disagreement between the
checker's report and the replay on the full configuration's plans.

Then the cost: ``ArmCollision.check`` alone (the verdict; and with its reported number refined) on a
plain IK of a tabletop high path resampled to N = 50 and N = 1,000 waypoints (goal <= 5 ms and <= 50 ms),
against the plain IK (``solve_path`` without a scene, the baseline, same run); and ``reshape(robot=...)``
against the plain reshape of the same requests (the ``TCP only`` configuration's time, same run): the
median over the scenes of the per-scene ratio (goal <= 3x).

Run: python benchmarks/arm.py [--scenes 40] [--seed 0] [--quick] [--repeats 7]
"""

from __future__ import annotations

import argparse
import time
import warnings
from dataclasses import dataclass, field
from typing import Any

import _arm_replay
import numpy as np
from _tabletop import tabletop_scenes
from _timing import median_time

import gelato
from gelato.agents import ObserverConfig
from gelato.robot import IKConfig, plan_path, robot_from_entry, solve_path
from gelato.robot.checks import RobotChecks
from gelato.robot.collision import ArmCollision
from gelato.scene import scene_from_dict

CONFIGS = ("TCP only", "check only", "full")
IGNORE_LINKS = ["panda_link0"]


class _CheckOnly:
    """The robot's sanity checks without ``linear_rows``: the observer judges the arm, the certified stage
    gets no rows to steer it."""

    def __init__(self, checks: RobotChecks) -> None:
        self.checks = checks

    def __call__(self, original: Any, modified: Any) -> list[dict[str, Any]]:
        return self.checks(original, modified)


@dataclass
class Outcome:
    scene_id: str
    kind: str
    config: str
    success: bool
    clear: bool
    seconds: float
    replay_min_m: float
    below: list[tuple[str, str, float, tuple[int, ...]]] = field(default_factory=list)
    checker: dict[str, Any] | None = None
    comparison: dict[str, Any] | None = None
    replay_nearest: tuple[str, str, float] | None = None
    checker_nearest: tuple[str, str, float] | None = None
    exact_model: dict[str, Any] | None = None


def _checker_nearest(arm: Any) -> tuple[str, str, float] | None:
    """The checker's closest measured link-object pair (its ``measured_clearance_m``'s minimum)."""
    m = np.asarray(arm.measured_clearance_m)
    if not m.size or not np.isfinite(m).any():
        return None
    i, j = np.unravel_index(np.argmin(np.where(np.isfinite(m), m, np.inf)), m.shape)
    return arm.links[i], arm.objects[j], float(m[i, j])


def _reshape(config: str, sample: dict[str, Any], scene: Any, robot: Any) -> tuple[Any, float]:
    traj = np.array(sample["trajectory"], dtype=float)
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if config == "TCP only":
            result = gelato.reshape(traj, scene, sample["instruction"])
        elif config == "check only":
            checks = RobotChecks(robot, None, ik_config=IKConfig(avoid_passes=0), scene=scene)
            observer = ObserverConfig(extra_checks=(_CheckOnly(checks),))
            result = gelato.reshape(traj, scene, sample["instruction"], observer=observer)
        else:
            result = gelato.reshape(traj, scene, sample["instruction"], robot=sample["robot"])
    return result, time.perf_counter() - t0


def _plan(config: str, robot: Any, path: Any, scene: Any) -> Any:
    if config == "TCP only":
        return plan_path(robot, path)
    if config == "check only":
        return plan_path(robot, path, scene=scene, ik_config=IKConfig(avoid_passes=0))
    return plan_path(robot, path, scene=scene)


def run_requests(scenes: list[dict[str, Any]]) -> list[Outcome]:
    outcomes: list[Outcome] = []
    # warm up (compilation, caches) on the cheapest request, untimed
    warm = next((s for s in scenes if s["kind"] == "high"), scenes[0])
    warm_scene, warm_robot = scene_from_dict(warm), robot_from_entry(warm["robot"])
    for config in CONFIGS:
        _reshape(config, warm, warm_scene, warm_robot)
    for k, sample in enumerate(scenes):
        scene = scene_from_dict(sample)
        robot = robot_from_entry(sample["robot"])
        entry = sample["robot"]
        with _arm_replay.PandaReplayer(
            sample["objects"], entry["base_position"], entry["base_quaternion_xyzw"]
        ) as arm:
            line = []
            for config in CONFIGS:
                result, seconds = _reshape(config, sample, scene, robot)
                plan = _plan(config, robot, result.trajectory, scene)
                curve = {"times_s": plan.timing.times_s, "velocities_radps": plan.timing.velocities_radps}
                rep = arm.replay(plan.ik.q_rad, **curve)  # the motion a controller runs through JOINTS.json
                report = plan.report() if plan.collision is not None else {}
                cmp = rep.compare(report, ignore_links=IGNORE_LINKS)
                clear = bool(cmp["collision_free"][1])
                below = [
                    (pr.link, pr.object, pr.min_distance_m, pr.waypoints)
                    for pr in rep.below(rep.margin_m - rep.tolerance_m)
                    if pr.link not in IGNORE_LINKS
                ]
                pairs = [pr for pr in rep.pairs.values() if pr.link not in IGNORE_LINKS]
                near = min(pairs, key=lambda pr: pr.min_distance_m, default=None)
                exact_model = None
                if (result.success and not clear) or (plan.collision is not None and not cmp["agree"]):
                    # the fingers' meshes differ between the models: judge again on gelato's URDF
                    again = _arm_replay.replay_sample(
                        sample, plan.ik.q_rad, model="example-robot-data", **curve
                    )
                    exact_model = again.compare(report, ignore_links=IGNORE_LINKS)
                outcomes.append(
                    Outcome(
                        sample["id"],
                        sample["kind"],
                        config,
                        bool(result.success),
                        clear,
                        seconds,
                        float(cmp["min_clearance_m"][1]),
                        below,
                        report or None,
                        cmp if plan.collision is not None else None,
                        (near.link, near.object, near.min_distance_m) if near is not None else None,
                        _checker_nearest(plan.collision) if plan.collision is not None else None,
                        exact_model,
                    )
                )
                verdict = f"{'ok' if result.success else 'fail'}/{'clear' if clear else 'HIT'}"
                line.append(f"{config}: {verdict} {seconds:.1f}s")
        print(f"[{k + 1}/{len(scenes)}] {sample['id']}: " + "; ".join(line), flush=True)
    return outcomes


def _pct(values: list[bool]) -> str:
    return f"{np.mean(values) * 100:.0f} %" if values else "n/a"


def requests_table(outcomes: list[Outcome]) -> None:
    print(
        "\n| configuration | paths | requests | claimed successes | claimed successes clear by replay "
        "| clear and successful | median s per request |"
    )
    print("|---|---|---:|---:|---:|---:|---:|")
    for config in CONFIGS:
        for kind in ("low", "high", "all"):
            rows = [o for o in outcomes if o.config == config and (kind == "all" or o.kind == kind)]
            if not rows:
                continue
            claimed = [o for o in rows if o.success]
            clear_claimed = [o.clear for o in claimed]
            both = [o.success and o.clear for o in rows]
            print(
                f"| {config} | {kind} | {len(rows)} | {len(claimed)} ({_pct([o.success for o in rows])}) "
                f"| {sum(clear_claimed)} ({_pct(clear_claimed)}) | {sum(both)} ({_pct(both)}) "
                f"| {np.median([o.seconds for o in rows]):.2f} |"
            )
    full = [o for o in outcomes if o.config == "full" and o.success]
    share = np.mean([o.clear for o in full]) if full else float("nan")
    print(
        f"goal: every claimed success of the full configuration clear by the replay -> "
        f"{'met' if full and share == 1.0 else 'MISSED'} ({share * 100:.0f} %)"
    )

    bad = [o for o in outcomes if o.success and not o.clear]
    if bad:
        print(
            "\nclaimed successes whose arm the replay finds colliding "
            "(link, object, replay distance mm, waypoints):"
        )
        for o in bad:
            pairs = "; ".join(
                f"{link} / {obj} {d * 1e3:.1f} mm at {list(w)[:6]}" for link, obj, d, w in o.below[:4]
            )
            checker = (
                f" — checker: collision_free={o.checker.get('collision_free')}, "
                f"min {o.checker.get('min_link_clearance_m', float('nan')) * 1e3:.1f} mm"
                if o.checker
                else ""
            )
            print(f"- {o.scene_id} [{o.config}]: {pairs}{checker}{_exact(o)}")
    disagreements = [o for o in outcomes if o.comparison is not None and not o.comparison["agree"]]
    print(
        f"\nchecker report vs replay on the checked plans: {len(disagreements)} disagreements out of "
        f"{sum(o.comparison is not None for o in outcomes)}"
    )
    for o in disagreements:
        c = o.comparison
        theirs, ours = c["min_clearance_m"]
        print(
            f"- {o.scene_id} [{o.config}]: collision_free (checker, replay) = {c['collision_free']}, "
            f"min clearance mm = ({(theirs or float('nan')) * 1e3:.1f}, {ours * 1e3:.1f}), "
            f"overclaim {c['overclaim_m'] * 1e3:.1f} mm, "
            f"missed {[(a, b, round(d * 1e3, 1)) for a, b, d in c['missed']]}, "
            f"spurious {[(a, b, round(d * 1e3, 1)) for a, b, d in c['spurious']]}; "
            f"replay's nearest {_pair(o.replay_nearest)}, checker's nearest {_pair(o.checker_nearest)}"
            f"{_exact(o)}"
        )


def _exact(o: Outcome) -> str:
    """The replay on example-robot-data's meshes (gelato's own URDF), where the default one disagreed."""
    if o.exact_model is None:
        return ""
    e = o.exact_model
    return (
        f" | replayed on example-robot-data's meshes: clear={e['collision_free'][1]}, "
        f"min {e['min_clearance_m'][1] * 1e3:.1f} mm, agree={e['agree']}"
    )


def _pair(p: tuple[str, str, float] | None) -> str:
    return "none" if p is None else f"{p[0]} / {p[1]} {p[2] * 1e3:.1f} mm"


def reshape_ratio(outcomes: list[Outcome]) -> None:
    by: dict[tuple[str, str], float] = {(o.scene_id, o.config): o.seconds for o in outcomes}
    ids = sorted({o.scene_id for o in outcomes})
    kinds = {o.scene_id: o.kind for o in outcomes}
    print(
        "\n| paths | plain reshape median s (baseline) | reshape with robot median s | median ratio "
        "| max ratio |"
    )
    print("|---|---:|---:|---:|---:|")
    overall = None
    for kind in ("low", "high", "all"):
        sel = [i for i in ids if kind == "all" or kinds[i] == kind]
        if not sel:
            continue
        plain = np.array([by[(i, "TCP only")] for i in sel])
        robot = np.array([by[(i, "full")] for i in sel])
        ratio = robot / np.maximum(plain, 1e-9)
        print(
            f"| {kind} | {np.median(plain):.3f} | {np.median(robot):.3f} | {np.median(ratio):.1f}x "
            f"| {ratio.max():.0f}x |"
        )
        if kind == "all":
            overall = float(np.median(ratio))
    if overall is not None:
        print(f"goal: reshape with robot <= 3x the plain reshape -> {'met' if overall <= 3.0 else 'MISSED'}")


def _resample(path: np.ndarray, n: int) -> np.ndarray:
    seg = np.linalg.norm(np.diff(path[:, :3], axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(seg)])
    u = np.linspace(0.0, arc[-1], n)
    return np.column_stack([np.interp(u, arc, path[:, j]) for j in range(path.shape[1])])


def cost_table(scenes: list[dict[str, Any]], repeats: int) -> None:
    sample = next(s for s in scenes if s["kind"] == "high")
    scene = scene_from_dict(sample)
    robot = robot_from_entry(sample["robot"])
    collision = ArmCollision(robot, scene)
    print(f"\ncost on {sample['id']}'s path resampled ({len(scene)} objects), median of {repeats}:")
    print("| N | step | median ms | ratio to IK alone | goal |")
    print("|---:|---|---:|---:|---|")
    for n, goal in ((50, 5.0), (1000, 50.0)):
        w = _resample(np.array(sample["trajectory"], dtype=float), n)
        q = solve_path(robot, w[:, :3]).q_rad
        t_ik = median_time(lambda w=w: solve_path(robot, w[:, :3]), repeats)
        t_check = median_time(lambda q=q: collision.check(q), repeats)
        t_report = median_time(lambda q=q: collision.check(q).report(), repeats)
        t_aware = median_time(lambda w=w: solve_path(robot, w[:, :3], collision=collision), repeats)
        ms = t_check * 1e3
        print(f"| {n} | path IK alone (baseline) | {t_ik * 1e3:.1f} | 1.0x | |")
        print(
            f"| {n} | ArmCollision.check | {ms:.2f} | {t_check / t_ik:.2f}x "
            f"| <= {goal:.0f} ms -> {'met' if ms <= goal else 'MISSED'} |"
        )
        print(
            f"| {n} | ... with the reported smallest distance refined (JOINTS.json) | "
            f"{t_report * 1e3:.2f} | {t_report / t_ik:.2f}x | |"
        )
        print(f"| {n} | collision-aware path IK | {t_aware * 1e3:.1f} | {t_aware / t_ik:.2f}x | |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", type=int, default=40)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--quick", action="store_true", help="10 scenes")
    parser.add_argument("--repeats", type=int, default=7, help="repeats of the cost timings")
    args = parser.parse_args()
    n = 10 if args.quick else args.scenes
    t0 = time.perf_counter()
    scenes = tabletop_scenes(n=n, seed=args.seed)
    print(f"{n} tabletop scenes, seed {args.seed} (low: {sum(s['kind'] == 'low' for s in scenes)})")
    cost_table(scenes, args.repeats)
    outcomes = run_requests(scenes)
    requests_table(outcomes)
    reshape_ratio(outcomes)
    print(f"\ntotal {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
