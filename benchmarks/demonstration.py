"""A joint-space demonstration (issue #20, "Figures"): the FK path against the stamps, the posture kept.

The benchmark makes its own kinesthetic-style demonstration of the Panda (``--seed``): a smooth
sweep over a tabletop, elbow up, through four joint configurations (a natural cubic spline in a
minimum-jerk phase, so the arm starts and stops at rest, plus a slow hand wobble of about 0.02 rad on
every joint), sampled at ``--rate`` Hz for ``--duration`` s (1,001 samples by default). The recording
adds what a driver adds: Gaussian encoder noise of ``--noise-rad`` on every joint of every sample,
header stamps ``--jitter-us`` off the sampling instants (Gaussian, never decreasing), and bag
receive times a little later still. It is written, in a temporary folder, as

* a ROS 2 bag of ``sensor_msgs/msg/JointState`` on ``/joint_states`` as a Franka driver logs it
  (epoch stamps, the fingers' joints in the same messages, a gripper's own messages interleaved); the
  project has no writer for a raw recording (``gelato.robot.write_bag`` writes a plan), so it is
  written with ``rosbags`` directly;
* a JointTrajectory JSON (``JointPath.to_dict``, the layout ``gelato robot`` writes), named by a
  sample next to it (``"trajectory": "demo_joints.json"``);
* a scene-only sample: a table, three objects placed by the true TCP path (a red mug under it, a blue
  box beside it, a green bottle beside its last third) and a ``robot`` entry placing the Panda's base
  at the table's back edge, facing +y (so the reader's base transform is exercised).

**Read** (``gelato.trajectory.read_recording`` with the entry's robot, the public path): per format
the read time (median of ``--repeats``) against the baseline of decoding the file alone in the same
run (``rosbags`` deserialising the topic; ``json.load``); the FK TCP path against the true TCP
positions (the noise-free joints through the URDF's own ``panda_hand_tcp`` frame with pinocchio and
the base pose — an FK independent of gelato's), max and RMS mm, next to the noise floor (the same
independent FK of the noisy joints: what the encoder noise alone makes); the largest angle between
the read and the true TCP orientation; the speeds from the stamps against the true speeds (central
differences of the noise-free motion's FK), max and RMS mm/s and relative to the peak / RMS speed,
with the ratio of the RMS error to that of the plain per-sample ``L / Δt`` on the same positions and
stamps (the baseline a reader without a speed window would give).

**Reshape and plan**: three instructions through the CLI (subprocesses: ``python -m gelato reshape
SAMPLE --trajectory BAG -i TEXT -o OUT.json``, with ``--robot panda`` when ``--robot-in-loop``), each
then ``gelato robot OUT.json`` (seeded from OUT.json's ``original_joints``) and, as the baseline,
``gelato robot`` on a copy of OUT.json without ``original_joints`` (no seeds). A first row plans the
recording itself (``gelato robot`` on the sample that names the JSON). First table, per instruction:
the reshape's exit code, success and wall time (the process, and in brackets the reshape call inside
it; the start of the CLI alone, ``--version``, is printed below as its baseline), how far the path moved
(max mm; *unchanged* = waypoints whose TCP moved less than 1 mm) and whether OUT.json's
``original_joints`` are the recorded joints. Second table, seeded and unseeded planning side by side:
exit code, wall time, the largest joint deviation from the demonstrated (recorded) joints on the
unchanged part (goal ≤ 0.05 rad) with the ratio plain / seeded (a seeded deviation below the encoder
noise counts as the encoder noise: the ratio is then a lower bound, shown with ``>``), the largest on
the changed part, and the largest joint step between neighbouring waypoints of the changed part, with
the demonstration's own there in brackets. "Moves smoothly away" is met when the seeded step is at most
2x the plain IK's on the same path (no jump that the path does not ask for).

Cost: about 25 s on 2 cores at the defaults (13 CLI processes, each importing gelato; ~40 s with
``--robot-in-loop``).

Run: python benchmarks/demonstration.py [--seed 0] [--rate 200] [--duration 5] [--noise-rad 1e-4]
         [--jitter-us 300] [--repeats 5] [--robot-in-loop] [--keep DIR] [--json OUT]
     PYTHONPATH=/work/main/src python benchmarks/demonstration.py ...   (when gelato is not installed)
Prints: the demonstration's numbers, the read table, the reshape-and-plan table, the goals.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from _checker import write_report
from numpy.typing import NDArray
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation

import gelato
from gelato.robot import Robot, robot_from_entry
from gelato.trajectory import JointPath, read_recording
from gelato.trajectory.stamps import speeds_from_stamps

NAMES = tuple(f"panda_joint{j}" for j in range(1, 8))
FINGERS = ("panda_finger_joint1", "panda_finger_joint2")
FINGER_OPEN_M = 0.04

#: the configurations the hand is led through (elbow up, the hand roughly pointing down): over a table in
#: front of the base from its left (+y of the base) to its right, dipping to 0.2 m in the middle.
KEYFRAMES = np.array(
    [
        [0.23, -0.16, 0.39, -2.21, 0.07, 2.06, 0.74],
        [0.02, 0.19, 0.12, -2.18, -0.03, 2.37, 0.46],
        [-0.18, 0.09, -0.10, -2.20, 0.01, 2.29, 0.28],
        [-0.37, -0.19, -0.31, -2.18, -0.06, 2.01, 0.18],
    ]
)

#: the Panda's base: the middle of the table's back edge, on its top, facing the table (+y of the scene).
ROBOT_ENTRY = {
    "model": "panda",
    "base_position": [0.0, -0.45, 0.0],
    "base_quaternion_xyzw": [0.0, 0.0, float(np.sin(np.pi / 4)), float(np.cos(np.pi / 4))],
}

#: a waypoint is unchanged when its TCP moved less than this, metres.
UNCHANGED_M = 1e-3
#: the issue's goal for the unchanged part, radians.
POSTURE_GOAL_RAD = 0.05
#: a seeded deviation below this (or below the encoder noise) counts as this in the ratio, radians.
RATIO_FLOOR_RAD = 1e-6
#: "moves smoothly away": the changed part's largest joint step (seeded) at most this many times the plain
#: IK's there — no jump the path itself does not ask for (the factor of tests/robot/test_original_joints.py,
#: which compares with the demonstration's step: an edit that lengthens the path, as "closer" does, makes
#: longer TCP steps between the same waypoints, and the joint steps grow with them).
SMOOTH_FACTOR = 2.0
#: the epoch time of the first sample, nanoseconds (a fixed date: the run is deterministic).
T0_NS = 1_718_000_000_000_000_000


# -- the demonstration ------------------------------------------------------------------------------
@dataclass(frozen=True)
class Motion:
    """The noise-free motion: joints at any time, from keyframes and a seeded wobble."""

    keyframes: NDArray[np.float64]
    duration_s: float
    wobble_amp: NDArray[np.float64]
    wobble_hz: NDArray[np.float64]
    wobble_phase: NDArray[np.float64]

    def phase(self, t_s: NDArray[np.float64]) -> NDArray[np.float64]:
        tau = np.clip(np.asarray(t_s, dtype=float) / self.duration_s, 0.0, 1.0)
        return 10 * tau**3 - 15 * tau**4 + 6 * tau**5  # minimum jerk: at rest at both ends

    def joints(self, t_s: NDArray[np.float64]) -> NDArray[np.float64]:
        """``(N, 7)`` the joints at ``t_s``: the spline through the keyframes in the minimum-jerk phase, and
        a wobble that vanishes at both ends."""
        t = np.asarray(t_s, dtype=float)
        s = self.phase(t)
        spline = CubicSpline(np.linspace(0.0, 1.0, len(self.keyframes)), self.keyframes, bc_type="natural")
        envelope = np.sin(np.pi * s)[:, None]
        wobble = self.wobble_amp * np.sin(2 * np.pi * self.wobble_hz * t[:, None] + self.wobble_phase)
        return spline(s) + envelope * wobble


@dataclass(frozen=True)
class Demonstration:
    motion: Motion
    t_true_s: NDArray[np.float64]  # the sampling instants (the controller's clock)
    q_true: NDArray[np.float64]  # the arm's joints at those instants
    q_recorded: NDArray[np.float64]  # what the encoders said
    stamp_ns: NDArray[np.int64]  # header stamps, epoch
    received_ns: NDArray[np.int64]  # the bag's own times, epoch

    @property
    def stamps_s(self) -> NDArray[np.float64]:
        return (self.stamp_ns - self.stamp_ns[0]).astype(float) * 1e-9


def make_demonstration(
    seed: int, rate_hz: float, duration_s: float, noise_rad: float, jitter_s: float
) -> Demonstration:
    rng = np.random.default_rng(seed)
    keys = KEYFRAMES + rng.uniform(-0.04, 0.04, KEYFRAMES.shape)  # another hand, another day
    motion = Motion(
        keyframes=keys,
        duration_s=duration_s,
        wobble_amp=rng.uniform(0.01, 0.03, 7),
        wobble_hz=rng.uniform(0.3, 0.9, 7),
        wobble_phase=rng.uniform(0.0, 2 * np.pi, 7),
    )
    t = np.arange(round(rate_hz * duration_s) + 1) / rate_hz
    q = motion.joints(t)
    noisy = q + rng.normal(0.0, noise_rad, q.shape)
    stamps = T0_NS + np.round((t + rng.normal(0.0, jitter_s, len(t))) * 1e9).astype(np.int64)
    steps = np.arange(len(t))
    # a driver's clock never goes back: each stamp at least 1 ns after the one before
    stamps = np.maximum.accumulate(stamps - steps) + steps
    latency = np.round(rng.uniform(2e-4, 2e-3, len(t)) * 1e9).astype(np.int64)
    received = np.maximum.accumulate(stamps + latency) + np.arange(len(t))  # strictly increasing
    return Demonstration(motion, t, q, noisy, stamps, received)


# -- an FK independent of gelato's: the URDF's own TCP frame --------------------------------------
class UrdfTcp:
    """The Panda's ``panda_hand_tcp`` frame by pinocchio from the URDF (fingers open), placed by the base
    pose of :data:`ROBOT_ENTRY` — not gelato's Robot, which builds its TCP from the flange itself."""

    def __init__(self) -> None:
        import pinocchio as pin

        from gelato.robot.model import ROBOTS, urdf_path

        self.pin = pin
        self.model = pin.buildModelFromUrdf(str(urdf_path(ROBOTS["panda"])))
        self.data = self.model.createData()
        self.frame = self.model.getFrameId("panda_hand_tcp")
        self.columns = [self.model.idx_qs[self.model.getJointId(n)] for n in NAMES]
        self.fingers = [self.model.idx_qs[self.model.getJointId(n)] for n in FINGERS]
        self.R_base = Rotation.from_quat(ROBOT_ENTRY["base_quaternion_xyzw"]).as_matrix()
        self.p_base = np.asarray(ROBOT_ENTRY["base_position"], dtype=float)

    def poses(self, q: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Scene-frame ``positions (N, 3)`` and ``rotations (N, 3, 3)`` of the TCP."""
        pin = self.pin
        p, R = np.empty((len(q), 3)), np.empty((len(q), 3, 3))
        full = pin.neutral(self.model)
        full[self.fingers] = FINGER_OPEN_M
        for i, row in enumerate(q):
            full[self.columns] = row
            pin.framesForwardKinematics(self.model, self.data, full)
            placement = self.data.oMf[self.frame]
            p[i] = self.R_base @ placement.translation + self.p_base
            R[i] = self.R_base @ placement.rotation
        return p, R

    def speeds(self, motion: Motion, t_s: NDArray[np.float64]) -> NDArray[np.float64]:
        """``(N,)`` the true TCP speed at ``t_s``, m/s: central differences 10 µs apart."""
        h = 1e-5
        a, b = np.clip(t_s - h, 0.0, motion.duration_s), np.clip(t_s + h, 0.0, motion.duration_s)
        p_a, _ = self.poses(motion.joints(a))
        p_b, _ = self.poses(motion.joints(b))
        return np.linalg.norm(p_b - p_a, axis=1) / (b - a)


# -- the files ------------------------------------------------------------------------------------
def write_joint_state_bag(folder: Path, demo: Demonstration) -> None:
    """``/joint_states`` as a Franka driver logs it: arm and finger joints per message, epoch header
    stamps, and every 50 samples a gripper's own message (its finger alone) on the same topic."""
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)
    T = store.types
    msgtype = "sensor_msgs/msg/JointState"

    def header(t_ns: int) -> Any:
        stamp = T["builtin_interfaces/msg/Time"](sec=int(t_ns // 10**9), nanosec=int(t_ns % 10**9))
        return T["std_msgs/msg/Header"](stamp=stamp, frame_id="")

    empty = np.zeros(0)
    with Writer(folder, version=8) as writer:
        conn = writer.add_connection("/joint_states", msgtype, typestore=store)
        for k, (q, stamp, received) in enumerate(
            zip(demo.q_recorded, demo.stamp_ns.tolist(), demo.received_ns.tolist(), strict=True)
        ):
            msg = T[msgtype](
                header=header(stamp),
                name=[*NAMES, *FINGERS],
                position=np.concatenate([q, [FINGER_OPEN_M, FINGER_OPEN_M]]),
                velocity=empty,
                effort=empty,
            )
            writer.write(conn, received, store.serialize_cdr(msg, msgtype))
            if k % 50 == 25:
                grip = T[msgtype](
                    header=header(stamp), name=[FINGERS[0]], position=np.array([FINGER_OPEN_M]),
                    velocity=empty, effort=empty,
                )  # fmt: skip
                writer.write(conn, received + 1, store.serialize_cdr(grip, msgtype))


def place_objects(tcp: NDArray[np.float64]) -> list[dict[str, Any]]:
    """A table under everything and three objects by the true TCP path (scene frame, table top z = 0)."""
    seg = np.linalg.norm(np.diff(tcp, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)]) / seg.sum()

    def at(fraction: float, side: float) -> NDArray[np.float64]:
        i = int(np.searchsorted(s, fraction))
        heading = tcp[min(i + 5, len(tcp) - 1), :2] - tcp[max(i - 5, 0), :2]
        normal = np.array([-heading[1], heading[0]]) / np.linalg.norm(heading)
        return tcp[i, :2] + side * normal

    mug, box, bottle = at(0.4, 0.0), at(0.6, 0.11), at(0.85, -0.12)
    r = lambda v: [round(float(x), 4) for x in v]  # noqa: E731
    return [
        {"name": "table", "shape": "cuboid", "position": [0.0, 0.05, -0.03], "size": [1.2, 0.9, 0.04]},
        {"name": "red mug", "shape": "cylinder", "position": r([*mug, 0.05]), "radius": 0.04, "height": 0.1},
        {"name": "blue box", "shape": "cuboid", "position": r([*box, 0.04]), "size": [0.08, 0.08, 0.08]},
        {
            "name": "green bottle",
            "shape": "cylinder",
            "position": r([*bottle, 0.11]),
            "radius": 0.035,
            "height": 0.22,
        },
    ]


# -- reading --------------------------------------------------------------------------------------
def decode_bag_alone(folder: Path) -> int:
    """The baseline of reading the bag: rosbags deserialising every message of the topic."""
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    with AnyReader([folder], default_typestore=get_typestore(Stores.ROS2_HUMBLE)) as reader:
        conns = [c for c in reader.connections if c.topic == "/joint_states"]
        return sum(1 for c, _, raw in reader.messages(conns) if reader.deserialize(raw, c.msgtype))


def timed(fn: Any, repeats: int) -> tuple[Any, float, float]:
    """``(result, first call s, median of the next repeats s)``."""
    t0 = time.perf_counter()
    result = fn()
    first = time.perf_counter() - t0
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return result, first, float(np.median(times)) if times else first


def angle_deg(R_a: NDArray[np.float64], R_b: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.degrees(Rotation.from_matrix(np.swapaxes(R_a, 1, 2) @ R_b).magnitude())


def read_figures(
    files: dict[str, Path], demo: Demonstration, urdf: UrdfTcp, robot: Robot, repeats: int
) -> list[dict[str, Any]]:
    p_true, R_true = urdf.poses(demo.q_true)
    p_noisy, _ = urdf.poses(demo.q_recorded)
    v_true = urdf.speeds(demo.motion, demo.t_true_s)
    floor = np.linalg.norm(p_noisy - p_true, axis=1)
    rows = []
    for fmt, path, decode in (
        ("bag JointState", files["bag"], lambda: decode_bag_alone(files["bag"])),
        ("JointTrajectory JSON", files["joints"], lambda: json.loads(files["joints"].read_text())),
    ):
        rec, first, median = timed(lambda path=path: read_recording(path, robot=robot), repeats)
        _, _, base = timed(decode, repeats)
        p = rec.trajectory.positions
        err = np.linalg.norm(p - p_true, axis=1)
        v = rec.trajectory.speeds_mps
        v_err = np.abs(v - v_true)
        plain = speeds_from_stamps(p, rec.joints.times_s, window_s=0.0)  # the stamps strictly increase
        plain_rms = float(np.sqrt(np.mean((plain - v_true) ** 2)))
        rms = float(np.sqrt(np.mean(v_err**2)))
        R_read = Rotation.from_quat(rec.orientations_xyzw).as_matrix()
        rows.append(
            {
                "format": fmt,
                "n": len(rec.trajectory),
                "joints_equal": bool(np.allclose(rec.joints.positions_rad, demo.q_recorded, atol=1e-12)),
                "stamps_max_error_us": float(np.abs(rec.joints.times_s - demo.stamps_s).max() * 1e6),
                "read_first_ms": first * 1e3,
                "read_ms": median * 1e3,
                "decode_ms": base * 1e3,
                "read_ratio": median / base,
                "fk_max_mm": float(err.max() * 1e3),
                "fk_rms_mm": float(np.sqrt(np.mean(err**2)) * 1e3),
                "noise_floor_max_mm": float(floor.max() * 1e3),
                "noise_floor_rms_mm": float(np.sqrt(np.mean(floor**2)) * 1e3),
                "orientation_max_deg": float(angle_deg(R_read, R_true).max()),
                "speed_max_err_mmps": float(v_err.max() * 1e3),
                "speed_rms_err_mmps": rms * 1e3,
                "speed_max_rel": float(v_err.max() / v_true.max()),
                "speed_rms_rel": rms / float(np.sqrt(np.mean(v_true**2))),
                "plain_rms_err_mmps": plain_rms * 1e3,
                "speed_ratio": plain_rms / rms if rms > 0 else float("inf"),
                "true_peak_mmps": float(v_true.max() * 1e3),
            }
        )
    return rows


# -- reshaping and planning through the CLI -------------------------------------------------------
def cli(args: list[str], env: dict[str, str]) -> tuple[int, float, str]:
    """``(exit code, wall s, stderr)`` of ``python -m gelato ARGS``."""
    t0 = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "gelato", *args], env=env, capture_output=True, text=True, check=False
    )
    return done.returncode, time.perf_counter() - t0, done.stderr.strip()


def joints_of(data: dict[str, Any]) -> NDArray[np.float64]:
    return np.array([p["positions"] for p in data["points"]], dtype=float)


def steps_of(q: NDArray[np.float64], changed: NDArray[np.bool_]) -> tuple[float, float | None]:
    """``(largest joint step over the path, largest over the changed part)``, radians; a step belongs to
    the changed part when either of its waypoints moved."""
    steps = np.abs(np.diff(q, axis=0)).max(axis=1)
    inside = steps[changed[1:] | changed[:-1]]
    return float(steps.max()), (float(inside.max()) if len(inside) else None)


def plan_figures(
    q: NDArray[np.float64], demo_q: NDArray[np.float64], unchanged: NDArray[np.bool_]
) -> dict[str, float | None]:
    deviation = np.abs(q - demo_q).max(axis=1)
    changed = ~unchanged
    step, changed_step = steps_of(q, changed)
    return {
        "unchanged_max_rad": float(deviation[unchanged].max()) if unchanged.any() else None,
        "changed_max_rad": float(deviation[changed].max()) if changed.any() else None,
        "max_step_rad": step,
        "changed_max_step_rad": changed_step,
    }


def plan_both(out_json: Path, work: Path, tag: str, env: dict[str, str]) -> dict[str, Any]:
    """``gelato robot OUT.json`` seeded (as written) and unseeded (a copy without original_joints)."""
    data = json.loads(out_json.read_text())
    stripped = work / f"{tag}_noseeds.json"
    stripped.write_text(json.dumps({k: v for k, v in data.items() if k != "original_joints"}))
    rows: dict[str, Any] = {}
    for mode, source in (("seeded", out_json), ("unseeded", stripped)):
        joints = work / f"{tag}_{mode}_joints.json"
        code, wall, err = cli(["robot", str(source), "-o", str(joints), "-q"], env)
        if not joints.exists():
            rows[mode] = {"code": code, "wall_s": wall, "error": err}
            continue
        written = json.loads(joints.read_text())
        rows[mode] = {
            "code": code,
            "wall_s": wall,
            "elapsed_s": written["report"].get("elapsed_s"),
            "q": joints_of(written),
            "report": {
                k: written["report"].get(k) for k in ("reachable", "seeded_from_joints", "collision_free")
            },
            "error": err if code not in (0, 3) else "",
        }
    return rows


def reshape_figures(
    files: dict[str, Path],
    demo: Demonstration,
    instructions: list[str],
    robot_in_loop: bool,
    env: dict[str, str],
) -> list[dict[str, Any]]:
    work = files["bag"].parent
    records = []
    # the recording itself, unreshaped: gelato robot on the sample that names the JSON (seeded from it)
    base = {"instruction": "(none: the recording, planned as it is)", "reshape_code": None}
    joints = work / "recording_seeded_joints.json"
    code, wall, err = cli(["robot", str(files["sample_with_json"]), "-o", str(joints), "-q"], env)
    rows = {"seeded": {"code": code, "wall_s": wall, "error": err}}
    if joints.exists():
        written = json.loads(joints.read_text())
        rows["seeded"] |= {"q": joints_of(written), "elapsed_s": written["report"].get("elapsed_s")}
    base |= {"moved_max_mm": 0.0, "unchanged": len(demo.q_recorded), "plans": rows}
    records.append(base)
    for k, text in enumerate(instructions):
        out = work / f"out_{k}.json"
        args = [
            "reshape",
            str(files["scene"]),
            "--trajectory",
            str(files["bag"]),
            "-i",
            text,
            "-o",
            str(out),
            "-q",
        ]
        if robot_in_loop:
            args += ["--robot", "panda"]
        code, wall, err = cli(args, env)
        record: dict[str, Any] = {"instruction": text, "reshape_code": code, "reshape_wall_s": wall}
        if not out.exists():
            record["error"] = err
            records.append(record)
            continue
        data = json.loads(out.read_text())
        moved = np.linalg.norm(
            np.asarray(data["trajectory"])[:, :3] - np.asarray(data["original"])[:, :3], axis=1
        )
        record |= {
            "success": bool(data["success"]),
            "reshape_elapsed_s": data.get("elapsed_s"),
            "n": len(data["trajectory"]),
            "moved_max_mm": float(moved.max() * 1e3),
            "unchanged": int((moved < UNCHANGED_M).sum()),
            "original_joints_equal": "original_joints" in data
            and bool(np.allclose(joints_of(data["original_joints"]), demo.q_recorded, atol=1e-12)),
            "moved": moved,
            "plans": plan_both(out, work, f"out_{k}", env),
        }
        records.append(record)
    for record in records:
        moved = record.get("moved")
        unchanged = moved < UNCHANGED_M if moved is not None else np.ones(len(demo.q_recorded), dtype=bool)
        record["demo_changed_step_rad"] = steps_of(demo.q_recorded, ~unchanged)[1]
        for plan in record.get("plans", {}).values():
            if "q" in plan:
                plan |= plan_figures(plan["q"], demo.q_recorded, unchanged)
    return records


# -- printing -------------------------------------------------------------------------------------
def _f(x: Any, fmt: str = ".3f") -> str:
    return "—" if x is None else format(x, fmt)


def print_demo(
    demo: Demonstration, scene: list[dict[str, Any]], urdf: UrdfTcp, args: argparse.Namespace
) -> None:
    p_true, _ = urdf.poses(demo.q_true)
    length = float(np.linalg.norm(np.diff(p_true, axis=0), axis=1).sum())
    jitter = (demo.stamp_ns - (T0_NS + np.round(demo.t_true_s * 1e9))).astype(float) * 1e-3
    print(
        f"demonstration (seed {args.seed}): {len(demo.q_true)} samples at {args.rate:g} Hz over "
        f"{args.duration:g} s; TCP path {length:.3f} m, {p_true[:, 2].min():.3f}-{p_true[:, 2].max():.3f} m "
        f"above the table; encoder noise {args.noise_rad:g} rad; stamp jitter {args.jitter_us:g} us "
        f"(largest {np.abs(jitter).max():.0f} us)"
    )
    print(
        "objects: "
        + ", ".join(f"{o['name']} at ({o['position'][0]:.2f}, {o['position'][1]:.2f})" for o in scene[1:])
        + f"; the Panda's base at {ROBOT_ENTRY['base_position']} facing +y"
    )


def print_read(rows: list[dict[str, Any]]) -> None:
    print(
        "\n| format | N | read ms (first) | decode alone ms | ratio | FK max / RMS mm "
        "| noise floor max / RMS mm | orientation max deg | speed err max / RMS mm/s | relative max / RMS "
        "| plain L/dt RMS mm/s | ratio |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        print(
            f"| {r['format']} | {r['n']} | {r['read_ms']:.1f} ({r['read_first_ms']:.0f}) "
            f"| {r['decode_ms']:.1f} | {r['read_ratio']:.1f}x | {r['fk_max_mm']:.3f} / {r['fk_rms_mm']:.3f} "
            f"| {r['noise_floor_max_mm']:.3f} / {r['noise_floor_rms_mm']:.3f} "
            f"| {r['orientation_max_deg']:.3f} "
            f"| {r['speed_max_err_mmps']:.1f} / {r['speed_rms_err_mmps']:.1f} "
            f"| {100 * r['speed_max_rel']:.1f} % / {100 * r['speed_rms_rel']:.1f} % "
            f"| {r['plain_rms_err_mmps']:.0f} | {r['speed_ratio']:.0f}x |"
        )
    r = rows[0]
    print(
        f"true peak speed {r['true_peak_mmps']:.0f} mm/s; recorded joints read back exactly: "
        f"{all(x['joints_equal'] for x in rows)}; stamps within "
        f"{max(x['stamps_max_error_us'] for x in rows):.3f} us of the recorded ones"
    )


def _ratio(seeded: float | None, plain: float | None, floor: float) -> str:
    if seeded is None or plain is None:
        return "—"
    value = plain / max(seeded, floor)
    return f"{'>' if seeded < floor else ''}{value:.0f}x"


def print_reshape(records: list[dict[str, Any]], n: int, floor: float, start_s: float) -> dict[str, bool]:
    """The two tables, and the goals: ``{"posture": met, "smooth": met}``."""
    print(
        "\n| instruction | reshape exit | success | wall s (reshape call) | moved max mm "
        "| unchanged (< 1 mm) | original_joints = recorded |"
    )
    print("|---|---:|---|---:|---:|---:|---|")
    for r in records:
        if r["reshape_code"] is None:
            print(f"| {r['instruction']} | — | — | — | — | {n} of {n} | — |")
            continue
        print(
            f"| {r['instruction']} | {r['reshape_code']} | {_f(r.get('success'), '')} "
            f"| {r['reshape_wall_s']:.1f} ({_f(r.get('reshape_elapsed_s'), '.2f')}) "
            f"| {_f(r.get('moved_max_mm'), '.1f')} | {_f(r.get('unchanged'), 'd')} of {n} "
            f"| {_f(r.get('original_joints_equal'), '')} |"
        )
        if r.get("error"):
            print(f"  reshape: {r['error'].splitlines()[-1]}")
    print(f"the CLI's start alone (python -m gelato --version, the wall-time baseline): {start_s:.1f} s")
    print(
        "\n| instruction | robot exit seeded / plain | wall s seeded / plain "
        "| unchanged: max dq rad seeded / plain | plain / seeded | changed: max dq rad seeded / plain "
        "| changed: max joint step rad seeded / plain (demonstration) |"
    )
    print("|---|---|---:|---:|---:|---:|---:|")
    posture, smooth = [], []
    for r in records:
        plans = r.get("plans", {})
        if not plans:
            continue
        s, u = plans.get("seeded", {}), plans.get("unseeded", {})
        print(
            f"| {r['instruction']} | {_f(s.get('code'), 'd')} / {_f(u.get('code'), 'd')} "
            f"| {_f(s.get('wall_s'), '.1f')} / {_f(u.get('wall_s'), '.1f')} "
            f"| {_f(s.get('unchanged_max_rad'), '.2g')} / {_f(u.get('unchanged_max_rad'), '.2g')} "
            f"| {_ratio(s.get('unchanged_max_rad'), u.get('unchanged_max_rad'), floor)} "
            f"| {_f(s.get('changed_max_rad'), '.3f')} / {_f(u.get('changed_max_rad'), '.3f')} "
            f"| {_f(s.get('changed_max_step_rad'), '.4f')} / {_f(u.get('changed_max_step_rad'), '.4f')} "
            f"({_f(r.get('demo_changed_step_rad'), '.4f')}) |"
        )
        for mode, plan in plans.items():
            if plan.get("error"):
                print(f"  {mode}: {plan['error'].splitlines()[-1]}")
        if s.get("unchanged_max_rad") is not None:
            posture.append(s["unchanged_max_rad"])
        if s.get("changed_max_step_rad") is not None and u.get("changed_max_step_rad"):
            smooth.append(s["changed_max_step_rad"] / u["changed_max_step_rad"])
    met = {
        "posture": bool(posture) and max(posture) <= POSTURE_GOAL_RAD,
        "smooth": all(x <= SMOOTH_FACTOR for x in smooth),
    }
    print(
        f"goal: unchanged part within {POSTURE_GOAL_RAD} rad of the demonstrated joints (seeded) -> "
        f"{'met' if met['posture'] else 'MISSED'} (largest {max(posture, default=float('nan')):.2g} rad)"
    )
    print(
        "goal: the changed part moves smoothly away, its largest joint step (seeded) at most "
        f"{SMOOTH_FACTOR:g}x the plain IK's there -> {'met' if met['smooth'] else 'MISSED'} "
        f"(largest {max(smooth, default=float('nan')):.2f}x)"
    )
    return met


def strip_arrays(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    out = []
    for r in records:
        r = {k: v for k, v in r.items() if k != "moved"}
        r["plans"] = {m: {k: v for k, v in p.items() if k != "q"} for m, p in r.get("plans", {}).items()}
        out.append(r)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0, help="the demonstration, its noise and its jitter")
    parser.add_argument("--rate", type=float, default=200.0, help="samples per second")
    parser.add_argument("--duration", type=float, default=5.0, help="seconds")
    parser.add_argument("--noise-rad", type=float, default=1e-4, help="encoder noise, standard deviation")
    parser.add_argument(
        "--jitter-us", type=float, default=300.0, help="header stamp jitter, standard deviation"
    )
    parser.add_argument("--repeats", type=int, default=5, help="timed reads per format (after a first one)")
    parser.add_argument("--robot-in-loop", action="store_true", help="reshape with --robot panda")
    parser.add_argument(
        "--instructions",
        default="slow down near the green bottle;move 5 cm higher near the red mug;go closer to the blue box",
        help="';'-separated instructions",
    )
    parser.add_argument(
        "--keep", type=Path, default=None, help="write the files here (a new folder) and keep them"
    )
    parser.add_argument("--json", type=Path, default=None, help="write the numbers")
    args = parser.parse_args()

    t_run = time.perf_counter()
    demo = make_demonstration(args.seed, args.rate, args.duration, args.noise_rad, args.jitter_us * 1e-6)
    urdf = UrdfTcp()
    p_true, _ = urdf.poses(demo.q_true)
    objects = place_objects(p_true)
    robot = robot_from_entry(ROBOT_ENTRY)

    if args.keep is not None:
        if args.keep.exists():
            parser.error(f"--keep {args.keep}: the folder exists; name a new one")
        args.keep.mkdir(parents=True)  # a new folder: nothing of an earlier run is read
    work = args.keep if args.keep is not None else Path(tempfile.mkdtemp(prefix="gelato_demo_"))
    files = {
        "bag": work / "demo_bag",
        "joints": work / "demo_joints.json",
        "scene": work / "scene.json",
        "sample_with_json": work / "sample_with_json.json",
    }
    try:
        write_joint_state_bag(files["bag"], demo)
        files["joints"].write_text(json.dumps(JointPath(NAMES, demo.q_recorded, demo.stamps_s).to_dict()))
        files["scene"].write_text(json.dumps({"objects": objects, "robot": ROBOT_ENTRY}, indent=1))
        files["sample_with_json"].write_text(
            json.dumps({"objects": objects, "robot": ROBOT_ENTRY, "trajectory": files["joints"].name})
        )
        print_demo(demo, objects, urdf, args)
        read_rows = read_figures(files, demo, urdf, robot, args.repeats)
        print_read(read_rows)

        env = dict(os.environ)
        src = str(Path(gelato.__file__).resolve().parents[1])  # the tree this process imports
        env["PYTHONPATH"] = os.pathsep.join([src, *filter(None, [env.get("PYTHONPATH")])])
        instructions = [s.strip() for s in args.instructions.split(";") if s.strip()]
        records = reshape_figures(files, demo, instructions, args.robot_in_loop, env)
        floor = max(args.noise_rad, RATIO_FLOOR_RAD)
        start = float(np.median([cli(["--version"], env)[1] for _ in range(3)]))
        goals = print_reshape(records, len(demo.q_recorded), floor, start)
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    where = Path(gelato.__file__).resolve().parent
    print(f"\ngelato from {where}; whole run {time.perf_counter() - t_run:.0f} s")
    out = {
        "args": {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items()},
        "read": read_rows,
        "reshape": strip_arrays(records),
        "goals": goals,
    }
    write_report(args.json, out)


if __name__ == "__main__":
    main()
