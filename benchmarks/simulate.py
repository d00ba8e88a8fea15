"""`gelato simulate` (MuJoCo): speed, TCP tracking and the contacts against the whole-arm model.

Motions (``gelato.demo.bottle_sample``, the Panda at a table's edge, a 0.3 m line at 0.1 m/s beside a
bottle, planned exactly as ``gelato robot`` plans it):

* **the demo**: the line 0.42 m above the table, where everything is clear (3 s);
* **a fast path**: the same path time-scaled to the Panda's limits (every waypoint asked 10 m/s, so
  TOPP-RA runs at the joint velocity and acceleration limits);
* **a colliding motion**: the line 0.08 m above the table, where the hand, wrist and forearm go
  through the bottle (the TCP itself stays 3.5 cm clear).

Printed, each with a baseline measured in the same run:

1. simulated seconds per wall second of the stepping loop on the demo (goal >= 5x), against real time
   (1x); also the whole call (model build, feed-forward, forward kinematics of the error);
2. TCP tracking error RMS / max on the demo and the fast path (goal <= 2 mm RMS), for the PD with
   inverse-dynamics feed-forward (gelato's controller), with gravity compensation only, and the PD alone
   (the baseline);
3. contact agreement with the whole-arm model (``plan.collision``: the links it finds inside an object,
   clearance < 0) on the clear and the colliding motion, as the Jaccard index of the (link, object)
   pairs (1 when both find none): the simulation with contact forces (what ``gelato simulate`` runs: the
   arm is stopped by what it hits), without them (the arm passes through), without them on the
   joints interpolated linearly between the waypoints (a contrast: the whole-arm model judges, and the
   controller follows, the cubic Hermite curve through JOINTS.json's positions and velocities), and the
   baseline, the independent pybullet replay of ``benchmarks/_arm_replay.py`` (its own code, the same
   URDF, scipy's Hermite curve) on the plan's points. ``--tabletop N`` adds the N seeded scenes of
   ``benchmarks/_tabletop.py`` (bottles, cups, boxes, a cone, a capsule; low paths through the gaps and
   high ones over them).

``--video`` times rendering the demo's MP4; ``--frame PNG`` saves one frame of the demo (the picture of
docs/robot.md: ``--frame docs/img/simulate_frame.png``).

Run: python benchmarks/simulate.py [--repeats 5] [--tabletop 20] [--video] [--frame PNG]
"""

from __future__ import annotations

import argparse
import time
from typing import Any

import numpy as np

from gelato.demo import bottle_sample
from gelato.robot import plan_path, robot_from_entry
from gelato.robot.plan import RobotPlan
from gelato.robot.sim_model import build_sim_model
from gelato.robot.simulate import FEEDFORWARDS, JointCommand, SimConfig, simulate
from gelato.sample import sample_from_dict

CLEAR_Z, HIT_Z = 0.42, 0.08


def _plan(data: dict[str, Any], speed: float | None = None) -> tuple[Any, Any, RobotPlan]:
    sample = sample_from_dict(data, "benchmark sample")
    robot = robot_from_entry(sample.robot)
    waypoints = sample.trajectory.waypoints.copy()
    if speed is not None:
        waypoints[:, 3] = speed
    return robot, sample.scene, plan_path(robot, waypoints, sample.orientations_xyzw, scene=sample.scene)


def _jaccard(a: set[tuple[str, str]], b: set[tuple[str, str]]) -> float:
    return 1.0 if not a and not b else len(a & b) / len(a | b)


def _inside(plan: RobotPlan) -> set[tuple[str, str]]:
    assert plan.collision is not None
    return {(c.link, c.object) for c in plan.collision.measured_contacts() if c.clearance_m < 0.0}


def _pybullet_pairs(data: dict[str, Any], plan: RobotPlan) -> set[tuple[str, str]] | None:
    try:
        from _arm_replay import replay_sample
    except ImportError:
        return None
    try:
        replay = replay_sample(  # the curve through JOINTS.json's points, as the controller runs it
            data,
            plan.ik.q_rad,
            model="example-robot-data",
            times_s=plan.timing.times_s,
            velocities_radps=plan.timing.velocities_radps,
        )
    except Exception:  # no pybullet
        return None
    return {
        (c["link"], c["object"])
        for c in replay.contacts()
        if c["clearance_m"] < 0.0 and c["link"] != "panda_link0"
    }


def _linear(plan: RobotPlan, step_s: float = 0.001) -> JointCommand:
    """The plan's joints linear in time between its waypoints (sampled every ``step_s``): a contrast to
    the cubic through the waypoints' velocities, which the controller runs and the whole-arm model judges."""
    t, q = plan.timing.times_s, plan.ik.q_rad
    keep = np.concatenate([[True], np.diff(t) > 0.0])
    t, q = t[keep], q[keep]
    dense = np.linspace(0.0, t[-1], int(np.ceil(t[-1] / step_s)) + 1)
    q_dense = np.column_stack([np.interp(dense, t, q[:, j]) for j in range(q.shape[1])])
    return JointCommand(dense, q_dense, np.gradient(q_dense, dense, axis=0))


def speed(repeats: int) -> None:
    robot, scene, plan = _plan(bottle_sample(CLEAR_Z))
    command = JointCommand.from_plan(plan)
    config = SimConfig()
    sm = build_sim_model(robot, scene, config.kp_nm_per_rad, config.kv_nms_per_rad, config.timestep_s)
    simulate(robot, scene, command, config, sim_model=sm)  # warm
    loops, calls = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = simulate(robot, scene, command, config, sim_model=sm)
        calls.append(time.perf_counter() - t0)
        loops.append(result.wall_s)
    t0 = time.perf_counter()
    build_sim_model(robot, scene, config.kp_nm_per_rad, config.kv_nms_per_rad, config.timestep_s)
    build_s = time.perf_counter() - t0
    duration = result.duration_s
    loop, call = float(np.median(loops)), float(np.median(calls))
    step_ms = config.timestep_s * 1e3
    print(f"## speed on the demo ({duration:.2f} s simulated, {step_ms:g} ms steps, median of {repeats})")
    print("| what | wall s | simulated s per wall s | ratio to real time |")
    print("|---|---:|---:|---:|")
    print(f"| real time (baseline) | {duration:.3f} | 1.0 | 1.0x |")
    rows = (
        ("stepping loop", loop),
        ("simulate() (+ feed-forward, FK of the error)", call),
        ("+ building the model (once per scene)", call + build_s),
    )
    for what, wall in rows:
        print(f"| {what} | {wall:.3f} | {duration / wall:.1f} | {duration / wall:.1f}x |")
    print(f"goal >= 5x: {'met' if duration / loop >= 5 else 'MISSED'} ({duration / loop:.0f}x)\n")


def tracking() -> None:
    print("## TCP tracking (simulated TCP against the commanded joints' TCP, gelato's forward kinematics)")
    print("| motion | duration s | controller | RMS mm | max mm | RMS ratio to PD alone |")
    print("|---|---:|---|---:|---:|---:|")
    misses = []
    for label, speed_mps in (("demo", None), ("fast path (at the joint limits)", 10.0)):
        robot, scene, plan = _plan(bottle_sample(CLEAR_Z), speed_mps)
        command = JointCommand.from_plan(plan)
        results = {ff: simulate(robot, scene, command, SimConfig(feedforward=ff)) for ff in FEEDFORWARDS}
        base = results["none"].tracking_error_rms_m
        for ff in FEEDFORWARDS:
            r = results[ff]
            name = {
                "inverse_dynamics": "PD + inverse dynamics (gelato)",
                "gravity": "PD + gravity",
                "none": "PD alone (baseline)",
            }[ff]
            print(
                f"| {label} | {r.duration_s:.3f} | {name} | {r.tracking_error_rms_m * 1e3:.4f} | "
                f"{r.tracking_error_max_m * 1e3:.4f} | {r.tracking_error_rms_m / base:.2g}x |"
            )
        if results["inverse_dynamics"].tracking_error_rms_m > 0.002:
            misses.append(label)
    print(f"goal <= 2 mm RMS: {'met' if not misses else 'MISSED on ' + ', '.join(misses)}\n")


def agreement(tabletop: int) -> None:
    cases: list[tuple[str, dict[str, Any]]] = [
        ("demo (clear)", bottle_sample(CLEAR_Z)),
        ("colliding", bottle_sample(HIT_Z)),
    ]
    if tabletop:
        from _tabletop import tabletop_scenes

        cases += [(f"tabletop {i} ({s['kind']})", s) for i, s in enumerate(tabletop_scenes(tabletop, seed=0))]
    print(
        "## contacts against the whole-arm model (Jaccard index of the (link, object) pairs inside an object)"
    )
    print(
        "| motion | whole-arm model | sim (contact forces) | sim (no forces) "
        "| sim (no forces, joints linear) | pybullet replay (baseline) |"
    )
    print("|---|---|---:|---:|---:|---:|")
    scores: dict[str, list[float]] = {"forces": [], "free": [], "linear": [], "pybullet": []}
    subset = 0  # motions whose simulated contacts (with forces) are all among the model's
    for label, data in cases:
        robot, scene, plan = _plan(data)
        model = _inside(plan)
        command = JointCommand.from_plan(plan)
        physical = {(c.link, c.object) for c in simulate(robot, scene, command).contacts}
        passing = SimConfig(contact_forces=False)
        free = {(c.link, c.object) for c in simulate(robot, scene, command, passing).contacts}
        linear = {(c.link, c.object) for c in simulate(robot, scene, _linear(plan), passing).contacts}
        pyb = _pybullet_pairs(data, plan)
        row = {
            "forces": _jaccard(physical, model),
            "free": _jaccard(free, model),
            "linear": _jaccard(linear, model),
        }
        if pyb is not None:
            row["pybullet"] = _jaccard(pyb, model)
        for k, v in row.items():
            scores[k].append(v)
        subset += physical <= model
        shown = ", ".join(sorted(f"{a}/{b}" for a, b in model)) or "none"
        extra = (
            "" if physical <= model else f" (+{', '.join(sorted(f'{a}/{b}' for a, b in physical - model))})"
        )
        print(
            f"| {label} | {shown} | {row['forces']:.2f}{extra} | {row['free']:.2f} | {row['linear']:.2f} | "
            + (f"{row['pybullet']:.2f} |" if "pybullet" in row else "– |")
        )
    mean = {k: float(np.mean(v)) if v else float("nan") for k, v in scores.items()}
    ratio = (lambda k: f"{mean[k] / mean['pybullet']:.2f}x") if scores["pybullet"] else (lambda k: "–")
    print(
        f"mean: with forces {mean['forces']:.2f} ({ratio('forces')} the baseline's), without "
        f"{mean['free']:.2f} ({ratio('free')}), without and linear {mean['linear']:.2f} ({ratio('linear')}), "
        f"pybullet replay {mean['pybullet']:.2f}; with forces, every pair the simulation finds is one the "
        f"model finds on {subset} of {len(cases)} motions\n"
    )


def _demo_run() -> tuple[Any, Any]:
    robot, scene, plan = _plan(bottle_sample(CLEAR_Z))
    config = SimConfig()
    sm = build_sim_model(robot, scene, config.kp_nm_per_rad, config.kv_nms_per_rad)
    return sm, simulate(robot, scene, JointCommand.from_plan(plan), config, sim_model=sm)


def frame(path: str) -> None:
    import matplotlib.pyplot as plt

    from gelato.robot.sim_video import render_frame

    sm, result = _demo_run()
    plt.imsave(path, render_frame(sm, result, 0.5 * result.duration_s))
    print(f"## wrote {path} (the demo at {0.5 * result.duration_s:.2f} s)\n")


def video() -> None:
    from gelato.robot.sim_video import write_video

    sm, result = _demo_run()
    t0 = time.perf_counter()
    info = write_video("/tmp/gelato_simulate_benchmark.mp4", sm, result)
    wall = time.perf_counter() - t0
    size = f"{info.width}x{info.height}"
    print(f"## video: {info.frames} frames {size} in {wall:.1f} s ({info.frames / wall:.1f} frames/s)\n")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--tabletop", type=int, default=0, help="also this many seeded tabletop scenes")
    parser.add_argument("--video", action="store_true", help="also time rendering the demo's video")
    parser.add_argument("--frame", metavar="PNG", help="save one frame of the demo here")
    args = parser.parse_args()
    if args.frame:
        frame(args.frame)
    speed(args.repeats)
    tracking()
    agreement(args.tabletop)
    if args.video:
        video()


if __name__ == "__main__":
    main()
