"""gelato.robot.simulate and `gelato simulate`: the MuJoCo model against gelato's own kinematics and
primitives, tracking on a clear and a fast motion, contacts on a colliding one (against the whole-arm
model), SIM.json, the video, and the bad input."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
pytest.importorskip("coal")

from scipy.interpolate import CubicHermiteSpline  # noqa: E402

from gelato.cli.main import main  # noqa: E402
from gelato.demo import bottle_sample  # noqa: E402
from gelato.geometry import Pose  # noqa: E402
from gelato.geometry.primitives import SHAPES  # noqa: E402
from gelato.robot import Robot, plan_path, robot_from_entry  # noqa: E402
from gelato.robot.export import joint_trajectory_dict  # noqa: E402
from gelato.robot.plan import RobotPlan  # noqa: E402
from gelato.robot.sim_model import GEOM_BUILDERS, THIN_PLANE_M, build_sim_model  # noqa: E402
from gelato.robot.simulate import JointCommand, SimConfig, command_from_dict, simulate  # noqa: E402
from gelato.sample import sample_from_dict  # noqa: E402

# bottle_sample: at 0.42 m all is clear; at 0.08 m the hand goes through the bottle
CLEAR_Z, HIT_Z = 0.42, 0.08


def _planned(z: float, speed: float | None = None) -> tuple[Robot, Any, RobotPlan]:
    sample = sample_from_dict(bottle_sample(z), "bottle_sample")
    robot = robot_from_entry(sample.robot)
    waypoints = sample.trajectory.waypoints.copy()
    if speed is not None:
        waypoints[:, 3] = speed
    return robot, sample.scene, plan_path(robot, waypoints, sample.orientations_xyzw, scene=sample.scene)


@pytest.fixture(scope="module")
def clear() -> tuple[Robot, Any, RobotPlan]:
    return _planned(CLEAR_Z)


@pytest.fixture(scope="module")
def hit() -> tuple[Robot, Any, RobotPlan]:
    return _planned(HIT_Z)


def _tcp_error_oracle(robot: Robot, plan: RobotPlan, times_s: np.ndarray, q_sim: np.ndarray) -> np.ndarray:
    """The TCP error recomputed without gelato.robot.simulate: scipy's Hermite spline through JOINTS.json's
    points, pinocchio's forward kinematics on both."""
    spline = CubicHermiteSpline(plan.timing.times_s, plan.ik.q_rad, plan.timing.velocities_radps, axis=0)
    p_cmd, _ = robot.fk(spline(times_s))
    p_sim, _ = robot.fk(q_sim)
    return np.linalg.norm(p_sim - p_cmd, axis=1)


# -- the model ----------------------------------------------------------------------------------------
def test_the_model_has_gelatos_kinematics_with_a_turned_base(clear: tuple[Robot, Any, RobotPlan]) -> None:
    """MuJoCo's TCP site, at random joints and a base moved and turned, is gelato's TCP (pinocchio)."""
    _, scene, _ = clear
    entry = {
        "model": "panda",
        "base_position": [0.1, -0.2, 0.05],
        "base_quaternion_xyzw": [0, 0, 0.3827, 0.9239],
    }
    robot = robot_from_entry(entry)
    sm = build_sim_model(robot, scene, SimConfig().kp_nm_per_rad, SimConfig().kv_nms_per_rad)
    data = mujoco.MjData(sm.model)
    rng = np.random.default_rng(0)
    q = rng.uniform(robot.limits.lower_rad, robot.limits.upper_rad, size=(20, robot.dof))
    p, R = robot.fk(q)
    for i in range(len(q)):
        data.qpos[sm.qpos_adr] = q[i]
        mujoco.mj_kinematics(sm.model, data)
        assert np.allclose(data.site_xpos[sm.tcp_site], p[i], atol=1e-9)
        assert np.allclose(data.site_xmat[sm.tcp_site].reshape(3, 3), R[i], atol=1e-9)
    # the fingers are held open as gelato locks them: no finger joint, 7 hinges, 7 actuators
    assert sm.model.njnt == 7 and sm.model.nu == 7
    assert {n for n in sm.geom_link if n} >= {"panda_leftfinger", "panda_rightfinger", "panda_hand"}


def test_every_shape_is_the_primitive_it_stands_for() -> None:
    """A probe ball's MuJoCo distance to each object's geom equals gelato's signed distance of the ball's
    centre minus its radius, for every shape of the scene format at a turned pose (outside points)."""
    assert set(GEOM_BUILDERS) == set(SHAPES)
    turn = Pose(position=[0.1, -0.05, 0.2], quaternion_xyzw=[0.2, -0.3, 0.1, 0.927])
    objects = {
        "sphere": SHAPES["sphere"](radius=0.07, pose=turn),
        "cuboid": SHAPES["cuboid"](size=(0.2, 0.1, 0.05), pose=turn),
        "cylinder": SHAPES["cylinder"](radius=0.05, height=0.2, pose=turn),
        "capsule": SHAPES["capsule"](radius=0.04, height=0.15, pose=turn),
        "cone": SHAPES["cone"](radius=0.08, height=0.16, pose=turn),
        "plane": SHAPES["plane"](size=(0.3, 0.2), pose=turn),
        "infinite plane": SHAPES["plane"](pose=turn),
    }
    rng = np.random.default_rng(1)
    probe_r = 1e-3
    for label, prim in objects.items():
        spec = mujoco.MjSpec()
        geom = spec.worldbody.add_body(pos=prim.pose.position.tolist(), quat=_wxyz(prim.pose)).add_geom(
            name="o"
        )
        GEOM_BUILDERS[prim.shape](mujoco, spec, geom, prim, "object")
        points = prim.pose.world_from_local(rng.normal(size=(12, 3)) * 0.12)
        distances = prim.signed_distance(points)
        points, distances = points[distances > 0.01], distances[distances > 0.01]
        for k, p in enumerate(points):
            spec.worldbody.add_geom(
                name=f"p{k}", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[probe_r, 0, 0], pos=p.tolist()
            )
        model = spec.compile()
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        obj = model.geom("o").id
        got = [
            mujoco.mj_geomDistance(model, data, obj, model.geom(f"p{k}").id, 1.0, None)
            for k in range(len(points))
        ]
        tol = 1e-6 + (prim.radius * (1 - math.cos(math.pi / 64)) if prim.shape == "cone" else 0.0)
        tol += 0.5 * THIN_PLANE_M if label == "plane" else 0.0  # a finite plane is a 0.1 mm box
        assert np.allclose(got, distances - probe_r, atol=tol), label


def _wxyz(pose: Pose) -> list[float]:
    x, y, z, w = pose.quaternion_xyzw
    return [float(w), float(x), float(y), float(z)]


def test_the_command_is_the_hermite_curve_through_the_points() -> None:
    rng = np.random.default_rng(2)
    t = np.cumsum(np.r_[0.0, rng.uniform(0.05, 0.3, 9)])
    q, qd = rng.normal(size=(10, 7)), rng.normal(size=(10, 7))
    spline = CubicHermiteSpline(t, q, qd, axis=0)
    probe = np.linspace(0.0, t[-1], 157)
    got = JointCommand(t, q, qd).sample(probe)
    for order in range(3):
        assert np.allclose(got[order], spline(probe, order), atol=1e-9)


# -- running it -----------------------------------------------------------------------------------------
def test_a_clear_motion_completes_tracks_and_touches_nothing(clear: tuple[Robot, Any, RobotPlan]) -> None:
    robot, scene, plan = clear
    assert plan.success  # the whole-arm model says clear too
    result = simulate(robot, scene, JointCommand.from_plan(plan))
    assert result.completed and result.success and not result.contacts
    assert result.duration_s == pytest.approx(plan.timing.duration_s, abs=1e-3)
    oracle = _tcp_error_oracle(robot, plan, result.times_s, result.q_rad)
    assert np.sqrt(np.mean(oracle**2)) <= 0.002 and oracle.max() <= 0.005
    assert result.tracking_error_rms_m == pytest.approx(np.sqrt(np.mean(oracle**2)), abs=1e-6)
    report = result.to_dict()
    assert {"completed", "duration_s", "tracking_error_max_m", "tracking_error_rms_m", "contacts"} <= set(
        report
    )


def test_a_fast_path_still_tracks_and_the_feedforward_is_what_does_it(
    clear: tuple[Robot, Any, RobotPlan],
) -> None:
    """The same path time-scaled to the joint limits (asked 10 m/s: TOPP-RA runs at the limits): the
    inverse-dynamics feed-forward tracks within 2 mm RMS, the PD alone does not (the test can fail)."""
    robot, scene, _ = clear
    _, _, fast = _planned(CLEAR_Z, speed=10.0)
    assert fast.timing.time_scaled and fast.timing.velocity_ratio > 0.9
    command = JointCommand.from_plan(fast)
    result = simulate(robot, scene, command)
    oracle = _tcp_error_oracle(robot, fast, result.times_s, result.q_rad)
    assert result.success and np.sqrt(np.mean(oracle**2)) <= 0.002
    pd_only = simulate(robot, scene, command, SimConfig(feedforward="none"))
    assert pd_only.tracking_error_rms_m > 0.01 and not pd_only.success


def test_a_colliding_motion_names_the_hand_and_the_bottle(hit: tuple[Robot, Any, RobotPlan]) -> None:
    robot, scene, plan = hit
    result = simulate(robot, scene, JointCommand.from_plan(plan))
    assert not result.success
    pairs = {(c.link, c.object) for c in result.contacts}
    assert ("panda_hand", "red bottle") in pairs
    first = result.contacts[0]
    assert first.depth_m > 0.0 and 0.0 < first.time_s <= first.until_s <= result.duration_s
    # the whole-arm model: every link MuJoCo finds touching is one it reports, its deepest one among them
    model_pairs = {(c.link, c.object) for c in plan.collision.contacts}
    deepest = min(plan.collision.measured_contacts(), key=lambda c: c.clearance_m)
    assert pairs <= model_pairs and (deepest.link, deepest.object) in pairs


def test_without_contact_forces_the_links_inside_are_the_whole_arm_models(
    hit: tuple[Robot, Any, RobotPlan],
) -> None:
    """Passing through (contacts found, no forces): exactly the links the whole-arm model finds inside the
    bottle, as deep (within 2 mm) — the two share the URDF's hulls, not the code."""
    robot, scene, plan = hit
    result = simulate(robot, scene, JointCommand.from_plan(plan), SimConfig(contact_forces=False))
    inside = {
        (c.link, c.object): -c.clearance_m for c in plan.collision.measured_contacts() if c.clearance_m < 0
    }
    found = {(c.link, c.object): c.depth_m for c in result.contacts}
    assert set(found) == set(inside)
    for pair, depth in inside.items():
        assert found[pair] == pytest.approx(depth, abs=0.002), pair
    assert result.tracking_error_max_m < 0.001  # nothing stopped it


def test_joints_without_velocities_get_the_clamped_spline(clear: tuple[Robot, Any, RobotPlan]) -> None:
    robot, _, plan = clear
    data = joint_trajectory_dict(plan)
    for point in data["points"]:
        point.pop("velocities")
    command = command_from_dict(data, robot)
    q, qd, _ = command.sample(command.times_s)
    assert np.allclose(q, plan.ik.q_rad, atol=1e-12)
    assert np.allclose(qd[[0, -1]], 0.0)


# -- the command line -----------------------------------------------------------------------------------
def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as info:
        main(args)
    out, err = capsys.readouterr()
    return int(info.value.code or 0), out, err


def _write(tmp_path: Path, data: Any, name: str) -> Path:
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return path


def _one_sentence(err: str) -> None:
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("gelato: ") and "Traceback" not in err, err


def test_cli_exits_0_on_the_clear_motion_and_3_on_the_colliding_one(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    clear, hit = (
        _write(tmp_path, bottle_sample(CLEAR_Z), "clear.json"),
        _write(tmp_path, bottle_sample(HIT_Z), "hit.json"),
    )
    code, stdout, err = run(
        ["simulate", str(clear), "--robot", "panda", "--out", str(tmp_path / "a.json")], capsys
    )
    assert code == 0, err
    sim = json.loads((tmp_path / "a.json").read_text())
    assert sim["completed"] and sim["contacts"] == [] and sim["tracking_error_rms_m"] <= 0.002
    assert "nothing touched" in stdout
    code, stdout, err = run(["simulate", str(hit), "--out", str(tmp_path / "b.json")], capsys)
    assert code == 3, err
    sim = json.loads((tmp_path / "b.json").read_text())
    assert {"link": "panda_hand", "object": "red bottle"}.items() <= next(
        c for c in sim["contacts"] if c["link"] == "panda_hand"
    ).items()
    assert "panda_hand touched red bottle" in stdout


def test_cli_runs_a_joints_file_as_it_runs_the_plan(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], clear: tuple[Robot, Any, RobotPlan]
) -> None:
    _, _, plan = clear
    sample = _write(tmp_path, bottle_sample(CLEAR_Z), "clear.json")
    joints = _write(tmp_path, joint_trajectory_dict(plan), "joints.json")
    code, _, err = run(
        ["simulate", str(sample), "--joints", str(joints), "--out", str(tmp_path / "j.json")], capsys
    )
    assert code == 0, err
    code, _, err = run(["simulate", str(sample), "--out", str(tmp_path / "p.json")], capsys)
    assert code == 0, err
    by_joints, by_plan = (json.loads((tmp_path / n).read_text()) for n in ("j.json", "p.json"))
    assert by_joints["duration_s"] == by_plan["duration_s"]
    assert by_joints["tracking_error_max_m"] == pytest.approx(by_plan["tracking_error_max_m"], abs=1e-6)


def test_cli_bad_input_is_one_sentence_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], clear: tuple[Robot, Any, RobotPlan]
) -> None:
    _, _, plan = clear
    sample = _write(tmp_path, bottle_sample(CLEAR_Z), "clear.json")
    out = tmp_path / "sim.json"
    renamed = joint_trajectory_dict(plan)
    renamed["joint_names"] = [f"shoulder_{j}" for j in range(7)]
    wrong = _write(tmp_path, renamed, "wrong.json")
    empty = _write(tmp_path, {**bottle_sample(CLEAR_Z), "objects": []}, "empty.json")
    broken = _write(tmp_path, '{"objects": [', "broken.json")
    cases = {
        "do not match the robot's": ["--joints", str(wrong), "--out", str(out)],
        "does not exist": ["--out", str(out), "--video", str(tmp_path / "missing" / "v.mp4")],
        "no objects": ["--out", str(out)],
        "malformed JSON": ["--out", str(out)],
        "refusing to write over the input": ["--out", str(sample)],
        "refusing to write over the input file": ["--joints", str(wrong), "--out", str(wrong)],
    }
    inputs = {"no objects": empty, "malformed JSON": broken}
    before = {p: p.read_text() for p in (sample, wrong, empty, broken)}
    for words, args in cases.items():
        code, _, err = run(["simulate", str(inputs.get(words, sample)), *args], capsys)
        assert code == 2, (words, err)
        _one_sentence(err)
        assert words in err, err
        assert not out.exists(), words  # refused before anything ran
    assert {p: p.read_text() for p in before} == before  # nothing the user gave was overwritten


def _egl_renders() -> str | None:
    """None when MuJoCo renders off-screen with EGL in a fresh process, else why not."""
    code = (
        "import mujoco; r = mujoco.Renderer(mujoco.MjModel.from_xml_string('<mujoco/>'), 16, 16); r.render()"
    )
    env = {**os.environ, "MUJOCO_GL": "egl"}
    run_ = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120, check=False
    )
    return None if run_.returncode == 0 else (run_.stderr.strip().splitlines() or ["EGL failed"])[-1]


def test_cli_video_is_a_playable_mp4_with_a_frame_per_tick(tmp_path: Path) -> None:
    why = _egl_renders()
    if why is not None:
        pytest.skip(f"no off-screen EGL rendering here: {why}")
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    data = bottle_sample(CLEAR_Z)
    for row in data["trajectory"]:
        row[3] = 0.3  # 1 s
    sample = _write(tmp_path, data, "fast.json")
    out, video, fps = tmp_path / "sim.json", tmp_path / "run.mp4", 10
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}  # gelato chooses EGL itself
    args = ["simulate", str(sample), "--out", str(out), "--video", str(video), "--fps", str(fps)]
    run_ = subprocess.run(
        [sys.executable, "-m", "gelato", *args],
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert run_.returncode == 0, run_.stderr
    sim = json.loads(out.read_text())
    frames = imageio_ffmpeg.read_frames(str(video))
    meta = next(frames)
    images = list(frames)
    assert len(images) == math.floor(sim["duration_s"] * fps + 1e-9) + 1 == sim["video"]["frames"]
    assert meta["size"] == (640, 480) and meta["codec"] == "h264"
    first = np.frombuffer(images[0], dtype=np.uint8).reshape(480, 640, 3)
    assert first.std() > 10  # a picture, not a blank frame


def test_cli_video_without_egl_writes_sim_json_then_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    def no_egl(*args: Any, **kwargs: Any) -> Any:
        raise RuntimeError("eglInitialize() failed with error: 0x3001")

    monkeypatch.setattr(mujoco, "Renderer", no_egl)
    sample = _write(tmp_path, bottle_sample(CLEAR_Z), "clear.json")
    out, video = tmp_path / "sim.json", tmp_path / "run.mp4"
    code, _, err = run(["simulate", str(sample), "--out", str(out), "--video", str(video)], capsys)
    assert code == 2
    _one_sentence(err)
    assert "off-screen rendering failed" in err and "eglInitialize" in err
    assert json.loads(out.read_text())["completed"] is True and not video.exists()
    assert not list(tmp_path.glob(".run*"))  # no half video left
