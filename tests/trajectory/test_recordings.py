"""gelato.trajectory.io's recordings without a robot: CSV with time stamps, scene-only samples given a
path, and the sentences (exit 2) for bad recordings."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from gelato.cli.main import main
from gelato.errors import InputError
from gelato.sample import load_sample
from gelato.trajectory import Trajectory, load_trajectory, read_recording, save_trajectory_csv

SCENE = {
    "objects": [
        {"name": "vase", "shape": "cylinder", "position": [0.5, 0.4, 0.3], "radius": 0.04, "height": 0.2}
    ]
}


def timed_path(n: int = 400, rate_hz: float = 100.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(t (n,), positions (n, 3), speeds (n,))``: a quarter circle of 0.2 m radius, speeding up."""
    t = np.arange(n) / rate_hz
    phase = 0.5 * np.pi * (t / t[-1]) ** 2
    positions = np.column_stack([0.3 + 0.2 * np.cos(phase), 0.2 * np.sin(phase), np.full(n, 0.35)])
    speeds = 0.2 * np.pi * t / t[-1] ** 2  # r · dphase/dt
    return t, positions, speeds


def write_csv(path: Path, header: str, rows: np.ndarray) -> Path:
    path.write_text(header + "\n" + "\n".join(",".join(repr(float(v)) for v in row) for row in rows) + "\n")
    return path


def assert_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], recording: Path, words: str, message: str
) -> None:
    """``gelato reshape SCENE --trajectory RECORDING`` exits 2 with one sentence holding ``message``."""
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps(SCENE))
    out = tmp_path / "o.json"
    with pytest.raises(SystemExit) as info:
        main(["reshape", str(scene), "--trajectory", str(recording), "-i", words, "-o", str(out)])
    err = capsys.readouterr().err
    assert info.value.code == 2 and message in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_csv_with_time_stamps_round_trips(tmp_path: Path) -> None:
    _, p, v = timed_path()
    trajectory = Trajectory(np.column_stack([p, v]))
    save_trajectory_csv(trajectory, tmp_path / "a.csv", with_time=True)
    assert (tmp_path / "a.csv").read_text().splitlines()[0] == "t,x,y,z,v"
    assert load_trajectory(tmp_path / "a.csv") == trajectory  # v given: taken as written, t checked
    save_trajectory_csv(trajectory, tmp_path / "b.csv")
    assert load_trajectory(tmp_path / "b.csv") == trajectory


def test_t_x_y_z_speeds_come_from_the_stamps(tmp_path: Path) -> None:
    t, p, v = timed_path()
    back = load_trajectory(write_csv(tmp_path / "mocap.csv", "t,x,y,z", np.column_stack([t, p])))
    np.testing.assert_array_equal(back.positions, p)
    inner = slice(5, -5)
    np.testing.assert_allclose(back.speeds_mps[inner], v[inner], atol=2e-3)
    # any column order, extra columns ignored (a motion-capture export)
    shuffled = np.column_stack([p[:, 2], t, p[:, 0], np.zeros(len(t)), p[:, 1]])
    again = load_trajectory(write_csv(tmp_path / "m2.csv", "z,t,x,marker,y", shuffled))
    np.testing.assert_array_equal(again.waypoints, back.waypoints)


@pytest.mark.parametrize(
    ("rows", "message"),
    [
        (
            [[0.0, 0.3, 0, 0.3], [0.2, 0.31, 0, 0.3], [0.1, 0.32, 0, 0.3]],
            "the time stamps go backwards at row 2",
        ),
        ([[0.0, 0.3, 0, 0.3], [0.1, float("nan"), 0, 0.3], [0.2, 0.32, 0, 0.3]], "line 3 has a NaN"),
        (
            [[i * 0.01, 0.3 + 0.001 * i, 0, 0.3] for i in range(10)] + [[5.0, 0.4, 0, 0.3]],
            "a gap in the recording",
        ),
    ],
)
def test_bad_recordings_exit_2_with_one_sentence(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], rows: list[list[float]], message: str
) -> None:
    csv = write_csv(tmp_path / "rec.csv", "t,x,y,z", np.asarray(rows))
    with pytest.raises(InputError, match=message):
        read_recording(csv)
    assert_refused(tmp_path, capsys, csv, "slow down", message)
    assert not (tmp_path / "o.json").exists()


def test_joint_positions_without_a_robot_are_one_sentence(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    joints = {
        "joint_names": [f"panda_joint{j}" for j in range(1, 8)],
        "points": [
            {
                "positions": [0.0, -0.7, 0.0, -2.3, 0.0, 1.6, 0.8],
                "time_from_start": {"sec": 0, "nanosec": k * 10**8},
            }
            for k in range(3)
        ],
    }
    (tmp_path / "joints.json").write_text(json.dumps(joints))
    with pytest.raises(InputError, match=r"holds joint positions .*forward kinematics needs a robot"):
        load_trajectory(tmp_path / "joints.json")
    assert_refused(tmp_path, capsys, tmp_path / "joints.json", "go higher", "name it with --robot panda")


def test_a_scene_only_sample_takes_the_recorded_path(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    t, p, _ = timed_path(120, 30.0)
    csv = write_csv(tmp_path / "mocap.csv", "t,x,y,z", np.column_stack([t, p]))
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps(SCENE))
    with pytest.raises(InputError, match="no 'trajectory'"):
        load_sample(scene)  # a scene alone has no path ...
    sample = load_sample(scene, trajectory=csv)  # ... until one is given
    assert len(sample.trajectory) == 120 and sample.original_joints is None
    out = tmp_path / "out.json"
    with pytest.raises(SystemExit) as info:
        main(["reshape", str(scene), "slow down", "--trajectory", str(csv), "-o", str(out), "-q"])
    assert info.value.code == 0, capsys.readouterr().err
    data = json.loads(out.read_text())
    assert len(data["trajectory"]) == 120 and "original_joints" not in data
    np.testing.assert_allclose(np.asarray(data["original"])[:, :3], p)
    # the sample may also name its recording, next to it
    (tmp_path / "named.json").write_text(json.dumps({**SCENE, "trajectory": "mocap.csv"}))
    assert load_sample(tmp_path / "named.json").trajectory == sample.trajectory
