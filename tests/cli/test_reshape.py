"""`gelato reshape` and `gelato demo` as a user runs them: outputs, exit statuses, bad input."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest

from gelato.cli.main import main

SCENE = [
    {"name": "table", "shape": "cuboid", "position": [0.0, 0.3, 0.73], "size": [1.2, 0.8, 0.04]},
    {
        "name": "red bowl",
        "shape": "cylinder",
        "position": [0.1, 0.25, 0.78],
        "radius": 0.08,
        "height": 0.06,
        "attributes": {"color": "red"},
    },
    {
        "name": "vase",
        "shape": "cylinder",
        "position": [-0.2, 0.5, 0.85],
        "radius": 0.05,
        "height": 0.2,
        "attributes": {"fragile": True},
    },
]


def straight(n: int = 30) -> list[list[float]]:
    return [[-0.5 + i / (n - 1), 0.1 + 0.3 * i / (n - 1), 0.95, 0.2] for i in range(n)]


def write(tmp_path: Path, data: object, name: str = "sample.json") -> Path:
    path = tmp_path / name
    path.write_text(json.dumps(data) if not isinstance(data, str) else data)
    return path


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as info:
        main(args)
    out, err = capsys.readouterr()
    return int(info.value.code or 0), out, err


def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_reshape_writes_the_contract_output(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sample = write(
        tmp_path, {"objects": SCENE, "trajectory": straight(), "instruction": "move closer to the red bowl"}
    )
    before = digest(sample)
    code, out, err = run(["reshape", str(sample), "--out", str(tmp_path / "out.json")], capsys)
    assert code == 0, err
    data = json.loads((tmp_path / "out.json").read_text())
    for key in (
        "trajectory",
        "original",
        "constraints",
        "checks",
        "safety",
        "unsupported",
        "success",
        "agent",
        "rounds",
        "agents",
    ):
        assert key in data
    assert len(data["trajectory"]) == len(data["original"]) == 30
    assert data["success"] is True and data["checks"][0]["constraint"] == 0
    assert {"min_clearance", "penetrating_waypoints"} <= set(data["safety"])
    assert "closer" in out and "pass" in out
    assert digest(sample) == before  # the input is never modified


def test_plot_and_instruction_override(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sample = write(tmp_path, {"objects": SCENE, "trajectory": straight(), "instruction": "go left"})
    code, _, err = run(
        [
            "reshape",
            str(sample),
            "-i",
            "slow down near the vase",
            "--out",
            str(tmp_path / "o.json"),
            "--plot",
            str(tmp_path / "o.png"),
            "--agents",
            "parallel,sequential",
            "--rounds",
            "2",
            "-q",
        ],
        capsys,
    )
    assert code in (0, 3), err
    data = json.loads((tmp_path / "o.json").read_text())
    assert data["constraints"][0]["type"] == "speed"
    assert {a["name"] for a in data["agents"]} == {"parallel", "sequential"}
    assert (tmp_path / "o.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_ovita_sample_reads_unchanged(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    ovita = {
        "trajectory": [[x / 10, 0.0, 0.3, 0.3] for x in range(-5, 6)],
        "objects": [
            {"name": "cup", "x": 0.0, "y": 0.15, "z": 0.3},
            {"name": "Eskimo dog", "x": 0.4, "y": -0.2, "z": 0.1},
        ],
        "instruction": "walk much closer to the cup",
        "constraints": "closer to the cup",
    }
    sample = write(tmp_path, ovita)
    code, _, err = run(["reshape", str(sample), "--out", str(tmp_path / "o.json"), "-q"], capsys)
    assert code == 0, err
    data = json.loads((tmp_path / "o.json").read_text())
    assert data["constraints"][0]["target"] == "cup" and data["constraints"][0]["intensity"] == 1.5


def test_unsupported_part_exits_3(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sample = write(
        tmp_path,
        {
            "objects": SCENE,
            "trajectory": straight(),
            "instruction": "slow down near the vase and then execute a spiral",
        },
    )
    code, _, err = run(["reshape", str(sample), "--out", str(tmp_path / "o.json"), "-q"], capsys)
    assert code == 3, err
    data = json.loads((tmp_path / "o.json").read_text())
    assert data["unsupported"] and "spiral" in data["unsupported"][0]["text"]


@pytest.mark.parametrize(
    ("content", "expected"),
    [
        ("{not json", "malformed JSON"),
        (
            {"objects": SCENE, "trajectory": [[0, 0, 0, 0.1]], "instruction": "go left"},
            "at least 2 waypoints",
        ),
        (
            '{"objects": [], "trajectory": [[0, 0, NaN, 0.1], [1, 0, 0, 0.1]], "instruction": "go left"}',
            "NaN",
        ),
        (
            {"objects": [{**SCENE[1], "radius": -0.1}], "trajectory": straight(), "instruction": "go left"},
            "radius",
        ),
        ({"objects": SCENE, "trajectory": straight(), "instruction": "move closer to the piano"}, "piano"),
        ({"objects": SCENE, "trajectory": straight()}, "no instruction"),
    ],
)
def test_bad_input_is_one_sentence_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], content: object, expected: str
) -> None:
    sample = write(tmp_path, content)
    code, _, err = run(["reshape", str(sample), "--out", str(tmp_path / "o.json")], capsys)
    assert code == 2
    assert expected in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o.json").exists()


def test_missing_file_and_self_overwrite(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(["reshape", str(tmp_path / "none.json"), "--out", str(tmp_path / "o.json")], capsys)
    assert code == 2 and "no such file" in err
    sample = write(tmp_path, {"objects": SCENE, "trajectory": straight(), "instruction": "go left"})
    before = digest(sample)
    code, _, err = run(["reshape", str(sample), "--out", str(sample)], capsys)
    assert code == 2 and "refusing to write over the input" in err
    assert digest(sample) == before


def test_unknown_agent_is_a_usage_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sample = write(tmp_path, {"objects": SCENE, "trajectory": straight(), "instruction": "go left"})
    code, _, err = run(
        ["reshape", str(sample), "--out", str(tmp_path / "o.json"), "--agents", "genius"], capsys
    )
    assert code == 2 and "unknown agent 'genius'; agents: parallel" in err


def test_demo_runs_offline_and_writes_its_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(["demo", "--out", str(tmp_path / "demo")], capsys)
    assert code == 0, out + err
    for name in ("sample.json", "result.json", "reshape.png", "agents.png"):
        assert (tmp_path / "demo" / name).stat().st_size > 0
    result = json.loads((tmp_path / "demo" / "result.json").read_text())
    assert result["success"] and len(result["constraints"]) == 3
    # the sample it wrote is a valid input of `gelato reshape`
    code, _, err = run(
        ["reshape", str(tmp_path / "demo" / "sample.json"), "--out", str(tmp_path / "again.json"), "-q"],
        capsys,
    )
    assert code == 0, err


def test_demo_robot_writes_the_arm_scene_reshaped_with_the_whole_arm(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("pinocchio")
    pytest.importorskip("coal")
    code, out, err = run(["demo", "--robot", "--no-plot", "--out", str(tmp_path / "arm")], capsys)
    assert code == 0, out + err
    sample = json.loads((tmp_path / "arm" / "sample.json").read_text())
    result = json.loads((tmp_path / "arm" / "result.json").read_text())
    assert sample["robot"]["model"] == "panda" and result["robot"] == sample["robot"]
    arm = next(c for c in result["sanity"] if c["kind"] == "arm_clearance")
    assert result["success"] and arm["passed"]  # the path as given puts the hand through the bottle
    # the result is the input of `gelato robot` (its base carried over): a clear motion, exit 0
    code, _, err = run(
        ["robot", str(tmp_path / "arm" / "result.json"), "--out", str(tmp_path / "j.json")], capsys
    )
    assert code == 0, err
    assert json.loads((tmp_path / "j.json").read_text())["report"]["collision_free"]


def test_out_json_says_a_result_with_unsupported_parts_is_not_complete() -> None:
    import numpy as np

    import gelato
    from gelato.scene import scene_from_dict

    scene = scene_from_dict(
        {"objects": [{"name": "vase", "shape": "sphere", "position": [0, 0.3, 0.9], "radius": 0.05}]}
    )
    traj = np.column_stack([np.linspace(-0.5, 0.5, 30), np.zeros(30), np.full(30, 0.9), np.full(30, 0.2)])
    result = gelato.reshape(traj, scene, "slow down and execute a spiral")
    out = result.to_dict()
    assert out["unsupported"] and out["success"] and not out["complete"]
    done = gelato.reshape(traj, scene, "slow down").to_dict()
    assert done["success"] and done["complete"]


def test_a_path_kilometres_long_is_one_sentence_not_an_allocation(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    traj = straight()
    traj[5][0] = 1e7  # a waypoint 10,000 km away: checking clearance every 5 mm would need 4e9 points
    sample = write(tmp_path, {"objects": SCENE, "trajectory": traj, "instruction": "go higher"})
    code, _, err = run(["reshape", str(sample), "--out", str(tmp_path / "o.json")], capsys)
    assert code == 2 and "are the waypoints in metres?" in err and len(err.strip().splitlines()) == 1


def test_an_integer_beyond_a_float_is_one_sentence(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = json.dumps({"objects": SCENE, "trajectory": straight(), "instruction": "go higher"})
    sample = write(tmp_path, text.replace('"radius": 0.08', '"radius": ' + "9" * 400, 1))
    code, _, err = run(["reshape", str(sample), "--out", str(tmp_path / "o.json")], capsys)
    assert code == 2 and "400 digits" in err and len(err.strip().splitlines()) == 1
