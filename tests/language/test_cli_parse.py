"""``gelato parse``: JSON on stdout, the documented exit statuses, --explain, --llm."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from gelato.cli.main import main
from tests.language.conftest import KITCHEN, Reply


def _run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as info:
        main(list(args))
    out, err = capsys.readouterr()
    return int(info.value.code or 0), out, err


@pytest.fixture
def sample(tmp_path: Path) -> Path:
    path = tmp_path / "sample.json"
    path.write_text(json.dumps({**KITCHEN, "instruction": "go left and avoid the vase"}))
    return path


def test_instruction_from_the_file(capsys, sample):
    code, out, err = _run(capsys, "parse", str(sample))
    assert code == 0 and err == ""
    result = json.loads(out)
    assert [(c["type"], c["direction"]) for c in result["constraints"]] == [
        ("cartesian", "left"),
        ("distance", "farther"),
    ]
    assert result["unsupported"] == []


def test_instruction_argument_and_explain(capsys, sample):
    code, out, err = _run(
        capsys, "parse", str(sample), "slow down near the mug, then do a spiral", "--explain"
    )
    assert code == 3
    assert json.loads(out)["unsupported"][0]["text"] == "do a spiral"
    assert "go slower near 'white mug'" in err and 'unsupported: "do a spiral"' in err


@pytest.mark.parametrize(
    ("instruction", "message"),
    [("approach the bowl", "ambiguous"), ("approach the piano", "no object 'piano'"), ("  ", "empty")],
)
def test_bad_instructions_exit_2_with_one_sentence(capsys, sample, instruction, message):
    code, out, err = _run(capsys, "parse", str(sample), instruction)
    assert code == 2 and out == ""
    assert message in err and err.count("\n") == 1 and "Traceback" not in err


def test_instructions_list_and_missing_instruction(capsys, tmp_path):
    path = tmp_path / "ds2.json"
    path.write_text(json.dumps({**KITCHEN, "instructions": ["avoid the vase", "go faster"]}))
    code, out, _ = _run(capsys, "parse", str(path), "--compact")
    result = json.loads(out)
    assert code == 0 and [c["order"] for c in result["constraints"]] == [0, 1] and out.count("\n") == 1
    scene_only = tmp_path / "scene.json"
    scene_only.write_text(json.dumps(KITCHEN))
    code, _, err = _run(capsys, "parse", str(scene_only))
    assert code == 2 and "no 'instruction'" in err


def test_llm_backend_from_flags(capsys, sample, llm_server, recorded, tmp_path):
    llm_server.queue(Reply(recorded["with_unsupported"]))
    code, out, _ = _run(capsys, "parse", str(sample), "go faster and do a spiral", "--llm",
                        "--llm-base-url", llm_server.base_url, "--llm-model", "recorded",
                        "--llm-cache-dir", str(tmp_path / "c"), "--llm-retries", "0")  # fmt: skip
    assert code == 3 and json.loads(out)["constraints"][0]["direction"] == "faster"


def test_llm_failure_with_fallback_warns(capsys, sample, llm_server, recorded, tmp_path):
    llm_server.queue(Reply(recorded["malformed"]))
    args = ["parse", str(sample), "--llm", "--llm-base-url", llm_server.base_url, "--llm-model", "m",
            "--llm-retries", "0", "--no-cache"]  # fmt: skip
    code, out, err = _run(capsys, *args, "--fallback")
    assert code == 0 and "warning" in err and "embedded parser" in err
    assert json.loads(out)["constraints"][1]["target"] == "vase"
    llm_server.queue(Reply(recorded["malformed"]))
    code, out, err = _run(capsys, *args)
    assert code == 2 and out == "" and "no usable answer" in err
