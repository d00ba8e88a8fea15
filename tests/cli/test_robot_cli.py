"""`gelato robot` as a user runs it: JOINTS.json, bags, exits 0 / 3 / 2, and OUT.json's robot entry."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from gelato.cli.main import main

EXTRA = ("pinocchio", "toppra", "rosbags")
needs_extra = pytest.mark.skipif(
    any(importlib.util.find_spec(m) is None for m in EXTRA), reason="needs the robot extra"
)

OBJECTS = [{"name": "table", "shape": "cuboid", "position": [0.5, 0.0, 0.0], "size": [0.6, 0.9, 0.04]}]
BASE = {"model": "panda", "base_position": [0.0, 0.0, 0.02], "base_quaternion_xyzw": [0, 0, 0, 1]}


def path(n: int = 30, speed: float = 0.2, x0: float = 0.4) -> list[list[float]]:
    return [[x0 + 0.2 * np.cos(a), 0.3 * np.sin(a), 0.35, speed] for a in np.linspace(-1.0, 1.0, n)]


def write(tmp_path: Path, data: Any, name: str = "sample.json") -> Path:
    p = tmp_path / name
    p.write_text(json.dumps(data))
    return p


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as info:
        main(args)
    out, err = capsys.readouterr()
    return int(info.value.code or 0), out, err


@needs_extra
def test_a_reachable_sample_exits_0(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sample = write(tmp_path, {"objects": OBJECTS, "trajectory": path(), "robot": BASE})
    out = tmp_path / "joints.json"
    code, stdout, err = run(["robot", str(sample), "--robot", "panda", "--out", str(out)], capsys)
    assert code == 0, err
    data = json.loads(out.read_text())
    assert data["joint_names"][0] == "panda_joint1" and len(data["points"]) == 30
    assert data["report"]["reachable"] and data["report"]["within_joint_limits"]
    assert data["report"]["base_position"] == [0.0, 0.0, 0.02]
    assert "all 30 waypoints reached" in stdout


@needs_extra
def test_a_fast_path_is_stretched_and_says_so(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sample = write(tmp_path, {"objects": OBJECTS, "trajectory": path(speed=4.0), "robot": BASE})
    out = tmp_path / "joints.json"
    code, stdout, _ = run(["robot", str(sample), "--out", str(out)], capsys)  # the model from the entry
    assert code == 0
    assert json.loads(out.read_text())["report"]["time_scaled"] is True
    assert "time stretched" in stdout


@needs_extra
def test_out_of_reach_exits_3_and_still_writes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sample = write(tmp_path, {"objects": OBJECTS, "trajectory": path(x0=2.0)})
    out = tmp_path / "joints.json"
    code, stdout, _ = run(["robot", str(sample), "--robot", "panda", "--out", str(out)], capsys)
    assert code == 3
    report = json.loads(out.read_text())["report"]
    assert not report["reachable"] and report["unreachable_waypoints"] == list(range(30))
    assert "30 of 30 waypoints not reached" in stdout


@needs_extra
def test_bag_output_and_bag_input(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sample = write(tmp_path, {"objects": OBJECTS, "trajectory": path(), "robot": BASE})
    bag = tmp_path / "bag"
    code, _, err = run(["robot", str(sample), "-o", str(tmp_path / "j.json"), "--bag", str(bag)], capsys)
    assert code == 0, err
    assert (bag / "metadata.yaml").is_file()
    # the bag's /tcp_path is a path again: in the bag's frame, i.e. with the base at the origin here
    code, _, err = run(
        ["robot", str(bag), "--robot", "panda", "--topic", "/tcp_path", "-o", str(tmp_path / "k.json")],
        capsys,
    )
    assert code == 0, err
    # and gelato reshape takes it in place of the sample's path
    code, _, err = run(
        [
            "reshape",
            str(sample),
            "-i",
            "go a bit higher",
            "--trajectory",
            str(bag),
            "--out",
            str(tmp_path / "o.json"),
        ],
        capsys,
    )
    assert code in (0, 3), err
    assert len(json.loads((tmp_path / "o.json").read_text())["trajectory"]) == 30


@needs_extra
def test_out_json_keeps_the_robot_entry(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    quats = [[1.0, 0.0, 0.0, 0.0]] * 30
    sample = write(
        tmp_path,
        {
            "objects": OBJECTS,
            "trajectory": path(),
            "robot": BASE,
            "orientations_xyzw": quats,
            "instruction": "go up",
        },
    )
    out = tmp_path / "out.json"
    code, _, err = run(["reshape", str(sample), "--out", str(out), "-q"], capsys)
    assert code in (0, 3), err
    result = json.loads(out.read_text())
    assert result["robot"] == {**BASE, "base_quaternion_xyzw": [0.0, 0.0, 0.0, 1.0]}
    assert result["orientations_xyzw"] == quats
    joints = tmp_path / "joints.json"
    code, _, err = run(
        ["robot", str(out), "--out", str(joints)], capsys
    )  # base and orientations from OUT.json
    assert code == 0, err
    report = json.loads(joints.read_text())["report"]
    assert report["orientation"] == "orientations_xyzw" and report["base_position"] == [0.0, 0.0, 0.02]


@needs_extra
@pytest.mark.parametrize(
    ("extra", "args", "message"),
    [
        ({}, ["--robot", "kuka"], "unknown robot 'kuka'; robots: panda"),
        ({}, [], "no robot entry in the file; name the arm with --robot panda"),
        (
            {"robot": {**BASE, "base_quaternion_xyzw": [0, 0, 0, 3]}},
            [],
            "base_quaternion_xyzw must be a unit",
        ),
        ({"robot": BASE}, ["--robot", "ur5"], "its robot entry is a 'panda' but --robot asks for 'ur5'"),
        ({"orientations_xyzw": [[0, 0, 0, 1]]}, ["--robot", "panda"], "has 1 rows for 30 waypoints"),
        ({"orientations_xyzw": "down"}, ["--robot", "panda"], "must be a list of"),
        ({}, ["--robot", "panda", "--orientation", "given"], "holds no orientations"),
        ({}, ["--robot", "panda", "--topic", "/x"], "--topic is for a ROS 2 bag"),
    ],
)
def test_bad_input_is_one_sentence_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: dict[str, Any], args: list[str], message: str
) -> None:
    sample = write(tmp_path, {"objects": OBJECTS, "trajectory": path(), **extra})
    code, _, err = run(["robot", str(sample), *args, "--out", str(tmp_path / "j.json")], capsys)
    assert code == 2
    assert message in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "j.json").exists()


@needs_extra
def test_bag_problems_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sample = write(tmp_path, {"objects": OBJECTS, "trajectory": path(), "robot": BASE})
    bag = tmp_path / "bag"
    assert run(["robot", str(sample), "-o", str(tmp_path / "j.json"), "--bag", str(bag)], capsys)[0] == 0
    code, _, err = run(
        ["robot", str(bag), "--robot", "panda", "--topic", "/plan", "-o", str(tmp_path / "k.json")], capsys
    )
    assert code == 2 and "no topic '/plan' in the bag; topics:" in err
    # joint topics are paths too (shared/contracts.md, "Paths from recordings"): without a robot, one sentence
    code, _, err = run(
        ["robot", str(bag), "--topic", "/joint_states", "-o", str(tmp_path / "k.json")], capsys
    )
    assert code == 2 and "no robot entry in the file; name the arm with --robot panda" in err
    code, _, err = run(["robot", str(sample), "-o", str(tmp_path / "j2.json"), "--bag", str(bag)], capsys)
    assert code == 2 and "already exists" in err
    code, _, err = run(["robot", str(tmp_path), "--robot", "panda", "-o", str(tmp_path / "k.json")], capsys)
    assert code == 2 and "no ROS 2 bag" in err
    code, _, err = run(["robot", str(sample), "-o", str(sample)], capsys)
    assert code == 2 and "refusing to write over the input" in err


BLOCK_THE_EXTRA = """
import sys
class Block:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in {"pinocchio", "toppra", "rosbags"}:
            raise ImportError(name)
sys.meta_path.insert(0, Block())
import gelato, gelato.robot  # the core and the package itself import without the extra
from gelato.cli.main import main
main(sys.argv[1:])
"""


def test_without_the_extra_one_sentence_names_it(tmp_path: Path) -> None:
    sample = write(tmp_path, {"objects": OBJECTS, "trajectory": path(), "robot": BASE})
    proc = subprocess.run(
        [sys.executable, "-c", BLOCK_THE_EXTRA, "robot", str(sample), "--out", str(tmp_path / "j.json")],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 2, proc.stderr
    assert "install gelato[robot]" in proc.stderr and "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
