"""`gelato session` driven from a pipe, as a script or a user with `printf ... | gelato session` does."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tests.cli.test_reshape import SCENE, digest, straight, write


def session(
    args: list[str], lines: str, cwd: Path, timeout: float = 120.0
) -> subprocess.CompletedProcess[str]:
    """`gelato session ARGS` in a fresh process, standard input a pipe holding ``lines``."""
    env = {**os.environ, "COLUMNS": "160", "MPLBACKEND": "Agg"}
    return subprocess.run(
        [sys.executable, "-m", "gelato", "session", *args],
        input=lines,
        capture_output=True,
        text=True,
        cwd=cwd,
        env=env,
        timeout=timeout,
        check=False,
    )


@pytest.fixture()
def sample(tmp_path: Path) -> Path:
    return write(tmp_path, {"objects": SCENE, "trajectory": straight()})


def test_a_piped_session_applies_adjusts_undoes_and_saves(sample: Path, tmp_path: Path) -> None:
    before = digest(sample)
    saved = tmp_path / "SESSION.json"
    lines = "\n".join(
        [
            "move closer to the red bowl",
            "go higher",
            "a bit more",
            "undo",
            "go near the piano",  # a bad line: a message, and the session goes on
            "slow down near the vase",
            "quit",
            "go lower",  # after quit: never read
        ]
    )
    proc = session([str(sample), "--save", str(saved)], lines + "\n", tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr + proc.stdout
    assert "no object 'piano'" in proc.stderr
    out = proc.stdout
    assert "> move closer to the red bowl" in out  # a pipe echoes each line it reads
    assert "turn 0: move closer to the red bowl" in out and "turn 3: slow down near the vase" in out
    assert "showing turn 1" in out  # the undo
    assert "go lower" not in out
    data = json.loads(saved.read_text())
    assert [t["instruction"] for t in data["turns"]] == [
        "move closer to the red bowl",
        "go higher",
        "a bit more",
        "slow down near the vase",
    ]
    assert data["current"] == 3 and data["turns"][3]["parent"] == 1  # applied after the undo
    assert [t["kind"] for t in data["turns"]] == ["instruction", "instruction", "more", "instruction"]
    assert all(t["success"] for t in data["turns"])
    first, last = (np.asarray(data["turns"][i]["trajectory"]) for i in (0, 3))
    assert first.shape == last.shape == (30, 4)
    assert not np.allclose(first, np.asarray(data["sample"]["trajectory"]))
    assert digest(sample) == before  # the input is never written


def test_end_of_input_is_quit_and_the_exit_status_follows_the_shown_turn(
    sample: Path, tmp_path: Path
) -> None:
    done = session([str(sample)], "move closer to the red bowl\n", tmp_path)
    assert done.returncode == 0, done.stderr
    nothing = session([str(sample)], "", tmp_path)
    assert nothing.returncode == 0  # the original is shown: nothing failed
    contradictory = session([str(sample)], "stay above the vase and below the vase\n", tmp_path)
    assert contradictory.returncode == 3, contradictory.stdout
    assert "conflict" in contradictory.stdout


def test_a_saved_session_goes_on_where_it_stopped(sample: Path, tmp_path: Path) -> None:
    saved = tmp_path / "SESSION.json"
    assert (
        session([str(sample), "--save", str(saved)], "move closer to the red bowl\n", tmp_path).returncode
        == 0
    )
    again = tmp_path / "AGAIN.json"
    proc = session([str(saved), "--save", str(again)], "undo\nredo\ngo higher\n", tmp_path)
    assert proc.returncode == 0, proc.stderr
    data = json.loads(again.read_text())
    assert len(data["turns"]) == 2 and data["current"] == 1 and data["turns"][1]["parent"] == 0
    assert json.loads(saved.read_text())["current"] == 0  # the first file is left as it was


@pytest.mark.parametrize(
    ("content", "phrase"),
    [
        (None, "no such file"),
        ("{not json", "JSON"),
        (json.dumps({"objects": SCENE, "trajectory": [[0, 0, 0, 0.1]]}), "waypoints"),
        (json.dumps({"objects": SCENE, "trajectory": [[0.0, 0.0, float("nan"), 0.1]] * 5}), "nan"),
    ],
)
def test_a_missing_or_malformed_sample_is_one_sentence_and_exit_2(
    tmp_path: Path, content: str | None, phrase: str
) -> None:
    path = tmp_path / "bad.json"
    if content is not None:
        path.write_text(content)
    proc = session([str(path)], "go higher\n", tmp_path)
    assert proc.returncode == 2, proc.stdout
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("gelato: "), proc.stderr
    assert phrase.lower() in lines[0].lower()


def test_save_never_overwrites_the_sample(sample: Path, tmp_path: Path) -> None:
    before = digest(sample)
    proc = session([str(sample), "--save", str(sample)], "go higher\n", tmp_path)
    assert proc.returncode == 2 and "refusing to write over the input" in proc.stderr
    assert digest(sample) == before


def test_unknown_agent_fails_before_the_first_line(sample: Path, tmp_path: Path) -> None:
    proc = session([str(sample), "--agents", "telepathic"], "go higher\n", tmp_path)
    assert proc.returncode == 2 and "unknown agent 'telepathic'" in proc.stderr
