"""Panda path IK and time parameterisation: speed (goal <= 50 ms at N = 100), accuracy, margins, DS.1 reach.

Path: an arc in front of the base (0.15 m by 0.3 m, rising 0.15 m), gripper pointing down, at 1 m/s
(fast enough that TOPP-RA has to slow part of it). For N = 100 and N = 1,000 waypoints the median wall
time of the path IK (``gelato.robot.solve_path``), of the timing (``time_parameterise``) and of both
(``plan_path``), against the baseline of forward kinematics alone for the same N configurations
(pinocchio, measured in the same run); then the output's forward-kinematics error against the path
(goal <= 0.1 mm), the smallest joint-limit margin and the largest joint step between neighbours.
``--ikpy`` also times ikpy (the slowest library measured in docs/robot.md) on the N = 100 path.

Then DS.1 placed in front of the robot: samples drawn in the run (seed 0), the Panda's base at the
middle of the table's back edge, at the table-top height, facing the table (the scene's "front", +y);
the share of the original paths and of gelato's results (``gelato.reshape`` on each sample's expected
constraints, no robot in the loop) that the arm can run: every waypoint reached within 1 mm inside
the joint position and velocity limits (``gelato robot``'s exit 0). ``--with-robot`` adds the same
share with the robot in the loop, once ``gelato.reshape`` takes ``robot=`` (the observer's
reachability checks). DS.1's tables are up to 1.4 m wide and the arm reaches about 0.85 m pointing down,
so few originals are runnable as drawn; ``--ds1-fit M`` scales each sample uniformly about the base
(objects, path positions and the constraints' metric targets; speeds as they are) until its path lies
within M metres of the base horizontally — the same tasks at the arm's scale.

Run: python benchmarks/robot.py [--repeats 20] [--ds1 100] [--ikpy] [--with-robot] [--ds1-fit 0.7]
"""

from __future__ import annotations

import argparse
import inspect
import json
import time
import warnings
from typing import Any

import numpy as np
from _timing import median_time

from gelato.geometry import Pose
from gelato.robot import Robot, load_robot, plan_path, solve_path, time_parameterise


def arc(n: int, speed_mps: float = 1.0) -> np.ndarray:
    s = np.linspace(0.0, 1.0, n)
    positions = np.column_stack(
        [0.45 + 0.15 * np.cos(2 * np.pi * s), 0.3 * np.sin(2 * np.pi * s), 0.25 + 0.15 * s]
    )
    return np.column_stack([positions, np.full(n, speed_mps)])


def speed_table(robot: Robot, repeats: int) -> None:
    print("| N | step | median ms | ratio to FK alone |")
    print("|---:|---|---:|---:|")
    for n in (100, 1000):
        w = arc(n)
        q = solve_path(robot, w[:, :3]).q_rad
        t_fk = median_time(lambda q=q: robot.fk(q), repeats)
        t_ik = median_time(lambda w=w: solve_path(robot, w[:, :3]), repeats)
        t_timing = median_time(
            lambda w=w, q=q: time_parameterise(q, w[:, :3], w[:, 3], robot.limits), repeats
        )
        t_plan = median_time(lambda w=w: plan_path(robot, w), repeats)
        for name, t in (
            ("forward kinematics alone (baseline)", t_fk),
            ("path IK", t_ik),
            ("time parameterisation", t_timing),
            ("IK + time parameterisation", t_plan),
        ):
            print(f"| {n} | {name} | {t * 1e3:.1f} | {t / t_fk:.1f}x |")
        if n == 100:
            print(f"goal: IK + timing <= 50 ms at N = 100 -> {'met' if t_plan <= 0.05 else 'MISSED'}")


def accuracy_table(robot: Robot) -> None:
    print(
        "\n| N | max FK error mm | smallest joint margin rad | largest joint step rad | time scaled | "
        "duration s (asked) |"
    )
    print("|---:|---:|---:|---:|---|---:|")
    worst = 0.0
    for n in (100, 1000):
        w = arc(n)
        plan = plan_path(robot, w)
        p, _ = robot.fk(plan.ik.q_rad)
        err = float(np.linalg.norm(p - w[:, :3], axis=1).max())
        worst = max(worst, err)
        t, ik = plan.timing, plan.ik
        print(
            f"| {n} | {err * 1e3:.4f} | {ik.min_joint_margin_rad:.3f} | {ik.max_joint_step_rad:.3f} "
            f"| {t.time_scaled} (x{t.max_stretch:.2f} at most) "
            f"| {t.duration_s:.2f} ({t.asked_duration_s:.2f}) |"
        )
    print(f"goal: FK error <= 0.1 mm -> {'met' if worst <= 1e-4 else 'MISSED'}")


def ikpy_time(n: int = 100) -> None:
    try:
        import ikpy.chain
    except ImportError:
        print("\nikpy is not installed: pip install ikpy to time it")
        return
    from gelato.robot.model import ROBOTS, urdf_path

    urdf = str(urdf_path(ROBOTS["panda"]))
    with warnings.catch_warnings():  # ikpy warns that fixed links are not active, which is right
        warnings.simplefilter("ignore")
        chain = ikpy.chain.Chain.from_urdf_file(urdf, base_elements=["panda_link0"])
        mask = [link.joint_type == "revolute" for link in chain.links]
        chain = ikpy.chain.Chain.from_urdf_file(urdf, base_elements=["panda_link0"], active_links_mask=mask)
    q = np.zeros(len(chain.links))
    q[np.flatnonzero(mask)] = ROBOTS["panda"].home_rad
    w = arc(n)
    t0 = time.perf_counter()
    for p in w[:, :3]:
        q = chain.inverse_kinematics(
            p, target_orientation=[0, 0, -1], orientation_mode="Z", initial_position=q
        )
    print(f"\nikpy, N = {n}, warm-started: {(time.perf_counter() - t0) * 1e3:.0f} ms")


def base_in_front_of(raw: dict[str, Any]) -> Pose:
    """The base at the middle of the table's back edge, at its top, facing the table's front (+y)."""
    from scipy.spatial.transform import Rotation

    table = next(o for o in raw["objects"] if o["name"] == "table")
    front = Rotation.from_quat(table["quaternion_xyzw"]).apply([0.0, 1.0, 0.0])
    position = np.asarray(table["position"], dtype=np.float64) - 0.5 * table["size"][1] * front
    position[2] += 0.5 * table["size"][2]
    yaw = float(np.arctan2(front[1], front[0]))
    return Pose(position=position, quaternion_xyzw=Rotation.from_euler("z", yaw).as_quat())


_METRIC_FIELDS = ("min_distance", "max_distance", "amount", "clearance", "within")


def fit_to_reach(raw: dict[str, Any], base: Pose, reach_m: float) -> tuple[dict[str, Any], float]:
    """The sample scaled about the base, uniformly, until no waypoint is farther than ``reach_m`` from it
    horizontally (never enlarged): objects' positions and sizes, the path's positions (not its speeds),
    and the metric targets of the expected constraints. Returns the copy and the scale."""
    c = np.asarray(base.position, dtype=np.float64)
    path = np.asarray(raw["trajectory"], dtype=np.float64)
    far = float(np.max(np.linalg.norm(path[:, :2] - c[:2], axis=1)))
    scale = min(1.0, reach_m / far) if far > 0 else 1.0
    out = json.loads(json.dumps(raw))
    for o in out["objects"]:
        o["position"] = (c + scale * (np.asarray(o["position"]) - c)).tolist()
        for key in ("radius", "height"):
            if key in o:
                o[key] = scale * o[key]
        if "size" in o:
            o["size"] = [scale * v for v in o["size"]]
    path[:, :3] = c + scale * (path[:, :3] - c)
    out["trajectory"] = path.tolist()
    for record in out["expected"]["constraints"]:
        for key in _METRIC_FIELDS:
            if isinstance(record.get(key), (int, float)):
                record[key] = scale * record[key]
    return out, scale


def ds1_reach(n_samples: int, with_robot: bool, fit_m: float = 0.0) -> None:
    import gelato
    from gelato.datasets.generate import make_generator
    from gelato.sample import sample_from_dict

    if with_robot and "robot" not in inspect.signature(gelato.reshape).parameters:
        print("\n--with-robot: gelato.reshape takes no robot= yet (the observer integration); skipped")
        with_robot = False
    generator = make_generator("ds1")
    rows: dict[str, list[bool]] = {"original": [], "result": [], "result, reshape succeeded": []}
    robot_rows: list[bool] = []
    robot_success: list[bool] = []
    reachable_start: list[bool] = []
    free_on_reachable: list[bool] = []
    robot_on_reachable: list[bool] = []
    waypoint_share: list[float] = []
    plan_ms: list[float] = []
    scales: list[float] = []
    index = 0
    while len(rows["original"]) < n_samples:
        raw = generator.draw(0, index)
        index += 1
        if raw is None:
            continue
        base = base_in_front_of(raw)
        if fit_m > 0:
            raw, scale = fit_to_reach(raw, base, fit_m)
            scales.append(scale)
        sample = sample_from_dict(raw)
        robot = load_robot("panda", base)
        t0 = time.perf_counter()
        original = plan_path(robot, sample.trajectory)
        plan_ms.append((time.perf_counter() - t0) * 1e3)
        rows["original"].append(original.success)
        waypoint_share.append(float(original.ik.reached.mean()))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            result = gelato.reshape(sample.trajectory, sample.scene, raw["expected"]["constraints"])
        ok = plan_path(robot, result.trajectory).success
        rows["result"].append(ok)
        reachable_start.append(original.success)
        if original.success:
            free_on_reachable.append(ok)
        if result.success:
            rows["result, reshape succeeded"].append(ok)
        if with_robot:
            robot_result = gelato.reshape(
                sample.trajectory, sample.scene, raw["expected"]["constraints"], robot=robot
            )
            reached = plan_path(robot, robot_result.trajectory).success
            robot_rows.append(reached)
            robot_success.append(robot_result.success)
            if original.success:
                robot_on_reachable.append(reached)
    fitted = (
        f", each scaled about the base until its path lies within {fit_m:.2f} m of it (scale median "
        f"{np.median(scales):.2f}, min {np.min(scales):.2f})"
        if scales
        else ""
    )
    print(f"\nDS.1 (seed 0, {n_samples} samples), the Panda at the table's back edge facing it{fitted}:")
    print("| paths | count | reachable inside the limits |")
    print("|---|---:|---:|")
    for name, values in rows.items():
        print(f"| {name} | {len(values)} | {np.mean(values) * 100 if values else float('nan'):.0f} % |")
    if robot_rows:
        print(f"| result, robot in the loop | {len(robot_rows)} | {np.mean(robot_rows) * 100:.0f} % |")
        print(
            f"| result, robot in the loop, reshape succeeded (all its checks, the arm's included) | "
            f"{sum(robot_success)} | {np.mean(robot_success) * 100:.0f} % of all samples |"
        )
    if free_on_reachable:
        print(
            f"| result on a reachable original, no robot in the loop | {len(free_on_reachable)} | "
            f"{np.mean(free_on_reachable) * 100:.0f} % |"
        )
    if robot_on_reachable:
        print(
            f"| result on a reachable original, robot in the loop | {len(robot_on_reachable)} | "
            f"{np.mean(robot_on_reachable) * 100:.0f} % |"
        )
    print(
        f"waypoints of the original paths reached: {np.mean(waypoint_share) * 100:.0f} % on average; "
        f"IK + timing per path: median {np.median(plan_ms):.1f} ms, max {np.max(plan_ms):.1f} ms"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=20)
    parser.add_argument("--ds1", type=int, default=100, help="DS.1 samples (0: skip)")
    parser.add_argument("--ikpy", action="store_true", help="also time ikpy (slow: about half a minute)")
    parser.add_argument("--with-robot", action="store_true", help="also reshape with the robot in the loop")
    parser.add_argument(
        "--ds1-fit",
        type=float,
        default=0.0,
        metavar="M",
        help="scale each DS.1 sample about the base until its path is within M metres of it (0: as drawn)",
    )
    args = parser.parse_args()
    robot = load_robot("panda")
    speed_table(robot, args.repeats)
    accuracy_table(robot)
    if args.ikpy:
        ikpy_time()
    if args.ds1:
        ds1_reach(args.ds1, args.with_robot, args.ds1_fit)


if __name__ == "__main__":
    main()
